// `georeg georef`: scanner frames x trajectory x calibration -> one georeferenced LAS 1.4 file
// (pipeline/georeferencing/georeference.hpp). Every input is opened and checked before the first frame is
// processed, so a bad trajectory, calibration or scan list fails with one `error:` line and no
// output; the LAS file appears only when complete.

#include "apps/commands.hpp"

#include "core/constants.hpp"
#include "io/error.hpp"
#include "io/point_cloud_io.hpp"
#include "io/text_parse.hpp"
#include "io/file_buffer.hpp"
#include "pipeline/georeferencing/georeference.hpp"
#include "pipeline/georeferencing/scanner_calibration.hpp"
#include "trajectory/poses/navigation_solution.hpp"
#include "trajectory/poses/pose_trajectory_io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace georeg::apps {

namespace {

namespace fs = std::filesystem;
namespace tj = georeg::trajectory;

struct GeorefArgs {
  std::string trajectory, trajectory_format, calib, out, crs, deskew = "on", frame_times;
  std::vector<std::string> scans;
  double voxel = 0.0, sweep_duration = 0.1, min_range = 0.0, max_range = 0.0, resolution = 1e-4;
  int threads = 1;
  bool quiet = false;
};

/// A directory gives its point-cloud files (by extension), sorted by name: frame number = position.
std::vector<std::string> scan_files(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  for (const std::string& a : args) {
    if (fs::is_directory(a)) {
      std::vector<std::string> in_dir;
      for (const auto& e : fs::directory_iterator(a)) {
        if (!e.is_regular_file()) continue;
        try {
          io::format_from_extension(e.path().string());
          in_dir.push_back(e.path().string());
        } catch (const io::InputError&) {  // not a point cloud (README, times.txt, .laz ...)
        }
      }
      std::sort(in_dir.begin(), in_dir.end());
      if (in_dir.empty()) throw io::InputError(a, "", "no point-cloud files (.pcd .ply .bin .3d .xyz .txt .csv .las) in this folder");
      files.insert(files.end(), in_dir.begin(), in_dir.end());
    } else {
      if (!fs::is_regular_file(a)) throw io::InputError(a, "", "no such scan file or folder");
      io::format_from_extension(a);  // unknown extension / LAZ: the reader's own message
      files.push_back(a);
    }
  }
  if (files.empty()) throw std::invalid_argument("--scans: no scan files given");
  return files;
}

/// One sweep start time [s] per line (as KITTI's times.txt), one per frame.
std::vector<double> read_frame_times(const std::string& path, std::size_t frames) {
  const std::string text = io::read_file_bytes(path, "frame times (one time per line)");
  io::LineReader lines(text);
  std::vector<double> t;
  for (std::string_view line; lines.next(line);) {
    std::vector<std::string_view> tok;
    io::split_tokens(line, tok);
    if (tok.empty() || tok[0][0] == '#') continue;
    double v = 0.0;
    if (tok.size() != 1 || !io::parse_double(tok[0], v) || !std::isfinite(v))
      throw io::InputError(path, "line " + std::to_string(lines.line_number()), "expected one time [s], got " + io::quoted(line));
    t.push_back(v);
  }
  if (t.size() < frames)
    throw io::InputError(path, "", std::to_string(t.size()) + " times for " + std::to_string(frames) + " frames");
  return t;
}

/// --crs: a trajectory that states its world frame is converted; one that does not (a foreign
/// TUM / KITTI file) is declared to be in that CRS.
tj::PoseTrajectory apply_crs(tj::PoseTrajectory traj, const std::string& crs) {
  if (crs.empty()) return traj;
  tj::WorldFrame target;
  target.kind = tj::WorldFrame::Kind::Utm;
  target.zone = tj::utm_zone_from_epsg(crs);
  if (traj.world.kind == tj::WorldFrame::Kind::Unspecified) {
    traj.world = target;
    return traj;
  }
  return tj::to_world_frame(traj, target);
}

std::string fmt(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

int run_georef(const GeorefArgs& a) {
  if (fs::path(a.out).extension() != ".las" && fs::path(a.out).extension() != ".LAS")
    throw std::invalid_argument("--out " + a.out + ": georef writes LAS (.las)");
  if (a.deskew != "on" && a.deskew != "off") throw std::invalid_argument("--deskew: expected on or off, got '" + a.deskew + "'");
  // Inputs first: a bad one fails before any work, naming its file.
  tj::TrajectoryReadOptions ro;
  if (!a.trajectory_format.empty()) ro.format = tj::parse_trajectory_format(a.trajectory_format);
  const tj::PoseTrajectory traj = apply_crs(tj::read_trajectory(a.trajectory, ro), a.crs);
  const pipeline::ScannerCalibration calib = pipeline::read_scanner_calibration(a.calib);
  const std::vector<std::string> files = scan_files(a.scans);
  std::vector<double> starts;
  if (!a.frame_times.empty()) starts = read_frame_times(a.frame_times, files.size());

  pipeline::GeoreferenceOptions go;
  go.deskew = a.deskew == "on";
  go.min_range_m = a.min_range;
  if (a.max_range > 0.0) go.max_range_m = a.max_range;
  const pipeline::Georeferencer g(traj, calib.T_body_scanner(), go);

  pipeline::FrameSource source;
  source.count = files.size();
  source.name = [&files](std::size_t i) { return files[i]; };
  source.load = [&](std::size_t i, pipeline::ScanFrame& f) {
    f.cloud = io::read_point_cloud(files[i]);
    if (!starts.empty()) f.timing = pipeline::FrameTiming{starts[i], starts[i] + a.sweep_duration, 0.0, true};
    if (!f.cloud.has_time() && !f.timing)
      throw io::InputError(files[i], "", "no per-point time field; give the sweep start times with --frame-times");
  };
  pipeline::LasOutputOptions lo;
  lo.resolution_m = a.resolution;
  lo.voxel_m = a.voxel;
  lo.threads = a.threads;
  const bool show = !a.quiet && ::isatty(2);  // progress for people, not for logs
  const pipeline::GeoreferenceSummary s =
      pipeline::georeference_to_las(g, source, a.out, lo, [&](std::size_t done, std::size_t total, std::uint64_t points) {
        if (show) std::fprintf(stderr, "\rgeoref: frame %zu/%zu, %llu points", done, total, static_cast<unsigned long long>(points));
      });
  if (show) std::fprintf(stderr, "\n");

  const pipeline::FrameStats& p = s.points;
  std::printf("georeg georef: %s\n", a.out.c_str());
  std::printf("  frames: %zu\n", s.frames);
  std::printf("  points_in: %zu\n", p.points_in);
  std::printf("  points_written: %llu\n", static_cast<unsigned long long>(s.points_written));
  std::printf("  dropped: range %zu, angle %zu, no_pose %zu, invalid %zu, voxel %llu\n", p.dropped_range, p.dropped_angle,
              p.dropped_no_pose, p.dropped_invalid, static_cast<unsigned long long>(s.dropped_voxel));
  std::printf("  world: %s\n", tj::world_frame_string(traj.world).c_str());
  std::printf("  deskew: %s\n", a.deskew.c_str());
  if (s.points_written > 0) {
    std::printf("  time_span_s: %s %s (%s s)\n", fmt(s.t_min_s, 6).c_str(), fmt(s.t_max_s, 6).c_str(),
                fmt(s.t_max_s - s.t_min_s, 6).c_str());
    std::printf("  bounds_min_m: %s %s %s\n", fmt(s.bounds.min().x(), 4).c_str(), fmt(s.bounds.min().y(), 4).c_str(),
                fmt(s.bounds.min().z(), 4).c_str());
    std::printf("  bounds_max_m: %s %s %s\n", fmt(s.bounds.max().x(), 4).c_str(), fmt(s.bounds.max().y(), 4).c_str(),
                fmt(s.bounds.max().z(), 4).c_str());
  }
  if (s.has_sigmas) {
    std::printf("  trajectory_sigma_horizontal_m: %s %s\n", fmt(s.sigma_horizontal_min_m, 4).c_str(),
                fmt(s.sigma_horizontal_max_m, 4).c_str());
    std::printf("  trajectory_sigma_vertical_m: %s %s\n", fmt(s.sigma_vertical_min_m, 4).c_str(),
                fmt(s.sigma_vertical_max_m, 4).c_str());
    if (std::isfinite(s.sigma_attitude_max_rad))
      std::printf("  trajectory_sigma_attitude_deg: %s %s\n", fmt(s.sigma_attitude_min_rad * 180.0 / kPi, 4).c_str(),
                  fmt(s.sigma_attitude_max_rad * 180.0 / kPi, 4).c_str());
  }
  std::printf("  speed: %.1f M points/s per thread (transform), %d thread%s\n", s.points_per_s_per_thread / 1e6, a.threads,
              a.threads == 1 ? "" : "s");
  return 0;
}

}  // namespace

void add_georef_command(CLI::App& app, Command& run) {
  auto a = std::make_shared<GeorefArgs>();
  CLI::App* cmd = app.add_subcommand("georef", "Georeference scanner frames with a trajectory and a calibration into LAS 1.4");
  cmd->add_option("--trajectory", a->trajectory, "trajectory file: TUM (.tum/.txt), KITTI (.kitti) or georeg CSV (.csv)")->required();
  cmd->add_option("--trajectory-format", a->trajectory_format, "tum, kitti or csv (default: by extension)");
  cmd->add_option("--scans", a->scans, "scan folder (its point-cloud files in name order) or files, one frame each")->required();
  cmd->add_option("--calib", a->calib, "calib.yaml: lever_arm_m, boresight_deg [roll, pitch, yaw] and their sigmas")->required();
  cmd->add_option("--out", a->out, "LAS file to write (point format 6/7, GPS time = point time, point source id = frame)")->required();
  cmd->add_option("--crs", a->crs, "EPSG:326zz/327zz: output UTM zone (converts a trajectory with a stated frame, declares one without)");
  cmd->add_option("--deskew", a->deskew, "on: each point with the pose at its own time; off: one pose per frame (its start)");
  cmd->add_option("--voxel", a->voxel, "keep the first point of each voxel of this size [m] (0: all)");
  cmd->add_option("--threads", a->threads, "worker threads (output identical for any count)")->check(CLI::PositiveNumber);
  cmd->add_option("--frame-times", a->frame_times, "sweep start time per frame, one per line, for scans without point times (first firing at azimuth 0, clockwise, as Velodyne)");
  cmd->add_option("--sweep-duration", a->sweep_duration, "sweep duration [s] with --frame-times (default 0.1)")->check(CLI::PositiveNumber);
  cmd->add_option("--min-range", a->min_range, "drop points closer than this [m]");
  cmd->add_option("--max-range", a->max_range, "drop points farther than this [m] (0: no limit)");
  cmd->add_option("--resolution", a->resolution, "LAS coordinate resolution [m] (default 0.0001)")->check(CLI::PositiveNumber);
  cmd->add_flag("--quiet", a->quiet, "no progress on stderr");
  cmd->callback([&run, a]() { run = [a]() { return run_georef(*a); }; });
}

}  // namespace georeg::apps
