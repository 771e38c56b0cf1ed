#pragma once
// `georeg trajectory evaluate` as one call: read an estimated and a reference trajectory, compute
// ATE / RPE of the estimate against the reference (trajectory/poses/evaluate.hpp) and write the
// metrics with the settings used as metrics.json.
//
// The job holds the settings as text, the way a user writes them (the CLI's flags); errors about
// them name the flag ("--window: ...", "--rpe-delta: ...").

#include "trajectory/poses/evaluate.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace georeg::pipeline {

struct TrajectoryEvaluationJob {
  std::string estimate, reference;  ///< trajectory files
  std::string out;                  ///< metrics.json to write; empty: none
  /// tum | kitti | csv | comma2k19 | comma2k19-gnss (trajectory/poses/pose_trajectory_io.hpp);
  /// empty: by extension.
  std::string estimate_format, reference_format;
  std::string estimate_times, reference_times;  ///< KITTI times files (empty: <poses>.times)
  double kitti_rate_hz = 0.0;                   ///< KITTI: times from this rate from 0 s instead of a file
  /// Evaluate only "t0:t1" [s] on the reference's time axis; either side may be empty, and an
  /// empty window is no window.
  std::string window;
  std::string alignment = "none";  ///< none | se3 | sim3 | origin
  std::string rpe_delta = "1s";    ///< RPE over "10m" of reference path, "1s", or "none" (also "off")
  double time_offset_s = 0.0;      ///< added to estimate times before association [s]
  double max_gap_s = 1.0;          ///< longest reference step interpolated across [s]
  /// The reference's body in the estimate's body frame, from a calibration: origin x, y, z [m] and
  /// axes roll, pitch, yaw [deg] (R = Rz(yaw) Ry(pitch) Rx(roll)). Empty: zero.
  std::vector<double> ref_lever_m, ref_boresight_deg;

  /// Throws std::invalid_argument when a lever or boresight is given without exactly 3 values.
  void validate() const;
};

/// The evaluation settings the job's text gives, checked (EvaluateOptions::validate). Throws
/// std::invalid_argument naming the flag of bad text ("--window: ...", "--rpe-delta: ...", or
/// parse_alignment's message).
trajectory::EvaluateOptions evaluate_options(const TrajectoryEvaluationJob& job);

/// metrics.json: names, frame, every metric (NaN, for a metric that does not apply, as null), RPE,
/// counts, the alignment applied (T_ref_est 4x4 row-major, scale), "settings" and "warnings".
nlohmann::json trajectory_metrics_json(const trajectory::MetricsResult& result, const TrajectoryEvaluationJob& job);

/// Parses the settings, reads the estimate then the reference, evaluates and writes `out` (when
/// set). Throws std::invalid_argument for bad settings (a trajectory's format when its file is
/// read) and io::InputError naming a file that cannot be read; nothing is written then.
trajectory::MetricsResult evaluate_trajectories(const TrajectoryEvaluationJob& job);

}  // namespace georeg::pipeline
