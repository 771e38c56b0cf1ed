// `georeg trajectory --config traj.yaml --out traj.csv [--smooth] [--set key=value ...]`: the 3-D
// INS/GNSS/odometer filter or a planar model (and smoother) on the streams the YAML names, writing the trajectory
// CSV, a per-update test log, and a summary. `georeg trajectory evaluate` is its subcommand
// (apps/cmd_trajectory_evaluate.cpp).

#include "apps/commands.hpp"
#include "core/constants.hpp"
#include "pipeline/navigation/planar_run.hpp"
#include "pipeline/navigation/trajectory_config.hpp"
#include "trajectory/ins/ins_output.hpp"
#include "trajectory/ins/ins_smoother.hpp"
#include "trajectory/poses/pose_trajectory_io.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>

namespace georeg::apps {

namespace {

namespace tj = georeg::trajectory;

struct TrajectoryArgs {
  std::string config, out, tests_log, model;  // model empty: the YAML's
  std::string frame = "local";                  // local | utm | EPSG:<utm code>
  std::vector<std::string> overrides;
  bool smooth = false, quiet = false;
};

/// The output world frame: the filter's local ENU frame, the standard UTM zone of its origin, or
/// a named WGS 84 / UTM zone.
tj::WorldFrame output_frame(const std::string& frame, const tj::Geodetic& origin) {
  tj::WorldFrame w;
  if (frame == "local") {
    w.kind = tj::WorldFrame::Kind::LocalEnu;
    w.origin = origin;
    return w;
  }
  if (frame == "utm") {
    w.kind = tj::WorldFrame::Kind::Utm;
    w.zone = tj::geodetic_to_utm(origin).zone;
    return w;
  }
  w = tj::parse_world_frame(frame);
  if (w.kind != tj::WorldFrame::Kind::Utm)
    throw std::invalid_argument("--frame '" + frame + "': expected local, utm or EPSG:<WGS 84 / UTM code>");
  return w;
}

/// The trajectory in the format of the file name: georeg CSV (.csv) with velocities and sigmas,
/// or poses only (.tum, .txt, .kitti), in the --frame world frame.
void write_solution(const TrajectoryArgs& a, const tj::WorldFrame& frame, const tj::NavigationSolution& local) {
  const tj::NavigationSolution solution = tj::to_world_frame(local, frame);
  if (tj::trajectory_format_from_path(a.out) == tj::TrajectoryFormat::GeoregCsv)
    tj::write_navigation_csv(a.out, solution);
  else
    tj::write_trajectory(a.out, tj::to_pose_trajectory(solution));
}

int run_planar_model(const TrajectoryArgs& a, const pipeline::TrajectoryConfig& c, const std::string& log) {
  const pipeline::PlanarRun run = pipeline::run_planar(c, pipeline::planar_model_from_cli(c.model), a.smooth);
  write_solution(a, output_frame(a.frame, c.origin), run.solution);
  pipeline::write_planar_test_log(log, run);
  std::size_t updates = 0, failed = 0, excluded = 0, inflated = 0;
  for (const auto& e : run.epochs) {
    if (e.input_only) continue;
    ++updates;
    failed += !e.first_test.global_passed;
    excluded += e.test.num_excluded;
    inflated += e.q_inflation > 1.0;
  }
  std::printf("georeg trajectory: %zu epochs (%s, %s) from %zu IMU samples, %zu GNSS fixes, %zu odometer samples\n",
              run.solution.epochs.size(), c.model.c_str(), a.smooth ? "smoothed" : "forward filter", c.imu_samples,
              c.gnss_fixes, c.odometer_samples);
  std::printf("  %zu updates, global test failed %zu, observations excluded %zu, process noise inflated %zu\n", updates,
              failed, excluded, inflated);
  std::printf("  wrote %s and %s\n", a.out.c_str(), log.c_str());
  return 0;
}

int run_trajectory(const TrajectoryArgs& a) {
  if (a.config.empty()) throw std::invalid_argument("--config is required (or use `georeg trajectory evaluate`)");
  if (a.out.empty()) throw std::invalid_argument("--out is required");
  std::vector<std::string> overrides = a.overrides;
  if (!a.model.empty()) overrides.push_back("model=" + a.model);
  const pipeline::TrajectoryConfig c = pipeline::load_trajectory_config(a.config, overrides);
  const tj::WorldFrame out_frame = output_frame(a.frame, c.origin);  // checked before any work
  const std::string log = a.tests_log.empty() ? std::filesystem::path(a.out).replace_extension(".tests.csv").string() : a.tests_log;
  if (c.model != "ins") return run_planar_model(a, c, log);
  const tj::TangentFrame frame(c.origin);
  tj::InsSolution s = tj::run_ins_filter(c.inputs, c.options, frame, [&](double f) {
    if (!a.quiet) std::fprintf(stderr, "\rforward filter %3.0f %%", 100.0 * f);
  });
  if (!a.quiet) std::fprintf(stderr, "\n");
  if (a.smooth) tj::smooth_ins(s, c.options);

  write_solution(a, out_frame, tj::to_navigation_solution(s, c.time_scale));
  tj::write_ins_test_log(log, s);

  // Summary: epochs, rejections per sensor, final sigmas and calibration states.
  struct Count {
    std::size_t updates = 0, failed = 0, excluded = 0, inflated = 0;
  };
  std::map<std::string, Count> counts;
  for (const auto& u : s.updates) {
    Count& k = counts[tj::to_string(u.sensor)];
    ++k.updates;
    k.failed += !u.test.global_passed;
    k.excluded += u.test.num_excluded;
    k.inflated += u.system_noise_inflated;
  }
  const auto& last = s.epochs.back();
  const auto& n = last.nominal;
  namespace ins = tj::ins;
  auto sd = [&](int i) { return std::sqrt(last.P(i, i)); };
  std::printf("georeg trajectory: %zu epochs (%s) from %zu IMU samples, %zu GNSS fixes, %zu odometer samples; %.1f s\n",
              s.epochs.size(), a.smooth ? "smoothed" : "forward filter", c.imu_samples, c.gnss_fixes, c.odometer_samples,
              n.nav.t_s - s.alignment_time_s);
  if (s.imu_samples_dropped || s.imu_gaps || s.gnss_dropped || s.odometer_dropped)
    std::printf("  time not increasing, dropped: %zu IMU, %zu GNSS, %zu odometer samples; %zu IMU gaps bridged\n",
                s.imu_samples_dropped, s.gnss_dropped, s.odometer_dropped, s.imu_gaps);
  for (const auto& [sensor, k] : counts)
    std::printf("  %-14s %6zu updates, global test failed %zu, observations excluded %zu, system noise inflated %zu\n",
                sensor.c_str(), k.updates, k.failed, k.excluded, k.inflated);
  std::printf("  final sigma: position %.3f %.3f %.3f m, heading %.3f deg\n", sd(ins::kPos), sd(ins::kPos + 1), sd(ins::kPos + 2),
              sd(ins::kAtt + 2) * 180.0 / kPi);
  std::printf("  GNSS lever arm %.3f %.3f %.3f m (+- %.3f %.3f %.3f), latency %.3f +- %.3f s (prior from %s)\n",
              n.gnss_lever_arm.x(), n.gnss_lever_arm.y(), n.gnss_lever_arm.z(), sd(ins::kLeverArm), sd(ins::kLeverArm + 1),
              sd(ins::kLeverArm + 2), n.gnss_latency_s, sd(ins::kGnssLatency), c.latency_source.c_str());
  std::printf("  odometer scale error %.5f +- %.5f, mounting pitch %.2f +- %.2f yaw %.2f +- %.2f deg, gyro bias %.5f "
              "%.5f %.5f rad/s\n",
              n.odometer_scale_error, sd(ins::kOdoScale), n.mount_pitch_yaw.x() * 180.0 / kPi,
              sd(ins::kMount) * 180.0 / kPi, n.mount_pitch_yaw.y() * 180.0 / kPi, sd(ins::kMount + 1) * 180.0 / kPi,
              n.gyro_bias.x(), n.gyro_bias.y(), n.gyro_bias.z());
  if (!s.variance_components.empty()) {
    const std::string vce_log = std::filesystem::path(a.out).replace_extension(".variance.csv").string();
    tj::write_variance_components_csv(vce_log, s.variance_components);
    for (std::size_t g = 0; g < tj::kNumObservationGroups; ++g) {
      const tj::PooledVarianceComponent p =
          tj::pool_variance_components(s.variance_components, static_cast<tj::ObservationGroup>(g));
      if (p.windows == 0) continue;
      std::printf("  variance factor %-14s %.3f +- %.3f (sigma x %.2f), rejected in %zu of %zu windows; "
                  "innovation lag-1 correlation %.2f%s\n",
                  tj::to_string(p.group), p.variance_factor, p.variance_factor_sd, std::sqrt(p.variance_factor),
                  p.rejected, p.windows, p.mean_lag1_autocorrelation,
                  p.not_white ? " (not white: the factor is the white part only)" : "");
    }
    std::printf("  wrote %s, %s and %s\n", a.out.c_str(), log.c_str(), vce_log.c_str());
    return 0;
  }
  std::printf("  wrote %s and %s\n", a.out.c_str(), log.c_str());
  return 0;
}

}  // namespace

void add_trajectory_command(CLI::App& app, Command& run) {
  auto a = std::make_shared<TrajectoryArgs>();
  CLI::App* cmd = app.add_subcommand("trajectory", "Estimate a trajectory from GNSS, IMU and odometer (or evaluate one)");
  cmd->require_subcommand(0, 1);
  cmd->add_option("--config", a->config, "YAML naming streams, column maps, lever arms, noise and test levels");
  cmd->add_option("--out", a->out, "trajectory CSV to write (time, E/N/U, lat/lon/h, roll/pitch/heading, velocity, sigmas)");
  cmd->add_flag("--smooth", a->smooth, "Rauch-Tung-Striebel smoother after the forward filter (post-processing)");
  cmd->add_option("--model", a->model, "ins (3-D error-state filter) or planar-straight|planar-circle|planar-kinematic; default: the YAML's model")
      ->check(CLI::IsMember({"ins", "planar-straight", "planar-circle", "planar-kinematic"}));
  cmd->add_option("--set", a->overrides, "override a YAML key: --set gnss.sigma_m=[2,2,4] (repeatable)");
  cmd->add_option("--frame", a->frame, "output coordinates: local (ENU at the first fix), utm (its standard zone) or "
                                      "EPSG:326zz / 327zz")
      ->default_val("local");
  cmd->add_option("--tests-log", a->tests_log, "per-update test log CSV (default: OUT with .tests.csv)");
  cmd->add_flag("--quiet", a->quiet, "no progress on stderr");
  add_trajectory_evaluate_command(*cmd, run);
  CLI::App* evaluate = cmd->get_subcommand("evaluate");
  cmd->callback([&run, a, evaluate]() {
    if (evaluate->parsed()) return;
    run = [a]() { return run_trajectory(*a); };
  });
}

}  // namespace georeg::apps
