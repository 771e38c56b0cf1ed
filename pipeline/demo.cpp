#include "pipeline/demo.hpp"

#include "io/atomic_file.hpp"
#include "io/error.hpp"
#include "io/matrix_text.hpp"
#include "io/point_cloud_io.hpp"
#include "pipeline/registration_report.hpp"
#include "registration/registration.hpp"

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
  return {Eigen::AngleAxisd(E.linear()).angle() * 180.0 / M_PI, E.translation().norm()};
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

std::string run_demo(const DemoOptions& options, const std::function<void(const std::string&)>& progress) {
  namespace fs = std::filesystem;
  const std::string pair_dir = options.data_dir + "/pointclouds/hdl32_lidar_pair_koide/small_gicp/";
  if (!fs::exists(pair_dir + "source.ply")) {
    throw io::InputError(pair_dir + "source.ply", "",
                         "demo data not found; set GEOREG_DATA or run scripts/fetch-data.sh");
  }
  const io::PointCloud source = io::read_point_cloud(pair_dir + "source.ply");
  const io::PointCloud target = io::read_point_cloud(pair_dir + "target.ply");
  const Eigen::Isometry3d reference = io::read_transform_text(pair_dir + "T_target_source.txt");
  progress("read HDL-32E pair: " + std::to_string(source.size()) + " + " + std::to_string(target.size()) + " points");

  nlohmann::json report;
  report["data"] = pair_dir;
  report["reference"] = "T_target_source.txt (the author's registration result, not survey truth)";
  std::ostringstream md;
  md << "# georeg demo report\n\n"
     << "Pairwise fine registration of a real Velodyne HDL-32E frame pair (" << source.size() << " / "
     << target.size() << " points, `" << pair_dir << "`), each method started from identity with "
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
    const reg::RegistrationResult r = reg::register_clouds(source, target, Eigen::Isometry3d::Identity(), opt);
    const PoseError e = pose_error(r.T_target_source, reference);
    const double sr = std::sqrt(r.covariance.topLeftCorner<3, 3>().trace()) * 180.0 / M_PI;
    const double st = std::sqrt(r.covariance.bottomRightCorner<3, 3>().trace()) * 1000.0;
    nlohmann::json j = registration_json(r, opt);
    j["rotation_error_deg"] = e.rotation_deg;
    j["translation_error_m"] = e.translation_m;
    report["methods"][reg::method_name(m)] = j;
    md << "| " << reg::method_name(m) << " | " << (r.converged ? "yes" : "no") << " | " << r.iterations << " | "
       << fmt("%.3f", e.rotation_deg) << " | " << fmt("%.4f", e.translation_m) << " | " << fmt("%.4f", sr) << " | "
       << fmt("%.2f", st) << " | " << fmt("%.3f", r.fitness) << " | " << fmt("%.3f", r.inlier_rmse) << " | "
       << fmt("%.1f", total_ms(r)) << " |\n";
    progress(std::string(reg::method_name(m)) + ": " + r.brief_report());
  }
  md << "\nsigma: square root of the trace of the rotation / translation block of the a posteriori "
        "covariance (sigma0^2 H^-1). It describes the noise of the fit, not the bias of a wrong match.\n";

  // Robustness: seeded random starts around the reference.
  std::mt19937 rng(20261214);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int ok = 0;
  for (int k = 0; k < options.random_starts; ++k) {
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
    P.linear() = Eigen::AngleAxisd(u(rng) * 30.0 * M_PI / 180.0, axis).toRotationMatrix();
    P.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 5.0;
    reg::RegistrationOptions opt;
    opt.threads = options.threads;
    const reg::RegistrationResult r = reg::register_clouds(source, target, reference * P, opt);
    const PoseError e = pose_error(r.T_target_source, reference);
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

  fs::create_directories(options.out_dir);
  const std::string md_path = options.out_dir + "/report.md";
  write_json_file(options.out_dir + "/report.json", report);
  io::AtomicFile file(md_path);
  file.stream() << md.str();
  file.commit();
  return md_path;
}

}  // namespace georeg::pipeline
