#pragma once
// Estimation of a constant latency between two streams that measure the same quantity on the
// same time scale (GNSS Doppler speed vs CAN wheel speed, yaw rate from GNSS course vs gyro z):
//
//   s_a(t) ~ offset + scale * s_b(t - tau)      tau > 0: stream a lags stream b by tau seconds.
//
// Offset and scale are nuisance parameters, fitted because two sensors of one quantity rarely
// agree in them (an odometer's scale error is ~1 %, see comma2k19) and a scale error must not
// leak into tau.
//
// Two stages:
//  1. Coarse: both streams resampled (linear) to one rate over their overlap and cross-correlated
//     with normalised (Pearson) correlation over lags in [-max_lag_s, max_lag_s]; the peak is
//     refined by a parabola through the three samples around it. This is the plain
//     cross-correlation delay estimator, the unweighted case of Knapp & Carter 1976, "The
//     generalized correlation method for estimation of time delay", IEEE Trans. ASSP 24(4):320;
//     parabolic peak interpolation as in Jacovitti & Scarano 1993, IEEE Trans. SP 41(2):525.
//  2. Fine: Gauss-Newton least squares of the model above for (tau, offset, scale), with
//     residuals at the native epochs of the sparser stream and the denser stream interpolated
//     at the shifted epochs (so no resampled, correlated residuals enter the fit), and d/dt of the
//     denser stream from a central difference over h > its own sample spacing, so the Jacobian's
//     noise is independent of the residual's (a one-sample difference would share samples with
//     the interpolated value and bias tau). sigma_s = sqrt(sigma0^2 (J^T J)^-1_tau,tau) with
//     sigma0^2 = sum r^2 / (n - p), p = 3 (2 without offset): the formal standard deviation, valid for white residuals;
//     unmodelled, coloured differences between the sensors make it optimistic.

#include "trajectory/time/time_series.hpp"

#include <cstddef>
#include <limits>
#include <string>

namespace georeg::trajectory {

struct LatencyOptions {
  double max_lag_s = 0.5;  ///< lags searched: [-max_lag_s, max_lag_s] [s]
  /// Common rate of the cross-correlation [Hz]; 0: the higher of the two streams' median rates.
  double rate_hz = 0.0;
  /// Samples farther apart than this [s] are not interpolated across (infinity: no limit).
  double max_gap_s = std::numeric_limits<double>::infinity();
  int max_iterations = 20;     ///< Gauss-Newton iterations
  double tolerance_s = 1e-7;   ///< converged when the tau step is below this [s]
  /// Minimum correlation peak for the coarse stage to be trusted [-]; below it the streams are
  /// not (yet) the same signal and the result is returned unconverged.
  double min_correlation = 0.3;
  /// Fit the offset (true: a gyro bias, a speed sensor's zero error). False fixes it at 0 where the
  /// physics says so (two speeds agree at rest) and leaves tau and scale (2 parameters).
  bool fit_offset = true;

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct LatencyResult {
  double tau_s = std::numeric_limits<double>::quiet_NaN();    ///< a lags b by tau_s [s]
  double sigma_s = std::numeric_limits<double>::quiet_NaN();  ///< formal std. deviation of tau [s]
  double tau_xcorr_s = std::numeric_limits<double>::quiet_NaN();  ///< coarse (correlation) estimate
  double correlation_peak = std::numeric_limits<double>::quiet_NaN();  ///< at the best lag [-]
  double offset = std::numeric_limits<double>::quiet_NaN();  ///< a ~ offset + scale * b(t - tau)
  double scale = std::numeric_limits<double>::quiet_NaN();
  double residual_rms = std::numeric_limits<double>::quiet_NaN();  ///< of the fit, units of a
  std::size_t samples_used = 0;   ///< residuals in the least-squares fit
  std::size_t xcorr_samples = 0;  ///< common-rate epochs over the overlap
  double rate_hz = 0.0;           ///< common rate used by the correlation
  int iterations = 0;
  bool converged = false;
  std::string termination;  ///< why it stopped, in words

  std::string brief_report() const;
};

/// Estimates tau for s_a(t) ~ offset + scale * s_b(t - tau). Throws std::invalid_argument for bad
/// options, non-monotonic times (naming stream and record), different time scales, or an overlap
/// too short for the lag window. A fit that does not converge is returned with converged = false
/// and the reason (tau_s then holds the coarse estimate).
LatencyResult estimate_latency(const ScalarSeries& a, const ScalarSeries& b,
                               const LatencyOptions& options = {});

}  // namespace georeg::trajectory
