#include "pipeline/navigation/trajectory_run.hpp"

#include "core/constants.hpp"
#include "core/format.hpp"
#include "trajectory/ins/ins_output.hpp"
#include "trajectory/ins/ins_smoother.hpp"
#include "trajectory/poses/pose_trajectory_io.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace georeg::pipeline {

namespace {

namespace tj = georeg::trajectory;

/// The trajectory in the format of the file name: georeg CSV (.csv) with velocities and sigmas,
/// or poses only (.tum, .txt, .kitti), in the output world frame.
void write_solution(const std::string& path, const tj::WorldFrame& frame, const tj::NavigationSolution& local) {
  const tj::NavigationSolution solution = tj::to_world_frame(local, frame);
  if (tj::trajectory_format_from_path(path) == tj::TrajectoryFormat::GeoregCsv)
    tj::write_navigation_csv(path, solution);
  else
    tj::write_trajectory(path, tj::to_pose_trajectory(solution));
}

std::string planar_summary(const TrajectoryJob& job, const TrajectoryRun& r) {
  const PlanarRun& run = *r.planar;
  const TrajectoryConfig& c = r.config;
  std::size_t updates = 0, failed = 0, excluded = 0, inflated = 0;
  for (const auto& e : run.epochs) {
    if (e.input_only) continue;
    ++updates;
    failed += !e.first_test.global_passed;
    excluded += e.test.num_excluded;
    inflated += e.q_inflation > 1.0;
  }
  return format("georeg trajectory: %zu epochs (%s, %s) from %zu IMU samples, %zu GNSS fixes, %zu odometer samples\n",
                run.solution.epochs.size(), c.model.c_str(), job.smooth ? "smoothed" : "forward filter", c.imu_samples,
                c.gnss_fixes, c.odometer_samples) +
         format("  %zu updates, global test failed %zu, observations excluded %zu, process noise inflated %zu\n",
                updates, failed, excluded, inflated) +
         format("  wrote %s and %s\n", r.written[0].c_str(), r.written[1].c_str());
}

/// Rejections per sensor: updates, global tests failed, observations excluded, noise inflated.
std::string sensor_test_lines(const tj::InsSolution& s) {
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
  std::string out;
  for (const auto& [sensor, k] : counts)
    out += format("  %-14s %6zu updates, global test failed %zu, observations excluded %zu, system noise inflated %zu\n",
                  sensor.c_str(), k.updates, k.failed, k.excluded, k.inflated);
  return out;
}

/// The final epoch's sigmas and calibration states.
std::string final_state_lines(const tj::InsSolution& s, const TrajectoryConfig& c) {
  const auto& last = s.epochs.back();
  const auto& n = last.nominal;
  namespace ins = tj::ins;
  const auto sd = [&](int i) { return std::sqrt(last.P(i, i)); };
  return format("  final sigma: position %.3f %.3f %.3f m, heading %.3f deg\n", sd(ins::kPos), sd(ins::kPos + 1),
                sd(ins::kPos + 2), sd(ins::kAtt + 2) * 180.0 / kPi) +
         format("  GNSS lever arm %.3f %.3f %.3f m (+- %.3f %.3f %.3f), latency %.3f +- %.3f s (prior from %s)\n",
                n.gnss_lever_arm.x(), n.gnss_lever_arm.y(), n.gnss_lever_arm.z(), sd(ins::kLeverArm),
                sd(ins::kLeverArm + 1), sd(ins::kLeverArm + 2), n.gnss_latency_s, sd(ins::kGnssLatency),
                c.latency_source.c_str()) +
         format("  odometer scale error %.5f +- %.5f, mounting pitch %.2f +- %.2f yaw %.2f +- %.2f deg, gyro bias %.5f "
                "%.5f %.5f rad/s\n",
                n.odometer_scale_error, sd(ins::kOdoScale), n.mount_pitch_yaw.x() * 180.0 / kPi,
                sd(ins::kMount) * 180.0 / kPi, n.mount_pitch_yaw.y() * 180.0 / kPi, sd(ins::kMount + 1) * 180.0 / kPi,
                n.gyro_bias.x(), n.gyro_bias.y(), n.gyro_bias.z());
}

/// The variance factor of each sensor group, pooled over the run's windows.
std::string variance_factor_lines(const tj::InsSolution& s) {
  std::string out;
  for (std::size_t g = 0; g < tj::kNumObservationGroups; ++g) {
    const tj::PooledVarianceComponent p =
        tj::pool_variance_components(s.variance_components, static_cast<tj::ObservationGroup>(g));
    if (p.windows == 0) continue;
    out += format("  variance factor %-14s %.3f +- %.3f (sigma x %.2f), rejected in %zu of %zu windows; "
                  "innovation lag-1 correlation %.2f%s\n",
                  tj::to_string(p.group), p.variance_factor, p.variance_factor_sd, std::sqrt(p.variance_factor),
                  p.rejected, p.windows, p.mean_lag1_autocorrelation,
                  p.not_white ? " (not white: the factor is the white part only)" : "");
  }
  return out;
}

std::string ins_summary(const TrajectoryJob& job, const TrajectoryRun& r) {
  const tj::InsSolution& s = *r.ins;
  const TrajectoryConfig& c = r.config;
  std::string out = format(
      "georeg trajectory: %zu epochs (%s) from %zu IMU samples, %zu GNSS fixes, %zu odometer samples; %.1f s\n",
      s.epochs.size(), job.smooth ? "smoothed" : "forward filter", c.imu_samples, c.gnss_fixes, c.odometer_samples,
      s.epochs.back().nominal.nav.t_s - s.alignment_time_s);
  if (s.imu_samples_dropped || s.imu_gaps || s.gnss_dropped || s.odometer_dropped)
    out += format("  time not increasing, dropped: %zu IMU, %zu GNSS, %zu odometer samples; %zu IMU gaps bridged\n",
                  s.imu_samples_dropped, s.gnss_dropped, s.odometer_dropped, s.imu_gaps);
  out += sensor_test_lines(s) + final_state_lines(s, c);
  if (!s.variance_components.empty()) out += variance_factor_lines(s);
  if (r.written.size() == 3) {
    out += format("  wrote %s, %s and %s\n", r.written[0].c_str(), r.written[1].c_str(), r.written[2].c_str());
  } else {
    out += format("  wrote %s and %s\n", r.written[0].c_str(), r.written[1].c_str());
  }
  return out;
}

}  // namespace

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

