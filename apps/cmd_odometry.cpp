// `georeg odometry --scans DIR --out traj.tum [--method gicp] [--deskew on|off] [--prior traj.csv]`:
// the flags into a pipeline::LidarOdometryJob (pipeline/scan_registration/lidar_odometry_run.hpp),
// a progress line per scan, the summary.

#include "apps/commands.hpp"
#include "apps/console.hpp"

#include "pipeline/scan_registration/lidar_odometry_run.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace georeg::apps {

namespace {

struct OdometryArgs {
  pipeline::LidarOdometryJob job;
  std::string method = "gicp";
  std::string deskew = "off";
  double voxel = 0.25;
  double min_range = 2.0, max_range = 100.0;
  int threads = 1;
  Console console;
};

int run_odometry(OdometryArgs& a) {
  pipeline::LidarOdometryJob& job = a.job;
  registration::OdometryOptions& opt = job.odometry;
  try {
    opt.registration.method = registration::parse_method(a.method);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--method: ") + e.what());
  }
  if (a.deskew != "on" && a.deskew != "off") {
    throw std::invalid_argument("--deskew: expected on or off, got '" + a.deskew + "'");
  }
  if (!(job.rate_hz > 0.0) || !std::isfinite(job.rate_hz)) throw std::invalid_argument("--rate: must be > 0 [Hz]");
  opt.deskew = a.deskew == "on";
  opt.registration.voxel_size = a.voxel;
  opt.registration.threads = a.threads;
  opt.min_range = a.min_range;
  opt.max_range = a.max_range;
  const pipeline::LidarOdometryRun run =
      pipeline::run_lidar_odometry(job, [&](std::size_t k, std::size_t n, const registration::OdometryFrame& f) {
        char line[128];
        std::snprintf(line, sizeof line, "frame %zu/%zu  fitness %.3f  gate %.2f m  %.0f ms", k + 1, n,
                      f.registration.fitness, f.gate_m, f.time_ms);
        a.console.progress(line);
      });
  a.console.end_progress();
  a.console.summary(pipeline::summary_text(job, run));
  return 0;
}

}  // namespace

void add_odometry_command(CLI::App& app, Command& run) {
  auto a = std::make_shared<OdometryArgs>();
  CLI::App* cmd = app.add_subcommand("odometry", "LiDAR odometry (KISS-ICP-style scan-to-map, GICP), TUM output");
  cmd->add_option("--scans", a->job.scans, "Directory of scans, registered in file-name order")->required();
  cmd->add_option("--out", a->job.out, "Trajectory (TUM) to write")->required();
  cmd->add_option("--method", a->method, "icp | plane | gicp | ndt")->capture_default_str();
  cmd->add_option("--deskew", a->deskew, "on | off: constant-velocity de-skewing (per-point time, else azimuth)")
      ->capture_default_str();
  cmd->add_option("--prior", a->job.prior, "GNSS/INS trajectory (csv, tum, kitti) fused as pose priors");
  cmd->add_option("--times", a->job.times, "Scan times, one per line [s] (default: start + k / rate)");
  cmd->add_option("--rate", a->job.rate_hz, "Scan rate [Hz] when no --times")->capture_default_str();
  cmd->add_option("--start", a->job.start_s, "Time of the first scan [s] when no --times")->capture_default_str();
  cmd->add_option("--voxel", a->voxel, "Registration voxel [m]")->capture_default_str();
  cmd->add_option("--min-range", a->min_range, "Points closer to the sensor are dropped [m]")->capture_default_str();
  cmd->add_option("--max-range", a->max_range, "Points farther are dropped [m]")->capture_default_str();
  cmd->add_option("--prior-sigma-m", a->job.prior_sigma_m, "Prior position sigma when the file has none [m]")
      ->capture_default_str();
  cmd->add_option("--prior-sigma-deg", a->job.prior_sigma_deg, "Prior attitude sigma when the file has none [deg]")
      ->capture_default_str();
  cmd->add_option("--threads", a->threads, "Threads of the registration")->capture_default_str();
  a->console.add_flags(*cmd);
  cmd->footer("Example:\n  georeg odometry --scans sequence/velodyne --out odometry.tum --prior gnss_ins.csv --deskew on");
  cmd->callback([&run, a]() { run = [a]() { return run_odometry(*a); }; });
}

}  // namespace georeg::apps
