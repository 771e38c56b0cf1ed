#include "apps/commands.hpp"
#include "apps/console.hpp"
#include "apps/register_flags.hpp"

#include "io/error.hpp"
#include "pipeline/scan_registration/register_pair.hpp"

#include <iostream>
#include <memory>
#include <stdexcept>

namespace georeg::apps {

namespace {

/// The flags as typed; names are parsed into the job's enums by run_register.
struct RegisterArgs {
  pipeline::RegisterPairJob job;
  std::string method = "gicp";
  std::string kernel = "none";
  std::string optimizer = "lm";
  std::string search = "kdtree";
  std::string coarse = "none";
  std::string coarse_solver = "clique";
  std::string target_matching = "id";
  std::vector<double> source_viewpoint, target_viewpoint;  // x,y,z [m]
  std::uint64_t seed = 1;
  Console console;
};

/// parse(text), with a parse error reported under the flag the user typed.
template <class Parse>
auto parse_flag(const char* flag, const std::string& text, Parse parse) {
  try {
    return parse(text);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(flag) + ": " + e.what());
  }
}

/// The flags into the job; combinations that exclude each other are syntax errors of the command.
void build_job(RegisterArgs& a) {
  pipeline::RegisterPairJob& job = a.job;
  registration::RegistrationOptions& o = job.fine;
  o.method = parse_flag("--method", a.method, registration::parse_method);
  o.kernel.type = parse_flag("--kernel", a.kernel, registration::parse_kernel);
  o.neighbor_search = parse_flag("--search", a.search, registration::parse_neighbor_search);
  o.optimizer = parse_flag("--optimizer", a.optimizer, registration::parse_optimizer);
  job.coarse = parse_flag("--coarse", a.coarse, pipeline::parse_coarse_stage);
  const bool with_targets = job.coarse == pipeline::CoarseStage::Targets;
  pipeline::TargetFiles& t = job.targets;
  if (with_targets) {
    if (!job.init.empty()) throw std::invalid_argument("--init and --coarse targets exclude each other");
    if (t.source_csv.empty() || t.target_csv.empty()) {
      throw std::invalid_argument("--coarse targets needs --source-targets and --target-targets");
    }
    t.pairing = parse_flag("--target-matching", a.target_matching, pipeline::parse_target_pairing);
    if (!(t.default_sigma_m > 0.0)) throw std::invalid_argument("--target-sigma: must be > 0 [m]");
  } else if (!t.source_csv.empty() || !t.target_csv.empty()) {
    throw std::invalid_argument("--source-targets / --target-targets need --coarse targets");
  }
  if (job.coarse == pipeline::CoarseStage::Features) {
    if (!job.init.empty()) throw std::invalid_argument("--init and --coarse fpfh exclude each other");
    job.features.solver.solver = parse_flag("--coarse-solver", a.coarse_solver, registration::parse_coarse_solver);
    job.features.solver.seed = a.seed;
    job.features.threads = o.threads;
  }
  if (job.scale.coarse_noise && *job.scale.coarse_noise == 0.0) job.scale.coarse_noise.reset();  // 0: the default
  if (!a.source_viewpoint.empty()) job.source_viewpoint = Eigen::Vector3d(a.source_viewpoint.data());
  if (!a.target_viewpoint.empty()) job.target_viewpoint = Eigen::Vector3d(a.target_viewpoint.data());
}

/// Exit 0 for a valid registration, 3 for none (result.json says why); --quiet never hides the 3.
int run_register(RegisterArgs& a) {
  build_job(a);
  pipeline::RegisterPairOutcome outcome;
  try {
    outcome = pipeline::register_pair(a.job);
  } catch (const io::InputError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    rethrow_with_flag(e);
  }
  if (outcome.coarse_failed) {
    std::cerr << "error: coarse registration failed: " << outcome.coarse_report << "\n";
    return 3;
  }
  for (const std::string& w : outcome.input_warnings) a.console.warning(w);
  a.console.summary(pipeline::summary_text(a.job, outcome));
  if (!outcome.valid) {
    std::string why;
    for (const std::string& r : outcome.reasons) why += (why.empty() ? "" : "; ") + r;
    std::cerr << "error: no valid registration (" << a.job.out << " holds the estimate): " << why << "\n";
    return 3;
  }
  return 0;
}
}  // namespace

