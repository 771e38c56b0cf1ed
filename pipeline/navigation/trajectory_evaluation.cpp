#include "pipeline/navigation/trajectory_evaluation.hpp"

#include "core/constants.hpp"
#include "io/json_file.hpp"
#include "io/text_parse.hpp"
#include "trajectory/poses/pose_trajectory_io.hpp"

#include <cmath>
#include <stdexcept>
#include <string_view>

namespace georeg::pipeline {

namespace {

namespace gt = georeg::trajectory;

double parse_number(const std::string& option, std::string_view text) {
  double v = 0.0;
  if (!io::parse_double(text, v) || !std::isfinite(v))
    throw std::invalid_argument(option + ": " + io::quoted(text) + " is not a finite number");
  return v;
}

/// "t0:t1", ":t1", "t0:" [s].
void parse_window(const std::string& text, gt::EvaluateOptions& o) {
  const std::size_t colon = text.find(':');
  if (colon == std::string::npos)
    throw std::invalid_argument("--window: " + io::quoted(text) + " expected t0:t1 in seconds (either may be empty)");
  const std::string_view a = std::string_view(text).substr(0, colon), b = std::string_view(text).substr(colon + 1);
  if (!a.empty()) o.window_start_s = parse_number("--window", a);
  if (!b.empty()) o.window_end_s = parse_number("--window", b);
}

/// "10m", "1s", "none".
void parse_rpe_delta(const std::string& text, gt::EvaluateOptions& o) {
  if (text == "none" || text == "off") {
    o.rpe = false;
    return;
  }
  const char* expected = " expected a delta with its unit: 10m (reference path length), 1s, or none";
  if (text.size() < 2) throw std::invalid_argument("--rpe-delta: " + io::quoted(text) + expected);
  const char unit = text.back();
  if (unit == 'm') {
    o.rpe_unit = gt::DeltaUnit::Metres;
  } else if (unit == 's') {
    o.rpe_unit = gt::DeltaUnit::Seconds;
  } else {
    throw std::invalid_argument("--rpe-delta: " + io::quoted(text) + expected);
  }
  o.rpe_delta = parse_number("--rpe-delta", std::string_view(text).substr(0, text.size() - 1));
}

gt::PoseTrajectory read(const std::string& path, const std::string& format, const std::string& times, double rate) {
  gt::TrajectoryReadOptions o;
  if (!format.empty()) o.format = gt::parse_trajectory_format(format);
  o.kitti.times_path = times;
  o.kitti.rate_hz = rate;
  return gt::read_trajectory(path, o);
}

/// NaN (a metric that does not apply, e.g. heading of positions-only fixes) as null.
nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

void TrajectoryEvaluationJob::validate() const {
  if (!ref_lever_m.empty() && ref_lever_m.size() != 3)
    throw std::invalid_argument("--ref-lever: expected x,y,z [m], got " + std::to_string(ref_lever_m.size()) +
                                " values");
  if (!ref_boresight_deg.empty() && ref_boresight_deg.size() != 3)
    throw std::invalid_argument("--ref-boresight: expected roll,pitch,yaw [deg], got " +
                                std::to_string(ref_boresight_deg.size()) + " values");
}

gt::EvaluateOptions evaluate_options(const TrajectoryEvaluationJob& job) {
  job.validate();
  gt::EvaluateOptions o;
  o.alignment = gt::parse_alignment(job.alignment);
  o.time_offset_s = job.time_offset_s;
  o.max_gap_s = job.max_gap_s;
  if (!job.window.empty()) parse_window(job.window, o);
  parse_rpe_delta(job.rpe_delta, o);
  if (!job.ref_lever_m.empty()) o.T_est_ref_body.translation() = Eigen::Vector3d(job.ref_lever_m.data());
  if (!job.ref_boresight_deg.empty()) {  // roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll), body axes
    const std::vector<double>& a = job.ref_boresight_deg;
    o.T_est_ref_body.linear() = (Eigen::AngleAxisd(a[2] * kRadPerDeg, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(a[1] * kRadPerDeg, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(a[0] * kRadPerDeg, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
  }
  o.validate();
  return o;
}

nlohmann::json trajectory_metrics_json(const gt::MetricsResult& r, const TrajectoryEvaluationJob& job) {
  nlohmann::json j;
  j["estimate"] = r.estimate_name;
  j["reference"] = r.reference_name;
  j["frame"] = r.frame;
  j["ate_h_rms_m"] = number_or_null(r.ate_h_rms_m);
  j["ate_3d_rms_m"] = number_or_null(r.ate_3d_rms_m);
  j["ate_up_rms_m"] = number_or_null(r.ate_up_rms_m);
  j["heading_rms_deg"] = number_or_null(r.heading_rms_deg);
  j["max_h_error_m"] = number_or_null(r.max_h_error_m);
  j["ate_h_mean_m"] = number_or_null(r.ate_h_mean_m);
  j["ate_h_median_m"] = number_or_null(r.ate_h_median_m);
  j["ate_3d_mean_m"] = number_or_null(r.ate_3d_mean_m);
  j["ate_3d_median_m"] = number_or_null(r.ate_3d_median_m);
  j["max_3d_error_m"] = number_or_null(r.max_3d_error_m);
  j["ate_up_mean_m"] = number_or_null(r.ate_up_mean_m);
  j["along_track_rms_m"] = number_or_null(r.along_track_rms_m);
  j["along_track_mean_m"] = number_or_null(r.along_track_mean_m);
  j["cross_track_rms_m"] = number_or_null(r.cross_track_rms_m);
  j["cross_track_mean_m"] = number_or_null(r.cross_track_mean_m);
  j["heading_mean_deg"] = number_or_null(r.heading_mean_deg);
  j["max_heading_error_deg"] = number_or_null(r.max_heading_error_deg);
  j["roll_rms_deg"] = number_or_null(r.roll_rms_deg);
  j["pitch_rms_deg"] = number_or_null(r.pitch_rms_deg);
  j["rpe"] = {{"pairs", r.rpe_num_pairs},
              {"trans_rms_m", number_or_null(r.rpe_trans_rms_m)},
              {"trans_mean_m", number_or_null(r.rpe_trans_mean_m)},
              {"trans_max_m", number_or_null(r.rpe_trans_max_m)},
              {"rot_rms_deg", number_or_null(r.rpe_rot_rms_deg)},
              {"rot_mean_deg", number_or_null(r.rpe_rot_mean_deg)}};
  j["counts"] = {{"estimate", r.num_estimate},
                 {"reference", r.num_reference},
                 {"matched", r.num_matched},
                 {"outside_window", r.num_outside_window},
                 {"outside_reference", r.num_outside_reference},
                 {"in_reference_gap", r.num_in_gap},
                 {"with_attitude", r.num_attitude},
                 {"along_cross_track", r.num_track}};
  nlohmann::json T = nlohmann::json::array();
  const Eigen::Matrix4d M = r.T_ref_est.matrix();
  for (int i = 0; i < 4; ++i) T.push_back({M(i, 0), M(i, 1), M(i, 2), M(i, 3)});
  j["alignment"] = {{"method", gt::to_string(r.options.alignment)}, {"T_ref_est", T}, {"scale", r.scale}};
  const gt::EvaluateOptions& o = r.options;
  const std::vector<double> zero{0, 0, 0};
  j["settings"] = {{"estimate_format", job.estimate_format.empty() ? "by extension" : job.estimate_format},
                   {"reference_format", job.reference_format.empty() ? "by extension" : job.reference_format},
                   {"time_offset_s", o.time_offset_s},
                   {"max_gap_s", number_or_null(o.max_gap_s)},
                   {"window_start_s", number_or_null(o.window_start_s)},
                   {"window_end_s", number_or_null(o.window_end_s)},
                   {"alignment", gt::to_string(o.alignment)},
                   {"rpe", o.rpe},
                   {"rpe_delta", o.rpe_delta},
                   {"rpe_unit", o.rpe_unit == gt::DeltaUnit::Seconds ? "s" : "m"},
                   {"min_track_speed_mps", o.min_track_speed_mps},
                   {"ref_lever_m", job.ref_lever_m.empty() ? zero : job.ref_lever_m},
                   {"ref_boresight_deg", job.ref_boresight_deg.empty() ? zero : job.ref_boresight_deg},
                   {"association", "reference interpolated at estimate times: linear position, SLERP attitude"}};
  j["warnings"] = r.warnings;
  return j;
}

gt::MetricsResult evaluate_trajectories(const TrajectoryEvaluationJob& job) {
  const gt::EvaluateOptions o = evaluate_options(job);
  const gt::PoseTrajectory est = read(job.estimate, job.estimate_format, job.estimate_times, job.kitti_rate_hz);
  const gt::PoseTrajectory ref = read(job.reference, job.reference_format, job.reference_times, job.kitti_rate_hz);
  gt::MetricsResult r = gt::evaluate(est, ref, o);
  if (!job.out.empty()) io::write_json_file(job.out, trajectory_metrics_json(r, job));
  return r;
}

}  // namespace georeg::pipeline
