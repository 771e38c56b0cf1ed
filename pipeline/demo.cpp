#include "pipeline/demo.hpp"

#include "core/constants.hpp"
#include "io/atomic_file.hpp"
#include "io/error.hpp"
#include "io/json_file.hpp"
#include "io/matrix_text.hpp"
#include "io/point_cloud_io.hpp"
#include "pipeline/scan_registration/registration_report.hpp"
#include "pipeline/navigation/trajectory_config.hpp"
#include "registration/coarse/coarse_registration.hpp"
#include "pipeline/simulation/random_pose.hpp"
#include "registration/fine/registration.hpp"
#include "trajectory/poses/evaluate.hpp"
#include "trajectory/ins/ins_output.hpp"
#include "trajectory/ins/ins_smoother.hpp"
#include "trajectory/poses/pose_trajectory_io.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <sstream>

namespace georeg::pipeline {

namespace {

namespace reg = registration;

struct PoseError {
  double rotation_deg, translation_m;
};

PoseError pose_error(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& reference) {
  const Eigen::Isometry3d E = reference.inverse() * estimate;
  return {Eigen::AngleAxisd(E.linear()).angle() * 180.0 / kPi, E.translation().norm()};
}

double total_ms(const reg::RegistrationResult& r) {
  double t = 0.0;
  for (const auto& s : r.timing_ms) t += s.second;
  return t;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

/// Coarse-to-fine from arbitrary vehicle starts (any yaw, +-10 deg tilt, up to 10 m): the source is
/// moved by the start P, so the truth is T_ref * P^-1 and the error is that of estimate * P.
static void coarse_section(const io::PointCloud& source, const io::PointCloud& target, const Eigen::Isometry3d& reference,
                    const DemoOptions& options, nlohmann::json& report, std::ostringstream& md,
                    const std::function<void(const std::string&)>& progress) {
  std::mt19937 rng(4242);
  reg::CoarseOptions co = reg::CoarseOptions::for_voxel(0.5);
  co.threads = options.threads;
  reg::RegistrationOptions fo;
  fo.threads = options.threads;
  int ok = 0;
  std::vector<double> ms;
  for (int k = 0; k < options.coarse_starts; ++k) {
    const Eigen::Isometry3d P = simulation::random_vehicle_pose(rng, 10.0, 10.0);
    const io::PointCloud moved = source.transformed(P);
    const auto t0 = std::chrono::steady_clock::now();
    const reg::CoarseToFineResult r = reg::coarse_to_fine(moved, target, co, fo);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    const PoseError e = pose_error(r.fine.T_target_source * P, reference);
    ok += r.coarse.valid && e.rotation_deg < 1.0 && e.translation_m < 0.05;
  }
  std::sort(ms.begin(), ms.end());
  const double median_ms = ms.empty() ? 0.0 : ms[ms.size() / 2];
  report["coarse_to_fine"] = {{"coarse", "fpfh + max clique + GNC-TLS"}, {"fine", "gicp"}, {"starts", options.coarse_starts},
                              {"within_1deg_5cm", ok}, {"median_ms", median_ms},
                              {"perturbation", "yaw +-180 deg, roll/pitch +-10 deg, offset up to 10 m; seed 4242"}};
  md << "\n## Coarse to fine from any start\n\nFPFH + maximum clique + GNC-TLS, then GICP, from "
     << options.coarse_starts << " seeded vehicle starts (any yaw, +-10 deg tilt, up to 10 m): " << ok << " of "
     << options.coarse_starts << " end within 1 deg / 5 cm of the reference, median " << fmt("%.0f", median_ms)
     << " ms per run (fine stage included).\n";
  progress("coarse to fine: " + std::to_string(ok) + "/" + std::to_string(options.coarse_starts) + " within 1 deg / 5 cm");
}

/// The INS filter and smoother on the real comma2k19 drive (examples/comma2k19.yaml), evaluated
/// against its fused camera reference, with the calibration states it estimated and its tests.
static void trajectory_section(const DemoOptions& options, nlohmann::json& report, std::ostringstream& md,
                        const std::function<void(const std::string&)>& progress) {
  namespace tj = georeg::trajectory;
  const std::string config_path = std::string(GEOREG_EXAMPLES_DIR) + "/comma2k19.yaml";
  const pipeline::TrajectoryConfig c = load_trajectory_config(config_path, {"data_root=" + options.data_dir});
  tj::InsSolution s = tj::run_ins_filter(c.inputs, c.options, tj::TangentFrame(c.origin));
  tj::smooth_ins(s, c.options);
  const tj::PoseTrajectory ref =
      tj::read_comma2k19_pose_csv(options.data_dir + "/trajectory/comma2k19_example1/csv/reference_pose.csv");
  tj::EvaluateOptions eo;
  eo.rpe = false;
  const tj::MetricsResult m = tj::evaluate(tj::to_pose_trajectory(tj::to_navigation_solution(s, c.time_scale)), ref, eo);
  std::size_t updates = 0, failed = 0, excluded = 0;
  for (const auto& u : s.updates) {
    ++updates;
    failed += !u.test.global_passed;
    excluded += u.test.num_excluded;
  }
  const auto& n = s.epochs.back().nominal;
  report["trajectory"] = {{"config", config_path},
                          {"epochs", s.epochs.size()},
                          {"ate_h_rms_m", m.ate_h_rms_m},
                          {"max_h_error_m", m.max_h_error_m},
                          {"heading_rms_deg", m.heading_rms_deg},
                          {"updates", updates},
                          {"global_test_failed", failed},
                          {"observations_excluded", excluded},
                          {"gnss_latency_s", n.gnss_latency_s},
                          {"odometer_scale_error", n.odometer_scale_error},
                          {"mount_pitch_deg", n.mount_pitch_yaw.x() * 180.0 / kPi}};
  md << "\n## Trajectory\n\nThe 3-D INS/GNSS/odometer filter and RTS smoother on the real comma2k19 drive "
        "(phone IMU, CAN speed, u-blox fixes; `examples/comma2k19.yaml`), against the dataset's fused "
        "camera reference: horizontal RMS "
     << fmt("%.2f", m.ate_h_rms_m) << " m (max " << fmt("%.2f", m.max_h_error_m) << " m), heading RMS "
     << fmt("%.2f", m.heading_rms_deg) << " deg over " << s.epochs.size() << " epochs. " << updates
     << " tested updates, " << failed << " failed the global test, " << excluded
     << " observations excluded by data snooping. Estimated from the sensors: GNSS latency "
     << fmt("%.3f", n.gnss_latency_s) << " s, odometer scale error " << fmt("%.2f", 100.0 * n.odometer_scale_error)
     << " %, device pitch in the car " << fmt("%.1f", n.mount_pitch_yaw.x() * 180.0 / kPi) << " deg.\n";
  progress("trajectory: horizontal RMS " + fmt("%.2f", m.ate_h_rms_m) + " m vs the comma2k19 reference");
}

namespace {

/// The HDL-32E frame pair and its published reference pose.
struct FramePair {
  std::string dir;
  io::PointCloud source, target;
  Eigen::Isometry3d reference;
};

FramePair read_frame_pair(const std::string& data_dir) {
  namespace fs = std::filesystem;
  const std::string pair_dir = data_dir + "/pointclouds/hdl32_lidar_pair_koide/small_gicp/";
  if (!fs::exists(pair_dir + "source.ply")) {
    throw io::InputError(pair_dir + "source.ply", "",
                         "demo data not found; set GEOREG_DATA or run scripts/fetch-data.sh");
  }
  FramePair pair;
  pair.dir = pair_dir;
  pair.source = io::read_point_cloud(pair_dir + "source.ply");
  pair.target = io::read_point_cloud(pair_dir + "target.ply");
  pair.reference = io::read_transform_text(pair_dir + "T_target_source.txt");
  return pair;
}

/// Every fine registration method from identity with the defaults: one table row each.
void methods_section(const FramePair& pair, const DemoOptions& options, nlohmann::json& report, std::ostringstream& md,
                     const std::function<void(const std::string&)>& progress) {
  report["data"] = pair.dir;
  report["reference"] = "T_target_source.txt (the author's registration result, not survey truth)";
  md << "# georeg demo report\n\n"
     << "Pairwise fine registration of a real Velodyne HDL-32E frame pair (" << pair.source.size() << " / "
     << pair.target.size() << " points, `" << pair.dir << "`), each method started from identity with "
     << "georeg's defaults (0.25 m voxels, 1 m final gate, 3-level pyramid), " << options.threads
     << " thread(s). Errors are against the pair's published reference pose, itself a registration "
     << "result: PCL, Open3D and small_gicp land 0.1-0.8 deg and 1-3 cm from it.\n\n"
     << "| method | converged | iterations | rotation error [deg] | translation error [m] | "
        "sigma rot [deg] | sigma trans [mm] | fitness | inlier RMSE [m] | time [ms] |\n"
     << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";

  for (const reg::Method m : {reg::Method::PointToPoint, reg::Method::PointToPlane, reg::Method::GICP, reg::Method::NDT}) {
    reg::RegistrationOptions opt;
    opt.method = m;
    opt.threads = options.threads;
    const reg::RegistrationResult r =
        reg::register_clouds(pair.source, pair.target, Eigen::Isometry3d::Identity(), opt);
    const PoseError e = pose_error(r.T_target_source, pair.reference);
    const double sr = std::sqrt(r.covariance.topLeftCorner<3, 3>().trace()) * 180.0 / kPi;
    const double st = std::sqrt(r.covariance.bottomRightCorner<3, 3>().trace()) * 1000.0;
    nlohmann::json j = registration_json(r, opt);
    j["rotation_error_deg"] = e.rotation_deg;
    j["translation_error_m"] = e.translation_m;
    report["methods"][reg::to_string(m)] = j;
    md << "| " << reg::to_string(m) << " | " << (r.converged ? "yes" : "no") << " | " << r.iterations << " | "
       << fmt("%.3f", e.rotation_deg) << " | " << fmt("%.4f", e.translation_m) << " | " << fmt("%.4f", sr) << " | "
       << fmt("%.2f", st) << " | " << fmt("%.3f", r.fitness) << " | " << fmt("%.3f", r.inlier_rmse) << " | "
       << fmt("%.1f", total_ms(r)) << " |\n";
    progress(std::string(reg::to_string(m)) + ": " + r.brief_report());
  }
  md << "\nsigma: square root of the trace of the rotation / translation block of the a posteriori "
        "covariance (sigma0^2 H^-1). It describes the noise of the fit, not the bias of a wrong match.\n";
}

/// Robustness: GICP from seeded random starts around the reference.
void robustness_section(const FramePair& pair, const DemoOptions& options, nlohmann::json& report,
                        std::ostringstream& md, const std::function<void(const std::string&)>& progress) {
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int ok = 0;
  for (int k = 0; k < options.random_starts; ++k) {
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
    P.linear() = Eigen::AngleAxisd(u(rng) * 30.0 * kPi / 180.0, axis).toRotationMatrix();
    P.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 5.0;
    reg::RegistrationOptions opt;
    opt.threads = options.threads;
    const reg::RegistrationResult r = reg::register_clouds(pair.source, pair.target, pair.reference * P, opt);
    const PoseError e = pose_error(r.T_target_source, pair.reference);
    ok += e.rotation_deg < 1.0 && e.translation_m < 0.05;
  }
  report["robustness"] = {{"method", "gicp"},
                          {"starts", options.random_starts},
                          {"within_1deg_5cm", ok},
                          {"perturbation", "uniform axis, angle in +-30 deg, translation in +-5 m per axis; seed 20261214"}};
  md << "\n## Robustness\n\nGICP from " << options.random_starts
     << " seeded random starts (rotation up to +-30 deg about a random axis, translation up to +-5 m "
        "per axis, around the reference): "
     << ok << " of " << options.random_starts << " end within 1 deg / 5 cm of the reference. "
     << "(PCL and small_gicp GICP succeed in <= 25 % of such starts.)\n";
  progress("robustness: " + std::to_string(ok) + "/" + std::to_string(options.random_starts) + " GICP starts converged");
}

/// Writes report.json and report.md into out_dir; returns the Markdown path.
std::string write_report(const std::string& out_dir, const nlohmann::json& report, const std::ostringstream& md) {
  std::filesystem::create_directories(out_dir);
  const std::string md_path = out_dir + "/report.md";
  io::write_json_file(out_dir + "/report.json", report);
  io::AtomicFile file(md_path);
  file.stream() << md.str();
  file.commit();
  return md_path;
}

}  // namespace

std::string run_demo(const DemoOptions& options, const std::function<void(const std::string&)>& progress) {
  const FramePair pair = read_frame_pair(options.data_dir);
  progress("read HDL-32E pair: " + std::to_string(pair.source.size()) + " + " + std::to_string(pair.target.size()) +
           " points");
  nlohmann::json report;
  std::ostringstream md;
  methods_section(pair, options, report, md, progress);
  robustness_section(pair, options, report, md, progress);
  coarse_section(pair.source, pair.target, pair.reference, options, report, md, progress);
  trajectory_section(options, report, md, progress);
  return write_report(options.out_dir, report, md);
}

}  // namespace georeg::pipeline