void add_register_command(CLI::App& app, Command& run) {
  auto args = std::make_shared<RegisterArgs>();
  CLI::App* cmd = app.add_subcommand(
      "register",
      "Pairwise registration of a source onto a target cloud (exit 3: no valid registration, result.json says why)");
  auto& o = args->job.fine;
  auto& job = args->job;
  cmd->add_option("--source", job.source, "Source cloud (moved onto the target): .pcd .ply .bin .3d .xyz .csv")->required();
  cmd->add_option("--target", job.target, "Target cloud (fixed)")->required();
  cmd->add_option("--out", job.out, "Result JSON (T_target_source, quality, information, timing)")->required();
  cmd->add_option("--method", args->method, "icp | plane | gicp | ndt")->capture_default_str();
  cmd->add_option("--voxel", job.scale.voxel, "Voxel-grid edge for downsampling [m], 0 = none (default: the largest 1-2-2.5-5 edge that keeps 5000 source points)");
  cmd->add_option("--max-corr", job.scale.max_correspondence, "Final correspondence gate [m] (default: 4 voxels)");
  cmd->add_option("--gate-factor", o.initial_gate_factor, "Coarse-to-fine: initial gate = factor x max-corr (1 = off)")->capture_default_str();
  cmd->add_option("--neighbors", o.num_neighbors, "k for covariances and normals")->capture_default_str();
  cmd->add_option("--ndt-resolution", job.scale.ndt_resolution, "NDT cell edge [m] (default: 4 voxels)");
  cmd->add_option("--kernel", args->kernel, "Robust kernel: none | huber | cauchy | geman-mcclure")->capture_default_str();
  cmd->add_option("--kernel-scale", o.kernel.scale, "Kernel scale (residual units: m, or Mahalanobis for gicp)")->capture_default_str();
  cmd->add_option("--optimizer", args->optimizer, "gn (Gauss-Newton) | lm (Levenberg-Marquardt)")->capture_default_str();
  cmd->add_option("--max-iterations", o.max_iterations, "Iteration budget")->capture_default_str();
  cmd->add_option("--pyramid", o.pyramid_levels, "Resolution levels (voxel, gate, NDT cell doubled per level)")->capture_default_str();
  cmd->add_option("--search", args->search, "Correspondence search: kdtree | voxelmap")->capture_default_str();
  cmd->add_option("--init", job.init, "Initial T_target_source: 4x4 text matrix, row-major");
  cmd->add_option("--threads", o.threads, "Worker threads (results identical for any count)")->capture_default_str();
  cmd->add_option("--aligned", job.aligned, "Write the source transformed by the result (format by extension; valid results only)");
  cmd->add_flag("--force", job.force_aligned, "Write --aligned for an invalid result too");
  cmd->add_option("--coarse", args->coarse, "Coarse stage before the fine one, from any start: fpfh | targets | none")->capture_default_str();
  cmd->add_option("--source-targets", job.targets.source_csv, "--coarse targets: target centres in the source scan, CSV id,x,y,z[,sigma_x,sigma_y,sigma_z] [m]");
  cmd->add_option("--target-targets", job.targets.target_csv, "--coarse targets: target centres in the target scan (or control coordinates), same CSV");
  cmd->add_option("--target-matching", args->target_matching, "Pair targets by: id (same id in both files) | geometry (distances, ids ignored)")->capture_default_str();
  cmd->add_option("--target-sigma", job.targets.default_sigma_m, "Per-axis centre sigma [m] for CSV lines without sigmas")->capture_default_str();
  cmd->add_option("--target-alpha", job.targets.alignment.alpha_w, "Significance of the w-tests of data snooping (0 = off)")->capture_default_str();
  cmd->add_option("--coarse-solver", args->coarse_solver, "Coarse robust solver: clique (max clique + GNC-TLS) | ransac")->capture_default_str();
  cmd->add_option("--coarse-voxel", job.scale.coarse_voxel, "Coarse keypoint grid [m]; FPFH radii 2 and 5 of it (default: 2 voxels)");
  cmd->add_option("--coarse-noise", job.scale.coarse_noise, "Coarse inlier bound [m] (default: 1 coarse voxel)");
  cmd->add_option("--source-viewpoint", args->source_viewpoint, "x,y,z [m]: the source scanner's position in the source frame (else the file's, else the normals follow the cloud's shape)")
      ->expected(3)->delimiter(',');
  cmd->add_option("--target-viewpoint", args->target_viewpoint, "x,y,z [m]: the target scanner's position in the target frame")
      ->expected(3)->delimiter(',');
  cmd->add_option("--seed", args->seed, "Seed of the coarse solver (RANSAC samples)")->capture_default_str();
  args->console.add_flags(*cmd);
  cmd->footer("Example (two scans in any relative pose):\n"
              "  georeg register --source scan2.ply --target scan1.ply --coarse fpfh --out result.json --aligned scan2_in_1.ply\n"
              "Exit codes: 0 a valid registration, 1 bad input, 2 bad command line, 3 no valid registration "
              "(result.json holds the estimate and the reasons).");
  cmd->callback([&run, args]() { run = [args]() { return run_register(*args); }; });
}

}  // namespace georeg::apps
