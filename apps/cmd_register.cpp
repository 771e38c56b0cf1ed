#include "apps/commands.hpp"

#include "core/constants.hpp"
#include "core/options.hpp"
#include "io/error.hpp"
#include "io/matrix_text.hpp"
#include "io/point_cloud_io.hpp"
#include "io/target_csv.hpp"
#include "pipeline/scan_registration/registration_report.hpp"
#include "registration/coarse/coarse_registration.hpp"
#include "registration/fine/registration.hpp"
#include "registration/targets/target_alignment.hpp"
#include "registration/targets/target_matching.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

namespace georeg::apps {

namespace {
struct RegisterArgs {
  std::string source, target, out, init, aligned;
  std::string method = "gicp";
  std::string kernel = "none";
  std::string optimizer = "lm";
  std::string search = "kdtree";
  std::string coarse = "none";
  std::string coarse_solver = "clique";
  double coarse_voxel = 0.5;
  double coarse_noise = 0.0;  // 0: one coarse voxel
  std::uint64_t seed = 1;
  std::string source_targets, target_targets;  // --coarse targets: target CSVs of each scan
  std::string target_matching = "id";          // id | geometry
  double target_sigma = 0.002;                 // per axis [m], for CSV lines without sigmas
  registration::TargetAlignmentOptions target_options;
  registration::RegistrationOptions options;
  bool quiet = false;
};

io::PointCloud load_cloud(const std::string& path, const char* role) {
  io::PointCloud cloud = io::read_point_cloud(path);
  std::size_t finite = 0;
  for (const auto& p : cloud.points) finite += p.allFinite() ? 1 : 0;
  if (finite == 0) {
    throw io::InputError(path, "", std::string(role) + " cloud has no finite points (" +
                                       std::to_string(cloud.size()) + " points read)");
  }
  return cloud;
}

/// The targets of one scan as observations; a line without sigmas gets `default_sigma` per axis.
std::vector<registration::TargetObservation> load_targets(const std::string& path, double default_sigma) {
  std::vector<registration::TargetObservation> out;
  for (const io::TargetRecord& r : io::read_target_csv(path)) {
    registration::TargetObservation o;
    o.id = r.id;
    o.centre = r.position;
    const Eigen::Vector3d sigma = r.has_sigma ? r.sigma : Eigen::Vector3d::Constant(default_sigma);
    o.covariance = sigma.cwiseAbs2().asDiagonal();
    out.push_back(o);
  }
  return out;
}

/// The coarse stage by targets: pairs by id or by distance geometry, then the adjustment.
nlohmann::json coarse_by_targets(const RegisterArgs& a, registration::TargetAlignmentResult& result) {
  const auto start = std::chrono::steady_clock::now();
  const auto source = load_targets(a.source_targets, a.target_sigma);
  const auto target = load_targets(a.target_targets, a.target_sigma);
  registration::TargetMatchingResult matching;
  std::vector<registration::TargetPair> pairs;
  if (a.target_matching == "geometry") {
    matching = registration::match_targets(source, target);
    if (matching.valid) pairs = matching.pairs;
    else result.message = "target matching failed: " + matching.message;
  } else {
    pairs = registration::pair_by_id(source, target);
  }
  if (a.target_matching == "id" || matching.valid) result = registration::align_targets(pairs, a.target_options);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return pipeline::targets_coarse_json(result, a.target_options, a.target_matching,
                                       a.target_matching == "geometry" ? &matching : nullptr, ms);
}

int run_register(RegisterArgs& a) {
  try {
    a.options.method = registration::parse_method(a.method);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--method: ") + e.what());
  }
  try {
    a.options.kernel.type = registration::parse_kernel(a.kernel);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--kernel: ") + e.what());
  }
  try {
    a.options.neighbor_search = registration::parse_neighbor_search(a.search);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--search: ") + e.what());
  }
  try {
    a.options.optimizer = registration::parse_optimizer(a.optimizer);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--optimizer: ") + e.what());
  }
  validate_as("options", a.options);
  if (a.coarse != "none" && a.coarse != "fpfh" && a.coarse != "targets") {
    throw std::invalid_argument("--coarse: unknown method '" + a.coarse + "' (expected fpfh, targets or none)");
  }
  const bool with_targets = a.coarse == "targets";
  if (with_targets) {
    if (!a.init.empty()) throw std::invalid_argument("--init and --coarse targets exclude each other");
    if (a.source_targets.empty() || a.target_targets.empty()) {
      throw std::invalid_argument("--coarse targets needs --source-targets and --target-targets");
    }
    if (a.target_matching != "id" && a.target_matching != "geometry") {
      throw std::invalid_argument("--target-matching: unknown '" + a.target_matching + "' (expected id or geometry)");
    }
    if (!(a.target_sigma > 0.0)) throw std::invalid_argument("--target-sigma: must be > 0 [m]");
    validate_as("target options", a.target_options);
  } else if (!a.source_targets.empty() || !a.target_targets.empty()) {
    throw std::invalid_argument("--source-targets / --target-targets need --coarse targets");
  }
  const bool with_coarse = a.coarse == "fpfh";
  registration::CoarseOptions coarse_options = registration::CoarseOptions::for_voxel(a.coarse_voxel);
  if (with_coarse) {
    if (!a.init.empty()) throw std::invalid_argument("--init and --coarse fpfh exclude each other");
    try {
      coarse_options.solver.solver = registration::parse_coarse_solver(a.coarse_solver);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--coarse-solver: ") + e.what());
    }
    if (a.coarse_noise > 0.0) coarse_options.solver.noise_bound = a.coarse_noise;
    coarse_options.solver.seed = a.seed;
    coarse_options.threads = a.options.threads;
    validate_as("coarse options", coarse_options);
  }

  const Eigen::Isometry3d init = a.init.empty() ? Eigen::Isometry3d::Identity() : io::read_transform_text(a.init);
  // Targets first: their files are small, so their errors come before the clouds are read.
  registration::TargetAlignmentResult targets;
  nlohmann::json targets_j;
  if (with_targets) targets_j = coarse_by_targets(a, targets);
  const io::PointCloud source = load_cloud(a.source, "source");
  const io::PointCloud target = load_cloud(a.target, "target");

  registration::RegistrationResult result;
  nlohmann::json coarse_j;
  if (with_coarse) {
    registration::CoarseToFineResult ctf = registration::coarse_to_fine(source, target, coarse_options, a.options);
    if (!ctf.coarse.valid) {
      // Reported as a failure, never replaced by an identity start: the JSON records the coarse
      // stage and the error, no fine result and no aligned cloud are written.
      nlohmann::json j;
      j["coarse"] = pipeline::coarse_json(ctf.coarse, coarse_options);
      j["error"] = "coarse registration failed: " + ctf.coarse.message;
      j["source"] = a.source;
      j["target"] = a.target;
      pipeline::write_json_file(a.out, j);
      std::cerr << "error: coarse registration failed: " << ctf.coarse.brief_report() << "\n";
      return 3;
    }
    if (!a.quiet) std::cout << "georeg register coarse: " << ctf.coarse.brief_report() << "\n";
    coarse_j = pipeline::coarse_json(ctf.coarse, coarse_options);
    result = std::move(ctf.fine);
  } else if (with_targets) {
    if (!targets.valid) {
      // As for fpfh: a failed coarse stage is reported, never replaced by an identity start.
      nlohmann::json j;
      j["coarse"] = targets_j;
      j["error"] = "coarse registration failed: " + targets.message;
      j["source"] = a.source;
      j["target"] = a.target;
      pipeline::write_json_file(a.out, j);
      std::cerr << "error: coarse registration failed: " << targets.message << "\n";
      return 3;
    }
    if (!a.quiet) {
      std::cout << "georeg register coarse (targets): " << targets.brief_report() << "\n";
      for (const auto& x : targets.excluded) std::cout << "  excluded " << x.reason << "\n";
    }
    coarse_j = targets_j;
    // The fine stage starts from the target transform (its rigid part when a scale was estimated).
    result = registration::register_clouds(source, target, targets.T_target_source, a.options);
  } else {
    result = registration::register_clouds(source, target, init, a.options);
  }

  // Everything that can fail is done before the first output is committed.
  nlohmann::json j = pipeline::registration_json(result, a.options);
  j["source"] = a.source;
  j["target"] = a.target;
  if (with_coarse || with_targets) j["coarse"] = coarse_j;
  std::unique_ptr<io::PointCloud> aligned;
  if (!a.aligned.empty()) {
    aligned = std::make_unique<io::PointCloud>(source.transformed(result.T_target_source));
    io::write_point_cloud(a.aligned, *aligned);
  }
  try {
    pipeline::write_json_file(a.out, j);
  } catch (...) {
    if (!a.aligned.empty()) std::remove(a.aligned.c_str());
    throw;
  }

  if (!a.quiet) {
    std::cout << "georeg register (" << registration::to_string(a.options.method) << "): "
              << result.brief_report() << "\n";
    const Eigen::Vector3d t = result.T_target_source.translation();
    const double angle_deg = Eigen::AngleAxisd(result.T_target_source.linear()).angle() * 180.0 / kPi;
    std::printf("  T_target_source: rotation %.4f deg, translation (%.4f, %.4f, %.4f) m\n", angle_deg,
                t.x(), t.y(), t.z());
    double total = 0.0;
    for (const auto& st : result.timing_ms) total += st.second;
    std::printf("  time %.1f ms; wrote %s\n", total, a.out.c_str());
    if (!result.converged) std::cout << "  warning: not converged: " << result.message << "\n";
  }
  return 0;
}
}  // namespace

void add_register_command(CLI::App& app, Command& run) {
  auto args = std::make_shared<RegisterArgs>();
  CLI::App* cmd = app.add_subcommand(
      "register",
      "Pairwise registration of a source onto a target cloud (exit 3: the coarse stage failed, see result.json)");
  auto& o = args->options;
  cmd->add_option("--source", args->source, "Source cloud (moved onto the target): .pcd .ply .bin .3d .xyz .csv")->required();
  cmd->add_option("--target", args->target, "Target cloud (fixed)")->required();
  cmd->add_option("--out", args->out, "Result JSON (T_target_source, quality, information, timing)")->required();
  cmd->add_option("--method", args->method, "icp | plane | gicp | ndt")->capture_default_str();
  cmd->add_option("--voxel", o.voxel_size, "Voxel-grid edge for downsampling [m], 0 = none")->capture_default_str();
  cmd->add_option("--max-corr", o.max_correspondence_distance, "Final correspondence gate [m]")->capture_default_str();
  cmd->add_option("--gate-factor", o.initial_gate_factor, "Coarse-to-fine: initial gate = factor x max-corr (1 = off)")->capture_default_str();
  cmd->add_option("--neighbors", o.num_neighbors, "k for covariances and normals")->capture_default_str();
  cmd->add_option("--ndt-resolution", o.ndt_resolution, "NDT cell edge [m]")->capture_default_str();
  cmd->add_option("--kernel", args->kernel, "Robust kernel: none | huber | cauchy | geman-mcclure")->capture_default_str();
  cmd->add_option("--kernel-scale", o.kernel.scale, "Kernel scale (residual units: m, or Mahalanobis for gicp)")->capture_default_str();
  cmd->add_option("--optimizer", args->optimizer, "gn (Gauss-Newton) | lm (Levenberg-Marquardt)")->capture_default_str();
  cmd->add_option("--max-iterations", o.max_iterations, "Iteration budget")->capture_default_str();
  cmd->add_option("--pyramid", o.pyramid_levels, "Resolution levels (voxel, gate, NDT cell doubled per level)")->capture_default_str();
  cmd->add_option("--search", args->search, "Correspondence search: kdtree | voxelmap")->capture_default_str();
  cmd->add_option("--init", args->init, "Initial T_target_source: 4x4 text matrix, row-major");
  cmd->add_option("--threads", o.threads, "Worker threads (results identical for any count)")->capture_default_str();
  cmd->add_option("--aligned", args->aligned, "Write the source transformed by the result (format by extension)");
  cmd->add_option("--coarse", args->coarse, "Coarse stage before the fine one, from any start: fpfh | targets | none")->capture_default_str();
  cmd->add_option("--source-targets", args->source_targets, "--coarse targets: target centres in the source scan, CSV id,x,y,z[,sigma_x,sigma_y,sigma_z] [m]");
  cmd->add_option("--target-targets", args->target_targets, "--coarse targets: target centres in the target scan (or control coordinates), same CSV");
  cmd->add_option("--target-matching", args->target_matching, "Pair targets by: id (same id in both files) | geometry (distances, ids ignored)")->capture_default_str();
  cmd->add_option("--target-sigma", args->target_sigma, "Per-axis centre sigma [m] for CSV lines without sigmas")->capture_default_str();
  cmd->add_option("--target-alpha", args->target_options.alpha_w, "Significance of the w-tests of data snooping (0 = off)")->capture_default_str();
  cmd->add_option("--coarse-solver", args->coarse_solver, "Coarse robust solver: clique (max clique + GNC-TLS) | ransac")->capture_default_str();
  cmd->add_option("--coarse-voxel", args->coarse_voxel, "Coarse keypoint grid [m]; FPFH radii 2 and 5 voxels")->capture_default_str();
  cmd->add_option("--coarse-noise", args->coarse_noise, "Coarse inlier bound [m], 0 = one coarse voxel")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of the coarse solver (RANSAC samples)")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "No summary on stdout");
  cmd->callback([&run, args]() { run = [args]() { return run_register(*args); }; });
}

}  // namespace georeg::apps
