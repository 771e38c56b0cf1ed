// `georeg trajectory evaluate`: ATE / RPE of an estimated trajectory against a reference
// (trajectory/poses/evaluate.hpp), written as metrics.json with the settings used, plus a short summary.

#include "apps/commands.hpp"

#include "core/constants.hpp"
#include "io/error.hpp"
#include "io/text_parse.hpp"
#include "pipeline/scan_registration/registration_report.hpp"
#include "trajectory/poses/evaluate.hpp"
#include "trajectory/poses/pose_trajectory_io.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace georeg::apps {

namespace {

namespace gt = georeg::trajectory;

struct EvaluateArgs {
  std::string est, ref, out;
  std::string est_format, ref_format;  // empty: by extension
  std::string est_times, ref_times;    // KITTI times files
  double kitti_rate_hz = 0.0;
  std::string window;                  // "t0:t1", either side may be empty
  std::string align = "none";
  std::string rpe_delta = "1s";
  double time_offset_s = 0.0;
  double max_gap_s = 1.0;
  std::vector<double> ref_lever_m, ref_boresight_deg;  // the reference's body in the estimate's
};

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

nlohmann::json metrics_json(const gt::MetricsResult& r, const EvaluateArgs& a) {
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
  j["settings"] = {{"estimate_format", a.est_format.empty() ? "by extension" : a.est_format},
                   {"reference_format", a.ref_format.empty() ? "by extension" : a.ref_format},
                   {"time_offset_s", o.time_offset_s},
                   {"max_gap_s", number_or_null(o.max_gap_s)},
                   {"window_start_s", number_or_null(o.window_start_s)},
                   {"window_end_s", number_or_null(o.window_end_s)},
                   {"alignment", gt::to_string(o.alignment)},
                   {"rpe", o.rpe},
                   {"rpe_delta", o.rpe_delta},
                   {"rpe_unit", o.rpe_unit == gt::DeltaUnit::Seconds ? "s" : "m"},
                   {"min_track_speed_mps", o.min_track_speed_mps},
                   {"ref_lever_m", a.ref_lever_m.empty() ? std::vector<double>{0, 0, 0} : a.ref_lever_m},
                   {"ref_boresight_deg", a.ref_boresight_deg.empty() ? std::vector<double>{0, 0, 0} : a.ref_boresight_deg},
                   {"association", "reference interpolated at estimate times: linear position, SLERP attitude"}};
  j["warnings"] = r.warnings;
  return j;
}

int evaluate(const EvaluateArgs& a) {
  gt::EvaluateOptions o;
  o.alignment = gt::parse_alignment(a.align);
  o.time_offset_s = a.time_offset_s;
  o.max_gap_s = a.max_gap_s;
  if (!a.window.empty()) parse_window(a.window, o);
  parse_rpe_delta(a.rpe_delta, o);
  if (!a.ref_lever_m.empty()) o.T_est_ref_body.translation() = Eigen::Vector3d(a.ref_lever_m.data());
  if (!a.ref_boresight_deg.empty()) {  // roll, pitch, yaw: R = Rz(yaw) Ry(pitch) Rx(roll), body axes
    const double d = kPi / 180.0;
    o.T_est_ref_body.linear() = (Eigen::AngleAxisd(a.ref_boresight_deg[2] * d, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(a.ref_boresight_deg[1] * d, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(a.ref_boresight_deg[0] * d, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
  }
  o.validate();
  const gt::PoseTrajectory est = read(a.est, a.est_format, a.est_times, a.kitti_rate_hz);
  const gt::PoseTrajectory ref = read(a.ref, a.ref_format, a.ref_times, a.kitti_rate_hz);
  const gt::MetricsResult r = gt::evaluate(est, ref, o);
  pipeline::write_json_file(a.out, metrics_json(r, a));
  std::printf("georeg trajectory evaluate: %s vs %s -> %s\n  %s\n", a.est.c_str(), a.ref.c_str(), a.out.c_str(),
              r.brief_report().c_str());
  return 0;
}

}  // namespace

void add_trajectory_evaluate_command(CLI::App& trajectory_subcommand, Command& run) {
  auto a = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = trajectory_subcommand.add_subcommand(
      "evaluate", "ATE / RPE of an estimated trajectory against a reference (like evo_ape / evo_rpe)");
  const char* formats = "tum | kitti | csv | comma2k19 | comma2k19-gnss (default: by extension .tum/.txt, .kitti, .csv)";
  cmd->add_option("--est", a->est, "Estimated trajectory")->required();
  cmd->add_option("--ref", a->ref, "Reference trajectory")->required();
  cmd->add_option("--out", a->out, "metrics.json to write")->required();
  cmd->add_option("--est-format", a->est_format, formats);
  cmd->add_option("--ref-format", a->ref_format, formats);
  cmd->add_option("--est-times", a->est_times, "KITTI: times file of --est (default: <est>.times)");
  cmd->add_option("--ref-times", a->ref_times, "KITTI: times file of --ref (default: <ref>.times)");
  cmd->add_option("--kitti-rate", a->kitti_rate_hz, "KITTI: times from this rate [Hz] from 0 s instead of a file");
  cmd->add_option("--window", a->window, "Evaluate only t0:t1 [s] on the reference's time axis (either side may be empty)");
  cmd->add_option("--align", a->align, "none | se3 | sim3 | origin (Umeyama 1991 for se3 / sim3)")->capture_default_str();
  cmd->add_option("--rpe-delta", a->rpe_delta, "RPE over a delta: 10m (reference path) | 1s | none")->capture_default_str();
  cmd->add_option("--time-offset", a->time_offset_s, "Added to estimate times [s] before association")->capture_default_str();
  cmd->add_option("--ref-lever", a->ref_lever_m,
                  "x,y,z [m]: the reference's body origin in the estimate's body frame, from a calibration")
      ->expected(3)->delimiter(',');
  cmd->add_option("--ref-boresight", a->ref_boresight_deg,
                  "roll,pitch,yaw [deg]: the reference's body axes in the estimate's (z-y-x), from a calibration")
      ->expected(3)->delimiter(',');
  cmd->add_option("--max-gap", a->max_gap_s, "Longest reference step interpolated across [s]")->capture_default_str();
  cmd->callback([&run, a]() { run = [a]() { return evaluate(*a); }; });
}

}  // namespace georeg::apps
