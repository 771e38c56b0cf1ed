// `georeg odometry --scans DIR --out traj.tum [--method gicp] [--deskew on|off] [--prior traj.csv]`:
// LiDAR odometry over the scans of DIR in file-name order (registration/odometry/lidar_odometry.hpp),
// optionally fused with a GNSS/INS trajectory as pose priors (registration/odometry/odometry_fusion.hpp),
// written as TUM (T_world_sensor per scan at the scan's time).
//
// Scan times: --times FILE (one time [s] per line, KITTI's times.txt) or t_k = start + k / rate.
// The sensor frame is taken as the prior's body frame (T_body_sensor = identity): a calibrated
// lever arm / boresight belongs to `georeg georef`.

#include "apps/commands.hpp"
#include "core/constants.hpp"
#include "core/options.hpp"

#include "io/error.hpp"
#include "io/point_cloud_io.hpp"
#include "registration/odometry/lidar_odometry.hpp"
#include "registration/odometry/odometry_fusion.hpp"
#include "trajectory/time/interpolation.hpp"
#include "trajectory/poses/pose_trajectory_io.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <stdexcept>

namespace georeg::apps {

namespace {

namespace fs = std::filesystem;
namespace reg = georeg::registration;
namespace gt = georeg::trajectory;

struct OdometryArgs {
  std::string scans, out, prior, times;
  std::string method = "gicp";
  std::string deskew = "off";
  double rate_hz = 10.0;
  double start_s = 0.0;
  double voxel = 0.25;
  double min_range = 2.0, max_range = 100.0;
  double prior_sigma_m = 0.05;     // when the prior has no sigmas
  double prior_sigma_deg = 0.5;
  int threads = 1;
  bool quiet = false;
};

std::vector<std::string> scan_files(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw io::InputError(dir, "", "not a directory of scans");
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    try {
      io::format_from_extension(e.path().string());
    } catch (const io::InputError&) {
      continue;  // README, times.txt, ...: not a point cloud
    }
    files.push_back(e.path().string());
  }
  if (ec) throw io::InputError(dir, "", "cannot list the directory: " + ec.message());
  if (files.empty()) throw io::InputError(dir, "", "no point-cloud files (.bin .pcd .ply .las ...) in the directory");
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<double> scan_times(const OdometryArgs& a, std::size_t n) {
  std::vector<double> t;
  if (a.times.empty()) {
    for (std::size_t k = 0; k < n; ++k) t.push_back(a.start_s + static_cast<double>(k) / a.rate_hz);
    return t;
  }
  std::ifstream in(a.times);
  if (!in) throw io::InputError(a.times, "", "cannot open the times file");
  double v;
  while (in >> v) t.push_back(v);
  if (t.size() != n) {
    throw io::InputError(a.times, "", std::to_string(t.size()) + " times for " + std::to_string(n) + " scans");
  }
  for (std::size_t k = 1; k < n; ++k) {
    if (!(t[k] > t[k - 1])) throw io::InputError(a.times, "line " + std::to_string(k + 1), "times must increase");
  }
  return t;
}

/// Prior poses of the scans from a trajectory: SE(3) interpolation (linear position, SLERP) at
/// each scan time; scans outside the trajectory or in a gap get no prior. Information from the
/// trajectory's sigmas (position in world axes turned into the body axes of a right
/// perturbation; roll/pitch/heading sigmas used as body-axis rotation sigmas, a small-angle
/// approximation), else from the --prior-sigma options; a positions-only trajectory constrains
/// rotation only weakly (1 rad).
std::vector<reg::PoseGraphPrior> priors_at(const gt::PoseTrajectory& traj, const std::vector<double>& t,
                                           const OdometryArgs& a) {
  gt::InterpolationOptions io_opt;
  io_opt.outside = gt::RefusePolicy::MarkNaN;
  io_opt.max_gap_s = 1.0;
  const std::vector<gt::Bracket> br = gt::bracket_epochs(traj.t_s, traj.name, t, io_opt);
  std::vector<reg::PoseGraphPrior> priors;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (br[k].status != gt::EpochStatus::Ok) continue;
    const std::size_t i0 = br[k].i0;
    const double w = br[k].weight;
    const std::size_t i1 = w == 0.0 ? i0 : i0 + 1;
    const Eigen::Isometry3d& A = traj.T_world_body[i0];
    const Eigen::Isometry3d& B = traj.T_world_body[i1];
    reg::PoseGraphPrior p;
    p.i = k;
    p.T_world_i = Eigen::Isometry3d::Identity();
    p.T_world_i.translation() = A.translation() + w * (B.translation() - A.translation());
    p.T_world_i.linear() = gt::slerp_shortest(Eigen::Quaterniond(A.linear()), Eigen::Quaterniond(B.linear()), w)
                               .toRotationMatrix();
    const std::size_t near = w < 0.5 ? i0 : i1;
    Eigen::Vector3d sp = Eigen::Vector3d::Constant(a.prior_sigma_m);
    Eigen::Vector3d sr = Eigen::Vector3d::Constant(a.prior_sigma_deg * kPi / 180.0);
    if (!traj.sigma_position_m.empty() && traj.sigma_position_m[near].allFinite()) sp = traj.sigma_position_m[near];
    if (!traj.sigma_attitude_rad.empty() && traj.sigma_attitude_rad[near].allFinite()) sr = traj.sigma_attitude_rad[near];
    if (!traj.has_attitude) sr = Eigen::Vector3d::Constant(1.0);
    sp = sp.cwiseMax(1e-4);
    sr = sr.cwiseMax(1e-6);
    const Eigen::Matrix3d R = p.T_world_i.linear();
    const Eigen::Matrix3d info_world = sp.cwiseProduct(sp).cwiseInverse().asDiagonal();
    p.information.setZero();
    p.information.topLeftCorner<3, 3>() = sr.cwiseProduct(sr).cwiseInverse().asDiagonal();
    p.information.bottomRightCorner<3, 3>() = R.transpose() * info_world * R;
    priors.push_back(p);
  }
  return priors;
}

int run_odometry(const OdometryArgs& a) {
  reg::OdometryOptions opt;
  try {
    opt.registration.method = reg::parse_method(a.method);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--method: ") + e.what());
  }
  if (a.deskew != "on" && a.deskew != "off") {
    throw std::invalid_argument("--deskew: expected on or off, got '" + a.deskew + "'");
  }
  if (!(a.rate_hz > 0.0) || !std::isfinite(a.rate_hz)) throw std::invalid_argument("--rate: must be > 0 [Hz]");
  opt.deskew = a.deskew == "on";
  opt.registration.voxel_size = a.voxel;
  opt.registration.threads = a.threads;
  opt.min_range = a.min_range;
  opt.max_range = a.max_range;
  validate_as("options", opt);

  const std::vector<std::string> files = scan_files(a.scans);
  const std::vector<double> t = scan_times(a, files.size());
  gt::PoseTrajectory prior;
  if (!a.prior.empty()) prior = gt::read_trajectory(a.prior);  // read before the long work: fail early

  reg::LidarOdometry odo(opt);
  for (std::size_t k = 0; k < files.size(); ++k) {
    const io::PointCloud scan = io::read_point_cloud(files[k]);
    try {
      const auto& f = odo.add_scan(scan);
      if (!a.quiet) {
        std::fprintf(stderr, "\rframe %zu/%zu  fitness %.3f  gate %.2f m  %.0f ms", k + 1, files.size(),
                     f.registration.fitness, f.gate_m, f.time_ms);
      }
    } catch (const std::invalid_argument& e) {
      throw io::InputError(files[k], "", e.what());
    }
  }
  if (!a.quiet) std::fprintf(stderr, "\n");

  const auto& frames = odo.frames();
  gt::PoseTrajectory out;
  out.name = "odometry";
  out.t_s = t;
  std::string fusion_note = "none";
  if (!a.prior.empty()) {
    const auto priors = priors_at(prior, t, a);
    if (priors.empty()) {
      throw io::InputError(a.prior, "", "no scan time lies within the prior trajectory's span");
    }
    const reg::PoseGraphResult g = reg::fuse_odometry_with_priors(frames, priors);
    if (g.termination == reg::PoseGraphResult::Termination::Singular) {
      throw std::runtime_error("fusion with " + a.prior + " failed: " + g.message);
    }
    out.T_world_body = g.poses;
    out.world = prior.world;
    out.time_scale = prior.time_scale;
    fusion_note = std::to_string(priors.size()) + " priors, " + std::to_string(g.iterations) + " iterations, cost " +
                  std::to_string(g.initial_cost) + " -> " + std::to_string(g.final_cost);
  } else {
    for (const auto& f : frames) out.T_world_body.push_back(f.T_world_sensor);
  }
  gt::write_tum(a.out, out);

  std::size_t failed = 0;
  double sum_ms = 0.0, min_fitness = 1.0;
  for (const auto& f : frames) {
    sum_ms += f.time_ms;
    if (f.index == 0) continue;
    failed += f.registered ? 0 : 1;
    min_fitness = std::min(min_fitness, f.registration.fitness);
  }
  const Eigen::Vector3d end = frames.back().T_world_sensor.translation();
  std::printf("georeg odometry: %zu scans -> %s\n  %.1f ms/scan, min fitness %.3f, %zu failed, final gate %.2f m, "
              "odometry end (%.3f, %.3f, %.3f) m, fusion: %s\n",
              frames.size(), a.out.c_str(), sum_ms / static_cast<double>(frames.size()), min_fitness, failed,
              frames.back().gate_m, end.x(), end.y(), end.z(), fusion_note.c_str());
  return 0;
}

}  // namespace

