#pragma once
// The measurement update of every Kalman filter in georeg (planar models and the 3-D error-state
// INS filter), with the statistical tests of geodetic practice at every update:
//   - global test of the innovation d = l - h(x-):  T = d^T Q_dd^-1 d  against chi^2(n, 1 - alpha_global),
//     Q_dd = H P- H^T + R  (Teunissen 2009, "Testing theory", sec. 4; Baarda 1968);
//   - local w-test per observation: w_i = (c_i^T Q_dd^-1 d) / sqrt(c_i^T Q_dd^-1 c_i), c_i the unit
//     vector, against N(0,1) at alpha_local (two-sided);
//   - data snooping: while the global test fails, the observation with the largest |w| beyond its
//     critical value is excluded and the tests are repeated on the rest (iterated identification,
//     adaptation by exclusion);
//   - minimal detectable bias per observation: MDB_i = lambda0^(1/2) / sqrt(c_i^T Q_dd^-1 c_i), lambda0
//     the non-centrality for (alpha_local, power), 1-D;
//   - the update itself in Joseph form: K = P- H^T Q_dd^-1, x+ = x- + K d,
//     P+ = (I - K H) P- (I - K H)^T + K R K^T, on the observations that were kept.
// A filter decides what a failed test means for its system model (e.g. inflates process noise);
// this function only tests, excludes and updates, and reports every figure it used.

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace georeg::trajectory {

struct TestLevels {
  double alpha_global = 0.01;   ///< significance of the global test
  double alpha_local = 0.001;   ///< significance of each w-test (two-sided)
  double power = 0.80;          ///< 1 - beta, for the minimal detectable bias
  bool snooping = true;         ///< identify and exclude outliers when the global test fails
  std::size_t max_exclusions = 0;  ///< per update; 0: up to all but one observation
};

/// Everything the tests found at one update; per-observation vectors index the observations as
/// passed in (size n), whatever was excluded.
struct UpdateTest {
  std::size_t num_observations = 0;  ///< n passed in
  std::size_t dof = 0;               ///< observations kept (degrees of freedom of the final global test)
  double global_statistic = 0.0;     ///< T of the first (all-observation) global test
  double global_critical = 0.0;      ///< chi^2(n, 1 - alpha_global)
  bool global_passed = true;         ///< first global test on all observations
  double final_statistic = 0.0;      ///< T over the kept observations (after exclusions)
  double final_critical = 0.0;
  std::vector<double> w;             ///< w-test values of the first test round
  double w_critical = 0.0;           ///< N(0,1) quantile 1 - alpha_local/2
  std::vector<double> mdb;           ///< minimal detectable bias per observation, in its unit
  std::vector<bool> excluded;        ///< true where data snooping removed the observation
  std::size_t num_excluded = 0;
  bool updated = false;              ///< false if every observation was excluded (state untouched)
  /// Reliability of the kept observations (0 where excluded): redundancy numbers
  /// r_i = (R Q_dd^-1)_ii in [0, 1], the share of an error in observation i that shows in its
  /// residual (Foerstner 1979), and v_i (R^-1 v)_i with v = R Q_dd^-1 d the posterior residuals;
  /// their sums over a group are what variance-component estimation needs (variance_components.hpp).
  std::vector<double> redundancy;
  std::vector<double> weighted_residual;
};

/// Tests d (innovation, size n) with H (n x m), R (n x n) against x (size m) and P (m x m), excludes
/// outliers as `levels` says, and updates x and P in place on the rest. Throws std::invalid_argument
/// on mismatched sizes or a Q_dd that is not positive definite.
UpdateTest tested_update(Eigen::Ref<Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> P, const Eigen::VectorXd& d,
                         const Eigen::MatrixXd& H, const Eigen::MatrixXd& R, const TestLevels& levels);

}  // namespace georeg::trajectory
