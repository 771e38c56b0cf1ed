#pragma once
// Boresight and lever-arm self-calibration from overlapping passes.
//
// Why: a boresight error delta rotates every scanner ray, a lever-arm error delta shifts it, and in
// body axes: two passes over the same street in opposite directions (or at other attitudes) turn
// those body-frame errors into world-frame disagreements of opposite sign, so the same façade
// appears twice. Following Skaloud & Lichti (2006, "Rigorous approach to bore-sight
// self-calibration in airborne laser scanning", ISPRS J. 61(1), the direct-georeferencing model and
// its conditioning on planes) and Glennie (2012,
// "Calibration and kinematic analysis of the Velodyne HDL-64E S2 lidar sensor", PE&RS 78(4)), every
// observation is georeferenced as a function of the calibration,
//
//     p_world(theta) = T_world_body(t) * (R_body_scanner(rpy) * p_scanner + lever_arm),
//
// with t the point's own time and T_world_body(t) taken as exact (the trajectory is not adjusted),
// and the calibration is chosen so that points of one pass lie on the surfaces seen by another.
// Unlike Skaloud & Lichti we do not carry plane parameters as unknowns: each correspondence pairs a
// point i of pass a with the plane of pass b around i's nearest neighbour j there (normal n_j and
// centroid c_j of j's k neighbours, re-estimated every outer iteration, the normal held fixed
// inside it), residual
//
//     r_ij(theta) = n_j . (p_world_i(theta) - c_j(theta)),   c_j = mean of the k p_world_m(theta),
//
// so both ends move with theta and the Jacobian is exact in both (eliminating the planes this way is
// the ICP point-to-plane form of the same condition; the functor stays 13 numbers because
// p_world is linear in R_body_scanner and the lever arm). Outer loop: georeference with the current
// theta, find correspondences (gated by distance, planarity and normal agreement), solve with Ceres
// (Cauchy kernel), repeat with a shrinking gate until theta stops moving.
//
// Parameter vector theta (6), ordered [rotation, translation] (docs/design.md):
//   [boresight roll, pitch, yaw (rad, ScannerCalibration's Rz*Ry*Rx convention), lever arm x, y, z (m,
//   body axes)].
//
// Observability: relative (pass-to-pass) residuals cannot see a change that moves every pass the
// same way in the world. For passes at the same attitude up to heading (level road, any number of
// passes and directions) the lever arm along body z shifts every point by the same R_world_body e_z
// = world up: it is not observable and must come from a survey of the mounting (or from ground
// control). One pass alone observes nothing (no second pass to disagree with); a purely planar
// scene observes only the tilt of its normal. The (Cauchy-weighted) information matrix N = J^T J of
// the first round's correspondences, before anything is fitted, decides: a parameter is flagged
// unobservable when its diagonal-only or full formal sigma (a-priori residual sigma robust_scale_m)
// exceeds max_sigma_*, or when it dominates a null direction of N normalised to unit diagonal
// (relative eigenvalue < min_relative_eigenvalue). Flagged parameters are held at their initial
// values (never fitted to noise), listed in the result, and `degenerate` is set; `observable`
// repeats the test at the solution, for the report. Caveat: noise in the estimated normals lends
// in-plane directions a little spurious information (the planar scene's lever arm x reaches a
// formal 5 mm, against 0.2 mm in the street): the sigma thresholds, not zero, separate the cases.

#include "io/point_cloud.hpp"
#include "pipeline/georeferencing/scanner_calibration.hpp"
#include "trajectory/poses/pose_trajectory.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace georeg::pipeline {

using CalibrationVector = Eigen::Matrix<double, 6, 1>;  ///< [roll, pitch, yaw (rad), lever x, y, z (m)]
using CalibrationMatrix = Eigen::Matrix<double, 6, 6>;

/// One pass: its (exact, or trusted) trajectory and its frames in the scanner frame, every point
/// with its own time on the trajectory's time scale.
struct CalibrationPass {
  std::string name;  ///< used in messages; default "pass <i>"
  trajectory::PoseTrajectory trajectory;
  std::vector<io::PointCloud> frames;
};

