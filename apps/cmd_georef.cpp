// `georeg georef`: the flags into a pipeline::GeoreferenceJob
// (pipeline/georeferencing/georeference_run.hpp), progress on a terminal, the summary.

#include "apps/commands.hpp"
#include "apps/console.hpp"

#include "pipeline/georeferencing/georeference_run.hpp"

#include <cstdio>
#include <memory>
#include <stdexcept>

namespace georeg::apps {

namespace {

struct GeorefArgs {
  pipeline::GeoreferenceJob job;
  std::string deskew = "on";
  Console console;
};

int run_georef(GeorefArgs& a) {
  if (a.deskew != "on" && a.deskew != "off") throw std::invalid_argument("--deskew: expected on or off, got '" + a.deskew + "'");
  a.job.deskew = a.deskew == "on";
  const pipeline::GeoreferenceRun run =
      pipeline::run_georeference(a.job, [&](std::size_t done, std::size_t total, std::uint64_t points) {
        char line[128];
        std::snprintf(line, sizeof line, "georef: frame %zu/%zu, %llu points", done, total,
                      static_cast<unsigned long long>(points));
        a.console.progress(line);
      });
  a.console.end_progress();
  a.console.summary(pipeline::summary_text(a.job, run));
  return 0;
}

}  // namespace

void add_georef_command(CLI::App& app, Command& run) {
  auto a = std::make_shared<GeorefArgs>();
  CLI::App* cmd = app.add_subcommand("georef", "Georeference scanner frames with a trajectory and a calibration into LAS 1.4");
  cmd->add_option("--trajectory", a->job.trajectory, "trajectory file: TUM (.tum/.txt), KITTI (.kitti) or georeg CSV (.csv)")->required();
  cmd->add_option("--trajectory-format", a->job.trajectory_format, "tum, kitti or csv (default: by extension)");
  cmd->add_option("--scans", a->job.scans, "scan folder (its point-cloud files in name order) or files, one frame each")->required();
  cmd->add_option("--calib", a->job.calib, "calib.yaml: lever_arm_m, boresight_deg [roll, pitch, yaw] and their sigmas")->required();
  cmd->add_option("--out", a->job.out, "LAS file to write (point format 6/7, GPS time = point time, point source id = frame)")->required();
  cmd->add_option("--crs", a->job.crs, "EPSG:326zz/327zz: output UTM zone (converts a trajectory with a stated frame, declares one without)");
  cmd->add_option("--deskew", a->deskew, "on: each point with the pose at its own time; off: one pose per frame (its start)");
  cmd->add_option("--voxel", a->job.voxel_m, "keep the first point of each voxel of this size [m] (0: all)");
  cmd->add_option("--threads", a->job.threads, "worker threads (output identical for any count)")->check(CLI::PositiveNumber);
  cmd->add_option("--frame-times", a->job.frame_times, "sweep start time per frame, one per line, for scans without point times (first firing at azimuth 0, clockwise, as Velodyne)");
  cmd->add_option("--sweep-duration", a->job.sweep_duration_s, "sweep duration [s] with --frame-times (default 0.1)")->check(CLI::PositiveNumber);
  cmd->add_option("--min-range", a->job.min_range_m, "drop points closer than this [m]");
  cmd->add_option("--max-range", a->job.max_range_m, "drop points farther than this [m] (0: no limit)");
  cmd->add_option("--resolution", a->job.resolution_m, "LAS coordinate resolution [m] (default 0.0001)")->check(CLI::PositiveNumber);
  a->console.add_flags(*cmd);
  cmd->footer("Example:\n  georeg georef --trajectory traj.csv --scans frames/ --calib calib.yaml --crs EPSG:32632 --out cloud.las");
  cmd->callback([&run, a]() { run = [a]() { return run_georef(*a); }; });
}

}  // namespace georeg::apps