void add_odometry_command(CLI::App& app, Command& run) {
  auto a = std::make_shared<OdometryArgs>();
  CLI::App* cmd = app.add_subcommand("odometry", "LiDAR odometry (KISS-ICP-style scan-to-map, GICP), TUM output");
  cmd->add_option("--scans", a->scans, "Directory of scans, registered in file-name order")->required();
  cmd->add_option("--out", a->out, "Trajectory (TUM) to write")->required();
  cmd->add_option("--method", a->method, "icp | plane | gicp | ndt")->capture_default_str();
  cmd->add_option("--deskew", a->deskew, "on | off: constant-velocity de-skewing (per-point time, else azimuth)")
      ->capture_default_str();
  cmd->add_option("--prior", a->prior, "GNSS/INS trajectory (csv, tum, kitti) fused as pose priors");
  cmd->add_option("--times", a->times, "Scan times, one per line [s] (default: start + k / rate)");
  cmd->add_option("--rate", a->rate_hz, "Scan rate [Hz] when no --times")->capture_default_str();
  cmd->add_option("--start", a->start_s, "Time of the first scan [s] when no --times")->capture_default_str();
  cmd->add_option("--voxel", a->voxel, "Registration voxel [m]")->capture_default_str();
  cmd->add_option("--min-range", a->min_range, "Points closer to the sensor are dropped [m]")->capture_default_str();
  cmd->add_option("--max-range", a->max_range, "Points farther are dropped [m]")->capture_default_str();
  cmd->add_option("--prior-sigma-m", a->prior_sigma_m, "Prior position sigma when the file has none [m]")
      ->capture_default_str();
  cmd->add_option("--prior-sigma-deg", a->prior_sigma_deg, "Prior attitude sigma when the file has none [deg]")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Threads of the registration")->capture_default_str();
  cmd->add_flag("--quiet", a->quiet, "No progress line");
  cmd->callback([&run, a]() { run = [a]() { return run_odometry(*a); }; });
}

}  // namespace georeg::apps
