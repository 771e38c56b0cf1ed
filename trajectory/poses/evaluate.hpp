#pragma once
// Trajectory evaluation against a reference, the way `evo` (evo_ape / evo_rpe, Grupp 2017) does
// it, with the error definitions of Sturm et al. 2012 ("A benchmark for the evaluation of RGB-D
// SLAM systems", IROS; the TUM RGB-D benchmark):
//   ATE (absolute trajectory error), their eq. (3)-(4): F_i = Q_i^-1 S P_i over associated poses,
//     after the alignment S; reported as the RMS (and mean, median, max) of its translation,
//     split here into horizontal, up, along-track and cross-track parts, plus attitude errors;
//   RPE (relative pose error), their eq. (1)-(2): E_i = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) for every
//     associated epoch i and the first associated j at least `delta` later (seconds) or farther
//     along the reference's path (metres), overlapping pairs as in the paper (evo's default takes
//     non-overlapping ones); RMS of |trans(E)| and of the rotation angle of E.
// P = estimate, Q = reference.
//
// Steps:
//  1. Frames: both trajectories are brought into one Cartesian world (navigation_solution.hpp
//     to_world_frame): the reference's own frame if it is LocalEnu or UTM, else (Ecef) the LocalEnu
//     frame at the reference's first position; horizontal = world x/y, up = world z. A trajectory
//     with an Unspecified frame is taken to be in the other's frame (a warning says so); two
//     Unspecified ones are compared as they are, z taken as up.
//  2. Association: estimate time t + time_offset_s inside [window_start_s, window_end_s] is looked
//     up in the reference (interpolation.hpp bracket_epochs): linear in position, SLERP
//     (slerp_shortest) in attitude, refused outside the reference's span or inside a reference
//     step longer than max_gap_s. Refused epochs are counted, not errors.
//  3. Alignment of the estimate onto the reference over the associated positions: none; SE(3) or
//     Sim(3) by Umeyama 1991 ("Least-squares estimation of transformation parameters between two
//     point patterns", IEEE PAMI 13(4):376, closed form via the SVD of the cross-covariance, with
//     the reflection guard of his eq. (39)-(43)); or origin (the first associated pose of the
//     estimate put onto the reference's: evo's --align_origin; position only without attitude).
//     Alignment fits the estimate to the reference, so it hides errors of those degrees of
//     freedom: none is the honest choice for georeferenced trajectories.
//  4. Errors. Along-track is the horizontal error along the reference's direction of travel (its
//     interpolation segment; skipped below min_track_speed_mps), cross-track positive to the LEFT
//     of it. Attitude errors compare roll / pitch / heading (navigation_solution.hpp convention)
//     of both in the level frame at the reference position, differences wrapped to +-180 deg; they
//     need attitude in both trajectories, else they are NaN and num_attitude is 0. RPE of a
//     positions-only trajectory uses identity rotations on both sides: the difference of world
//     displacements, rotation RPE NaN.
//
// Errors: invalid options and no associated epoch (with both time spans in the message) throw
// std::invalid_argument; frames that cannot be related throw too.

#include "trajectory/poses/pose_trajectory.hpp"

#include <Eigen/Geometry>

#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace georeg::trajectory {

enum class Alignment { None, Se3, Sim3, Origin };
/// "none", "se3", "sim3", "origin".
const char* to_string(Alignment a);
/// Inverse of to_string; throws std::invalid_argument listing the names.
Alignment parse_alignment(std::string_view name);

enum class DeltaUnit { Seconds, Metres };

struct EvaluateOptions {
  /// Added to estimate times before association [s] (t_ref = t_est + offset; evo's --t_offset).
  double time_offset_s = 0.0;
  /// Longest reference step interpolated across [s] (> 0; infinity: no limit).
  double max_gap_s = 1.0;
  /// Window on the reference time axis (t_est + offset) [s]; infinite bounds: no limit.
  double window_start_s = -std::numeric_limits<double>::infinity();
  double window_end_s = std::numeric_limits<double>::infinity();
  Alignment alignment = Alignment::None;
  /// RPE: off, or over `rpe_delta` seconds / metres of reference path (> 0).
  bool rpe = true;
  double rpe_delta = 1.0;
  DeltaUnit rpe_unit = DeltaUnit::Seconds;
  /// Along/cross-track split only where the reference moves at least this fast [m/s] (> 0):
  /// the direction of travel of a standing vehicle is noise.
  double min_track_speed_mps = 0.5;
  /// The reference's body frame in the estimate's body frame, from a calibration (e.g. a camera
  /// in the IMU frame): the estimate's poses are compared as T_world_est * T_est_ref. Identity
  /// by default. Never fitted here: fitting it to the reference would hide the attitude errors
  /// being measured. A translation needs an estimate with attitude.
  Eigen::Isometry3d T_est_ref_body = Eigen::Isometry3d::Identity();

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct MetricsResult {
  EvaluateOptions options;  ///< the settings used
  std::string estimate_name, reference_name;
  std::string frame;        ///< the common world frame (world_frame_string)
  std::vector<std::string> warnings;

  // Counts of estimate epochs.
  std::size_t num_estimate = 0;           ///< in the estimate file
  std::size_t num_reference = 0;          ///< reference poses
  std::size_t num_outside_window = 0;     ///< dropped by the window
  std::size_t num_outside_reference = 0;  ///< in the window but outside the reference's span
  std::size_t num_in_gap = 0;             ///< inside a reference step longer than max_gap_s
  std::size_t num_matched = 0;            ///< associated: the epochs all errors are computed over
  std::size_t num_attitude = 0;           ///< matched with attitude on both sides
  std::size_t num_track = 0;              ///< matched where the along/cross split applies

  /// Alignment applied to the estimate: p_aligned = scale * R * p + t (R, t in T_ref_est).
  Eigen::Isometry3d T_ref_est = Eigen::Isometry3d::Identity();
  double scale = 1.0;

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  // ATE [m] (translation part of F_i).
  double ate_3d_rms_m = kNaN, ate_3d_mean_m = kNaN, ate_3d_median_m = kNaN, max_3d_error_m = kNaN;
  double ate_h_rms_m = kNaN, ate_h_mean_m = kNaN, ate_h_median_m = kNaN, max_h_error_m = kNaN;
  double ate_up_rms_m = kNaN, ate_up_mean_m = kNaN;  ///< up: estimate minus reference
  double along_track_rms_m = kNaN, along_track_mean_m = kNaN;  ///< + = estimate ahead
  double cross_track_rms_m = kNaN, cross_track_mean_m = kNaN;  ///< + = estimate left of track
  // Attitude [deg], estimate minus reference.
  double heading_rms_deg = kNaN, heading_mean_deg = kNaN, max_heading_error_deg = kNaN;
  double roll_rms_deg = kNaN, pitch_rms_deg = kNaN;
  // RPE.
  std::size_t rpe_num_pairs = 0;
  double rpe_trans_rms_m = kNaN, rpe_trans_mean_m = kNaN, rpe_trans_max_m = kNaN;
  double rpe_rot_rms_deg = kNaN, rpe_rot_mean_deg = kNaN;

  /// Per matched epoch: estimate time (file time, without the offset), error = aligned estimate
  /// minus reference in world axes [m], heading error [deg] (NaN without attitude).
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> error_m;
  std::vector<double> heading_error_deg;

  /// A few lines: counts, ATE, attitude, RPE.
  std::string brief_report() const;
};

MetricsResult evaluate(const PoseTrajectory& estimate, const PoseTrajectory& reference,
                       const EvaluateOptions& options = {});

}  // namespace georeg::trajectory
