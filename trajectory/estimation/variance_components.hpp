#pragma once
// Variance-component estimation (VCE) over windows of Kalman updates: is each sensor's stated
// noise (its R) right? For the observations of one group in a window,
//   sigma0_k^2 = sum_i v_i (R^-1 v)_i / sum_i r_i,
// with v = R Q_dd^-1 d the posterior residuals and r_i = (R Q_dd^-1)_ii their redundancy numbers
// (Foerstner 1979, "Ein Verfahren zur Schaetzung von Varianz- und Kovarianzkomponenten", AVN 86;
// in the Kalman filter, with the predicted state as the pseudo-observation group: Wang, Gopaul &
// Scherzinger 2009, "Simplified algorithms of variance component estimation for static and
// kinematic GPS single point positioning", J. Global Positioning Systems 8(1), eq. 18-21).
// E{sum v (R^-1 v)} = sum r under H0, so sigma0_k^2 = 1 when R is right; its standard deviation
// is about sigma0_k^2 sqrt(2 / sum r) (Gaussian observations), and sum v (R^-1 v) is tested
// two-sided against chi^2(sum r) at alpha (Koch 1999, sec. 3.6.2; the residuals of successive
// updates are taken as independent, which whitened innovations are under H0).
//
// The estimate assumes white observation errors. Each window therefore also tests the whiteness
// of the group's innovations (Mehra 1970, "On the identification of variances and adaptive Kalman
// filtering", IEEE TAC 15(2)): the lag-1 autocorrelation rho of each observation's w-test values
// between consecutive updates, |rho| sqrt(N) against N(0,1) at alpha. Time-correlated errors (a
// receiver's own filter at 10 Hz) show as rho near 1 and a factor far below 1: the factor then
// describes the white part only, not the error the filter must allow for.
//
// Adaptation (optional): when a window's factor test rejects, the group's R is scaled by the
// estimate for the windows that follow - inflated always, shrunk only while the innovations are
// white (an overstated R also colours them, so adaptation may stop short of shrinking it fully) (factors multiply, clamped to
// [1/max_factor, max_factor] of the stated R); the fixed point is unbiased (one pass with a wrong
// R is biased towards 1, since the gain uses that R). Observations excluded by data snooping
// contribute nothing (r_i = 0), so outliers do not inflate the estimate.

#include "trajectory/estimation/kalman_update.hpp"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace georeg::trajectory {

enum class ObservationGroup { GnssPosition, GnssVelocity, OdometerSpeed, NonHolonomic, Zupt };
inline constexpr std::size_t kNumObservationGroups = 5;
const char* to_string(ObservationGroup group);

struct VarianceComponentOptions {
  bool enabled = false;
  double window_s = 60.0;         ///< window length [s of filter time]
  bool adapt = false;             ///< scale R by the estimate after a rejected test
  double min_redundancy = 5.0;    ///< a group with less redundancy in a window is not estimated
  double alpha = 0.01;            ///< two-sided test of sigma0^2 = 1
  double max_factor = 100.0;      ///< clamp of the applied variance factor (and its inverse)
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// One group's estimate over one window.
struct VarianceComponentWindow {
  double t_start_s = 0.0, t_end_s = 0.0;
  ObservationGroup group = ObservationGroup::GnssPosition;
  std::size_t observations = 0;    ///< kept observations (rows) in the window
  double redundancy = 0.0;         ///< sum of r_i
  double weighted_sum = 0.0;       ///< sum of v_i (R^-1 v)_i
  double variance_factor = 1.0;    ///< sigma0^2 = weighted_sum / redundancy, relative to the R in use
  double variance_factor_sd = 0.0; ///< its standard deviation, sigma0^2 sqrt(2 / redundancy)
  double chi2_lower = 0.0, chi2_upper = 0.0;  ///< acceptance region of weighted_sum
  bool passed = true;
  double factor_in_use = 1.0;      ///< R scale during this window (relative to the stated R)
  double factor_next = 1.0;        ///< R scale for the next window
  double lag1_autocorrelation = 0.0;  ///< rho of the w-values of consecutive updates
  std::size_t lag1_pairs = 0;         ///< N
  bool white = true;                  ///< |rho| sqrt(N) within N(0,1) at alpha
};

/// Accumulates the tested updates of a filter, closes windows and keeps every estimate.
class VarianceComponentEstimator {
 public:
  explicit VarianceComponentEstimator(const VarianceComponentOptions& options);

  /// The factor to multiply the group's stated R with now (1 unless adapting).
  double factor(ObservationGroup group) const { return factor_[static_cast<std::size_t>(group)]; }

  /// Adds one update at time t: `groups` names each observation's group (size of the test's
  /// observations). Windows that end before t are closed first.
  void add(double t_s, const std::vector<ObservationGroup>& groups, const UpdateTest& test);
  /// Closes the open window (at the end of the run).
  void finish(double t_s);

  const std::vector<VarianceComponentWindow>& windows() const { return windows_; }

 private:
  void close(double t_end_s);

  VarianceComponentOptions options_;
  std::array<double, kNumObservationGroups> factor_;
  std::array<double, kNumObservationGroups> redundancy_{}, weighted_{};
  std::array<std::size_t, kNumObservationGroups> count_{};
  // Whiteness: the previous update's w per group and component (up to 3 rows per group).
  static constexpr std::size_t kMaxComponents = 3;
  std::array<std::array<double, kMaxComponents>, kNumObservationGroups> last_w_{};
  std::array<std::array<bool, kMaxComponents>, kNumObservationGroups> have_last_{};
  std::array<double, kNumObservationGroups> lag_product_{}, lag_square_{};
  std::array<std::size_t, kNumObservationGroups> lag_pairs_{};
  bool open_ = false;
  double t_start_s_ = 0.0;
  std::vector<VarianceComponentWindow> windows_;
};

/// One group's windows over a run, pooled: the sums over the windows that were estimated (enough
/// redundancy), sigma0^2 of the whole run with its standard deviation, and how many windows the
/// factor test rejected and the whiteness test found coloured.
struct PooledVarianceComponent {
  ObservationGroup group = ObservationGroup::GnssPosition;
  std::size_t windows = 0, rejected = 0, not_white = 0, observations = 0;
  double redundancy = 0.0, weighted_sum = 0.0;
  double variance_factor = 0.0, variance_factor_sd = 0.0;  ///< 0 when no window was estimated
  double mean_lag1_autocorrelation = 0.0;
};
PooledVarianceComponent pool_variance_components(const std::vector<VarianceComponentWindow>& windows,
                                                 ObservationGroup group);

/// Writes every window as CSV (one row per group and window) through an atomic file.
void write_variance_components_csv(const std::string& path, const std::vector<VarianceComponentWindow>& windows);

}  // namespace georeg::trajectory