struct BoresightCalibrationOptions {
  double voxel_m = 0.2;             ///< per-pass voxel subsampling of the observations [m], > 0
  double min_range_m = 2.0;         ///< observations closer to the scanner are dropped [m], >= 0
  double max_range_m = 60.0;        ///< [m], > min_range_m
  int num_neighbors = 15;           ///< k of the plane neighbourhoods, in [5, 255]; more = less normal noise
  double max_planarity = 0.05;      ///< plane accepted if lambda_min / lambda_mid <= this, in (0, 1]
  double initial_gate_m = 0.5;      ///< correspondence distance gate of the first iteration [m], > 0
  double final_gate_m = 0.15;       ///< the gate shrinks geometrically to this [m], in (0, initial]
  /// Pairs whose two neighbourhood normals differ more are rejected (edges, occlusion borders) [rad].
  double max_normal_angle_rad = 15.0 * 3.14159265358979323846 / 180.0;
  double robust_scale_m = 0.03;     ///< Cauchy kernel scale [m] (~ 1.5 x range noise), > 0
  int max_outer_iterations = 12;    ///< correspondence / solve rounds, >= 1
  int max_solver_iterations = 20;   ///< Ceres iterations per round, >= 1
  double convergence_rad = 1e-7;    ///< stop when the boresight step is below this [rad], > 0
  double convergence_m = 1e-5;      ///< ... and the lever-arm step below this [m], > 0
  /// Parameters to estimate (theta order); false: held at the initial value.
  std::array<bool, 6> estimate = {true, true, true, true, true, true};
  double min_relative_eigenvalue = 1e-4;  ///< null-direction threshold of the normalised N, in (0, 1)
  /// Observability is judged with an a-priori residual sigma of robust_scale_m (not the fit's
  /// sigma0), so the decision depends on the pass geometry only. A parameter whose formal sigma
  /// would exceed these is "not determined" (what a survey-grade calibration needs; formal sigmas
  /// are optimistic, see the result's covariance note).
  double max_sigma_rad = 0.02 * 3.14159265358979323846 / 180.0;  ///< [rad], > 0
  double max_sigma_m = 0.002;       ///< [m], > 0
  int threads = 1;                  ///< Ceres solver / covariance threads (correspondences are serial), >= 1

  /// Throws std::invalid_argument "BoresightCalibrationOptions.<field> = <value>: expected ...".
  void validate() const;
};

struct BoresightCalibrationResult {
  ScannerCalibration calibration;  ///< the estimate, sigmas filled from `covariance`
  CalibrationVector theta = CalibrationVector::Zero();  ///< the estimate as a vector (theta order)
  /// sigma0^2 (J^T J)^-1 over the estimated parameters (Ceres::Covariance); rows / columns of
  /// parameters held fixed are zero. Formal: it assumes independent residuals with exact normals,
  /// so it is optimistic (each point can appear in two residuals, normals carry noise, edges bias
  /// nearest-neighbour pairs); in the simulated street the true errors are 3-50 sigma.
  CalibrationMatrix covariance = CalibrationMatrix::Zero();
  CalibrationMatrix correlation = CalibrationMatrix::Zero();
  CalibrationVector sigma = CalibrationVector::Zero();
  CalibrationMatrix information = CalibrationMatrix::Zero();  ///< J^T J / sigma0^2 at the solution, all 6
  double sigma0_m = 0.0;           ///< a-posteriori unit-weight sigma of the inlier residuals [m]
  std::array<bool, 6> observable = {};  ///< per parameter, from `information` (see header comment)
  std::array<bool, 6> estimated = {};   ///< requested and observable: fitted
  std::vector<std::string> unobservable;  ///< names ("lever_arm_z") of requested, unobservable parameters
  bool degenerate = false;         ///< some requested parameter is unobservable (held at its initial value)
  bool converged = false;
  bool valid = false;              ///< converged, not degenerate, covariance computed
  int iterations = 0;              ///< outer rounds
  std::string termination;         ///< why it stopped / what is degenerate
  std::size_t observations = 0;    ///< subsampled points over all passes
  std::size_t correspondences = 0; ///< of the last round
  double initial_rmse_m = 0.0;     ///< point-to-plane RMS of the first round's inliers [m]
  double final_rmse_m = 0.0;       ///< ... of the last round [m]
  double seconds = 0.0;            ///< wall time
};

/// Names of theta's entries: "boresight_roll", ..., "lever_arm_z".
const std::array<std::string, 6>& calibration_parameter_names();
/// theta of a calibration (sigmas ignored) and back.
CalibrationVector to_vector(const ScannerCalibration& calibration);
ScannerCalibration from_vector(const CalibrationVector& theta);

/// Estimates the calibration from >= 2 overlapping passes starting at `initial`. Fewer than two
/// passes, or no correspondences, is a degenerate result, not an exception; bad options or a
/// trajectory without attitude throw std::invalid_argument.
BoresightCalibrationResult calibrate_boresight(const std::vector<CalibrationPass>& passes,
                                               const ScannerCalibration& initial,
                                               const BoresightCalibrationOptions& options = {});

namespace detail {
/// One observation: a scanner-frame point and the body pose at its time, the world translation
/// split off (kept as the double difference t_i - t_j, so UTM-scale coordinates lose nothing).
struct CalibrationObservation {
  Eigen::Vector3d p_scanner = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_world_body = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_world_body = Eigen::Vector3d::Zero();
};
/// r = n . (p_world_i(theta) - p_world_j(theta)) and, if `jacobian`, dr/dtheta, from the same cost
/// functor the solver uses (automatic differentiation; the solver's planes average k such j):
/// what the tests check numerically.
double pair_residual(const CalibrationObservation& i, const CalibrationObservation& j, const Eigen::Vector3d& n,
                     const CalibrationVector& theta, Eigen::Matrix<double, 1, 6>* jacobian = nullptr);
}  // namespace detail

}  // namespace georeg::pipeline
