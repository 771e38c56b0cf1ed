#pragma once
// Target-based alignment: T_target_source (optionally with a scale, the 7-parameter Helmert
// transformation) from target centres known in both frames (the same ids in two scans, or a scan's
// targets against control coordinates), as a surveyor's network adjustment does it:
//
//  1. closed-form start: weighted Horn 1987 / Umeyama 1991 (rigid_fit.hpp), and for the Helmert
//     case Umeyama's scale (1991 eq. 42, here with the weighted, centred sums);
//  2. weighted least squares (Ceres): per target the misclosure f_i = s R a_i + t - b_i, whitened by
//     the square-root information of Sigma_f = s^2 R Sigma_a R^T + Sigma_b (both centres'
//     covariances propagated; re-evaluated at the estimate until it settles);
//  3. Gauss-Markov statistics at the solution (Förstner & Wrobel 2016, "Photogrammetric Computer
//     Vision", ch. 4, estimation and testing, and its similarity transformation; Niemeier 2008
//     "Ausgleichungsrechnung" for the Helmert form):
//     Q_xx = (A^T P A)^-1, Q_vv = Q_ll - A Q_xx A^T, redundancy numbers r = diag(Q_vv P),
//     sigma0 a posteriori, the global test of the variance factor (chi^2), and Baarda's w-test
//     w = v / (sigma0_prior sqrt(q_vv)) on every coordinate residual (Baarda 1968);
//  4. iterated data snooping: while the largest |w| exceeds its critical value, the target owning
//     it is flagged, excluded, and the adjustment repeated (one target per round: a gross error
//     spreads into the other residuals, so only the largest is trusted to point at it).
//
// The source and target coordinates are reduced to their weighted centroids a0 and b0 before the
// adjustment: UTM-scale input keeps its precision, and rotation and translation decorrelate.
// Parameter tangent, written once: x = [dtheta (3, rad), dt (3, m), ds (1, unitless)] with
// R = Exp(dtheta) R_hat (left perturbation, axes of the target frame), dt the shift of the
// transformed source centroid (the point `origin` = b0), and s = s_hat + ds (Helmert only).

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace georeg::registration {

/// A target centre measured in one frame.
struct TargetObservation {
  int id = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();              ///< [m]
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity() * 4e-6;  ///< [m^2], symmetric positive definite
};

/// One correspondence: the same physical target seen in the source and in the target frame.
struct TargetPair {
  TargetObservation source;
  TargetObservation target;
};

/// Pairs the observations with equal ids (in the target list's order). Throws std::invalid_argument
/// if an id repeats within a list.
std::vector<TargetPair> pair_by_id(const std::vector<TargetObservation>& source,
                                   const std::vector<TargetObservation>& target);

struct TargetAlignmentOptions {
  bool estimate_scale = false;  ///< 7-parameter Helmert (rigid + scale) instead of 6
  /// Significance of each w-test, two-sided [0, 1): Baarda's B-method default 0.001 gives the
  /// critical value 3.29. 0 turns data snooping off.
  double alpha_w = 0.001;
  double alpha_global = 0.05;   ///< significance of the two-sided global test of the variance factor, (0, 1)
  /// Data snooping stops when excluding one more target would leave fewer than this many (>= 3;
  /// with 3 targets the redundancy is only 3 (rigid) or 2 (Helmert) and a w-test can no longer
  /// point at the wrong one).
  int min_targets = 4;
  int max_excluded = -1;          ///< at most this many targets excluded, -1 = no limit
  int max_reweightings = 10;      ///< covariance-propagation rounds per adjustment (>= 1)
  int max_solver_iterations = 50; ///< Ceres iterations per round (>= 1)

  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// The per-target figures, in the target frame, for each input pair (excluded ones too).
struct TargetResidual {
  int source_id = 0, target_id = 0;
  bool used = true;  ///< false: excluded by data snooping (figures then are predictions, see below)
  /// v = s R a + t - b [m]: the transformed source centre minus the target centre.
  Eigen::Vector3d residual = Eigen::Vector3d::Zero();
  /// Standard deviation of v per axis [m]: sqrt(diag(Q_vv)) for a used target; for an excluded one
  /// that of the prediction error, sqrt(diag(Q_ll + A Q_xx A^T)).
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();           ///< standardised residual v / sigma (Baarda's w)
  Eigen::Vector3d redundancy = Eigen::Vector3d::Zero();  ///< diag(Q_vv P), in [0, 1]; 0 when excluded
  double max_abs_w() const { return w.cwiseAbs().maxCoeff(); }
};

/// Why a target was excluded.
struct ExcludedTarget {
  int source_id = 0, target_id = 0;
  int round = 0;          ///< data-snooping round (0 = first adjustment) whose w-test rejected it
  int axis = 0;           ///< 0, 1, 2: x, y, z of the largest |w|
  double w = 0.0;         ///< that standardised residual
  double critical = 0.0;  ///< its critical value
  std::string reason;     ///< one line a person can read
};

struct TargetAlignmentResult {
  bool valid = false;      ///< an estimate exists (enough non-degenerate targets, solver converged)
  std::string message;     ///< one line a person can read: what happened, or why not valid
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();  ///< rotation R and translation t
  double scale = 1.0;      ///< s; b = s R a + t. Exactly 1 unless estimate_scale
  /// Covariance of x (tangent above) [rad^2, m^2, 1], 6x6 or 7x7 with the scale: Q_xx, the input
  /// covariances taken as true (sigma0_prior = 1; the global test says whether they are).
  Eigen::MatrixXd covariance;
  /// sigma0^2 Q_xx: scaled by the a-posteriori variance factor (itself uncertain with few targets:
  /// its relative standard deviation is about sqrt(2 / redundancy)).
  Eigen::MatrixXd covariance_a_posteriori;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< b0, where dt acts (target frame) [m]

  std::vector<TargetResidual> residuals;  ///< one per input pair, in input order
  std::vector<ExcludedTarget> excluded;   ///< in order of exclusion
  std::size_t num_used = 0;
  int redundancy = 0;       ///< 3 n_used - number of parameters
  double sigma0 = 0.0;      ///< a posteriori unit-weight standard deviation sqrt(v^T P v / redundancy)
  double vtpv = 0.0;        ///< v^T P v (whitened squared residual sum)
  // Global test of the variance factor (sigma0^2 / 1): v^T P v ~ chi^2(redundancy) under H0.
  double global_lower = 0.0, global_upper = 0.0;  ///< acceptance bounds on v^T P v
  bool global_test_passed = false;                ///< false also when redundancy is 0
  double w_critical = 0.0;  ///< critical |w| of the w-tests
  bool outliers_remaining = false;  ///< a used target still fails its w-test (snooping stopped by min_targets / max_excluded)
  double min_eigenvalue_ratio = 0.0;  ///< of the normal matrix, rotations scaled by the target spread; ~0 = collinear
  int rounds = 0;           ///< adjustments run (1 + targets excluded)
  int solver_iterations = 0;  ///< Ceres iterations, all rounds

  std::string brief_report() const;
};

/// Adjusts T_target_source (and scale) to the pairs. Throws std::invalid_argument for invalid
/// options or an observation with a non-finite centre or a covariance that is not positive
/// definite; too few (< 3) or collinear targets are a result (valid = false).
TargetAlignmentResult align_targets(const std::vector<TargetPair>& pairs, const TargetAlignmentOptions& options = {});

/// The misclosure f = s R a + t - b of one pair (centroid-reduced coordinates a, b) and, if asked,
/// its Jacobian d f / d x at x = 0 (tangent above; 3 x 6, or 3 x 7 with `with_scale`): the design
/// matrix block A_i of the adjustment. Exposed for the numerical Jacobian tests.
Eigen::Vector3d target_misclosure(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double s,
                                  const Eigen::Vector3d& a, const Eigen::Vector3d& b, bool with_scale,
                                  Eigen::MatrixXd* jacobian = nullptr);

/// Checks the Jacobians of the Ceres cost functor of one pair (the whitened misclosure in
/// coordinates reduced by the centroids a0, b0, parameters [dtheta], [t], [s], differentiated by
/// Ceres' automatic differentiation) against numerical differences with ceres::GradientChecker at
/// R = Exp(dtheta) R_hat, t, s; returns the largest relative error. For the tests.
double check_target_cost_jacobian(const TargetPair& pair, const Eigen::Vector3d& a0, const Eigen::Vector3d& b0,
                                  const Eigen::Matrix3d& R_hat, const Eigen::Vector3d& dtheta,
                                  const Eigen::Vector3d& t, double s);

}  // namespace georeg::registration