TrajectoryRun run_trajectory(const TrajectoryJob& job, const std::function<void(double)>& progress) {
  std::vector<std::string> overrides = job.overrides;
  if (!job.model.empty()) overrides.push_back("model=" + job.model);
  TrajectoryRun run;
  run.config = load_trajectory_config(job.config, overrides);
  const TrajectoryConfig& c = run.config;
  const tj::WorldFrame out_frame = output_frame(job.frame, c.origin);  // checked before any work
  const std::string log = job.tests_log.empty()
                              ? std::filesystem::path(job.out).replace_extension(".tests.csv").string()
                              : job.tests_log;
  run.written = {job.out, log};
  if (c.model != "ins") {
    run.planar = pipeline::run_planar(c, planar_model_from_cli(c.model), job.smooth);
    write_solution(job.out, out_frame, run.planar->solution);
    write_planar_test_log(log, *run.planar);
    return run;
  }
  const tj::TangentFrame frame(c.origin);
  run.ins = tj::run_ins_filter(c.inputs, c.options, frame, [&](double f) {
    if (progress) progress(f);
  });
  tj::InsSolution& s = *run.ins;
  if (job.smooth) tj::smooth_ins(s, c.options);
  write_solution(job.out, out_frame, tj::to_navigation_solution(s, c.time_scale));
  tj::write_ins_test_log(log, s);
  if (!s.variance_components.empty()) {
    const std::string vce_log = std::filesystem::path(job.out).replace_extension(".variance.csv").string();
    tj::write_variance_components_csv(vce_log, s.variance_components);
    run.written.push_back(vce_log);
  }
  return run;
}

std::string summary_text(const TrajectoryJob& job, const TrajectoryRun& run) {
  std::string out = run.planar ? planar_summary(job, run) : ins_summary(job, run);
  for (const std::string& w : run.config.warnings) out += "  warning: " + w + "\n";
  return out;
}

}  // namespace georeg::pipeline
