#include "trajectory/time/latency.hpp"

#include "trajectory/time/interpolation.hpp"
#include "trajectory/time/time_checks.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace georeg::trajectory {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Linear interpolation of a scalar stream at `epochs_s`, NaN outside its span or inside gaps.
std::vector<double> sample_at(const ScalarSeries& s, const std::vector<double>& epochs_s,
                              double max_gap_s) {
  InterpolationOptions opt;
  opt.outside = RefusePolicy::MarkNaN;
  opt.in_gap = RefusePolicy::MarkNaN;
  opt.max_gap_s = max_gap_s;
  const std::vector<Bracket> brackets = bracket_epochs(s.t_s, s.name, epochs_s, opt);
  std::vector<double> out(epochs_s.size(), kNaN);
  for (std::size_t k = 0; k < brackets.size(); ++k) {
    const Bracket& b = brackets[k];
    if (b.status != EpochStatus::Ok) continue;
    const double v0 = s.values[b.i0](0);
    out[k] = b.weight == 0.0 ? v0 : v0 + b.weight * (s.values[b.i0 + 1](0) - v0);
  }
  return out;
}

/// Pearson correlation of A[k] with B[k - lag] over the indices where both are finite.
double correlation_at_lag(const std::vector<double>& A, const std::vector<double>& B, long lag,
                          std::size_t* pairs) {
  const long n = long(A.size());
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  std::size_t m = 0;
  for (long k = std::max(0L, lag); k < std::min(n, n + lag); ++k) {
    const double x = A[std::size_t(k)], y = B[std::size_t(k - lag)];
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    sa += x;
    sb += y;
    saa += x * x;
    sbb += y * y;
    sab += x * y;
    ++m;
  }
  *pairs = m;
  if (m < 3) return kNaN;
  // Centred sums; the streams' means (e.g. 15 m/s of speed) are removed here, per lag.
  const double caa = saa - sa * sa / double(m), cbb = sbb - sb * sb / double(m);
  const double cab = sab - sa * sb / double(m);
  if (!(caa > 0) || !(cbb > 0)) return kNaN;
  return cab / std::sqrt(caa * cbb);
}

std::vector<double> shifted(const std::vector<double>& t_s, double shift_s) {
  std::vector<double> out(t_s.size());
  for (std::size_t k = 0; k < t_s.size(); ++k) out[k] = t_s[k] + shift_s;
  return out;
}

}  // namespace

void LatencyOptions::validate() const {
  auto bad = [](const char* field, double v, const char* expected) {
    throw std::invalid_argument(std::string("LatencyOptions.") + field + " = " +
                                std::to_string(v) + ": expected " + expected);
  };
  if (!(max_lag_s > 0) || !std::isfinite(max_lag_s)) bad("max_lag_s", max_lag_s, "a finite lag > 0 s");
  if (!(rate_hz >= 0) || !std::isfinite(rate_hz)) bad("rate_hz", rate_hz, "0 (auto) or a rate > 0 Hz");
  if (!(max_gap_s > 0)) bad("max_gap_s", max_gap_s, "a length > 0 s (infinity: no limit)");
  if (max_iterations < 1) bad("max_iterations", max_iterations, "at least 1");
  if (!(tolerance_s > 0)) bad("tolerance_s", tolerance_s, "a step > 0 s");
  if (!(min_correlation >= -1 && min_correlation <= 1))
    bad("min_correlation", min_correlation, "a correlation in [-1, 1]");
}

std::string LatencyResult::brief_report() const {
  char buf[400];
  std::snprintf(buf, sizeof buf,
                "tau %.5f s +- %.5f s (xcorr %.5f s, peak %.4f at %.1f Hz), scale %.5f, offset %.5f, "
                "rms %.4g, %zu samples, %d iterations, %s: %s",
                tau_s, sigma_s, tau_xcorr_s, correlation_peak, rate_hz, scale, offset, residual_rms,
                samples_used, iterations, converged ? "converged" : "not converged",
                termination.c_str());
  return buf;
}

namespace {

/// The inputs' common requirements: valid options and values, monotonic times, one time scale and
/// at least 3 samples each. `pair` names the two streams in messages.
void require_latency_inputs(const ScalarSeries& a, const ScalarSeries& b, const LatencyOptions& options,
                            const std::string& pair) {
  options.validate();
  validate_values(a);  // a NaN value would poison every sum below: refuse it with its record
  validate_values(b);
  require_monotonic(a);
  require_monotonic(b);
  if (a.time_scale != b.time_scale)
    throw std::invalid_argument(pair + ": time scales differ (" + to_string(a.time_scale) + " vs " +
                                to_string(b.time_scale) + "); convert one before synchronising");
  if (a.size() < 3 || b.size() < 3)
    throw std::invalid_argument(pair + ": need at least 3 samples in each stream");
}

/// The correlation of the two resampled streams at every lag in [-max_lag, max_lag] and the
/// lag of its (finite) maximum.
struct CorrelationCurve {
  std::vector<double> c;  ///< at lag + max_lag, NaN where undefined
  long best = 0;
  double best_c = -std::numeric_limits<double>::infinity();
};

CorrelationCurve correlation_curve(const std::vector<double>& A, const std::vector<double>& B, long max_lag) {
  CorrelationCurve k;
  k.c.assign(std::size_t(2 * max_lag + 1), kNaN);
  for (long lag = -max_lag; lag <= max_lag; ++lag) {
    std::size_t pairs = 0;
    const double v = correlation_at_lag(A, B, lag, &pairs);
    k.c[std::size_t(lag + max_lag)] = v;
    if (std::isfinite(v) && v > k.best_c) {
      k.best_c = v;
      k.best = lag;
    }
  }
  return k;
}

/// Coarse stage: normalised cross-correlation at a common rate over the overlap [lo_s, hi_s],
/// its peak refined by a parabola. Fills the coarse figures of `r`; false when `r` is final
/// (its termination says why).
bool coarse_delay(const ScalarSeries& a, const ScalarSeries& b, double lo_s, double hi_s, double auto_rate_hz,
                  const LatencyOptions& options, LatencyResult& r) {
  r.rate_hz = options.rate_hz > 0 ? options.rate_hz : auto_rate_hz;
  const std::vector<double> grid = equidistant_epochs(lo_s, hi_s, r.rate_hz);
  const std::vector<double> A = sample_at(a, grid, options.max_gap_s);
  const std::vector<double> B = sample_at(b, grid, options.max_gap_s);
  r.xcorr_samples = grid.size();
  const long max_lag = long(std::ceil(options.max_lag_s * r.rate_hz));
  const CorrelationCurve k = correlation_curve(A, B, max_lag);
  const long best = k.best;
  const double best_c = k.best_c;
  if (!std::isfinite(best_c)) {
    r.termination = "no correlation: a stream is constant or has no valid overlap";
    return false;
  }
  r.correlation_peak = best_c;
  double frac = 0.0;
  if (best == -max_lag || best == max_lag) {
    r.tau_xcorr_s = r.tau_s = double(best) / r.rate_hz;
    r.termination = "correlation peak at the edge of the lag window; widen max_lag_s";
    return false;
  }
  {
    const double cm = k.c[std::size_t(best - 1 + max_lag)], c0 = best_c, cp = k.c[std::size_t(best + 1 + max_lag)];
    const double den = cm - 2 * c0 + cp;
    if (std::isfinite(den) && den < 0) frac = 0.5 * (cm - cp) / den;  // vertex of the parabola
  }
  r.tau_xcorr_s = r.tau_s = (double(best) + frac) / r.rate_hz;
  if (best_c < options.min_correlation) {
    r.termination = "correlation peak below min_correlation";
    return false;
  }
  return true;
}

/// The fine stage's least-squares problem x_k ~ alpha + beta * y(t_k + d) in p = (d, alpha, beta):
/// x the sparser stream at its own epochs, y the denser one, interpolated. With x = a,
/// a(t) = b(t - tau) gives d = -tau; with x = b, b(u) = a(u + tau) gives d = +tau.
struct FineFit {
  FineFit(const ScalarSeries& y, const LatencyOptions& o) : ys(y), options(o) {}

  const ScalarSeries& ys;
  const LatencyOptions& options;
  bool x_is_a = true;
  double sign = -1.0;  ///< tau = sign * d
  double h_s = 0.0;    ///< half-width of y's central difference
  std::vector<double> t_x, v_x;
  // Normal equations at the last accumulate(): J^T J, sum of squared residuals, residuals used.
  Eigen::Matrix3d JtJ = Eigen::Matrix3d::Zero();
  double sum_r2 = 0.0;
  std::size_t used = 0;

  /// One pass: normal equations at `at`. Residuals where y falls in a gap are left out.
  void accumulate(const Eigen::Vector3d& at, Eigen::Vector3d* Jtr) {
    const std::vector<double> y0 = sample_at(ys, shifted(t_x, at(0)), options.max_gap_s);
    const std::vector<double> yp = sample_at(ys, shifted(t_x, at(0) + h_s), options.max_gap_s);
    const std::vector<double> ym = sample_at(ys, shifted(t_x, at(0) - h_s), options.max_gap_s);
    JtJ.setZero();
    Jtr->setZero();
    sum_r2 = 0.0;
    used = 0;
    for (std::size_t k = 0; k < t_x.size(); ++k) {
      if (!std::isfinite(y0[k]) || !std::isfinite(yp[k]) || !std::isfinite(ym[k])) continue;
      const double dy = (yp[k] - ym[k]) / (2 * h_s);
      const double res = v_x[k] - at(1) - at(2) * y0[k];
      const Eigen::Vector3d J(at(2) * dy, 1.0, y0[k]);  // d f / d(d, alpha, beta)
      JtJ.noalias() += J * J.transpose();
      *Jtr += J * res;
      sum_r2 += res * res;
      ++used;
    }
    if (!options.fit_offset) {  // alpha held at 0: its row and column decouple, its step is 0
      JtJ.row(1).setZero();
      JtJ.col(1).setZero();
      JtJ(1, 1) = 1.0;
      (*Jtr)(1) = 0.0;
    }
  }
};

/// The fine fit's streams and residual epochs: x's samples far enough inside y's span that every
/// shifted epoch (within the lag window, plus the difference step) can be interpolated.
FineFit make_fine_fit(const ScalarSeries& a, const ScalarSeries& b, const TimeCheckReport& ca,
                      const TimeCheckReport& cb, double dt_max_s, const LatencyOptions& options) {
  const bool x_is_a = ca.median_dt_s >= cb.median_dt_s;
  const ScalarSeries& xs = x_is_a ? a : b;
  FineFit f(x_is_a ? b : a, options);
  f.x_is_a = x_is_a;
  f.sign = x_is_a ? -1.0 : 1.0;
  const double dt_y_s = x_is_a ? cb.median_dt_s : ca.median_dt_s;
  f.h_s = std::max(dt_max_s, 1.5 * dt_y_s);  // > dt_y: see the header
  const double margin_s = options.max_lag_s + f.h_s;
  for (std::size_t k = 0; k < xs.size(); ++k) {
    if (xs.t_s[k] < f.ys.start_s() + margin_s || xs.t_s[k] > f.ys.end_s() - margin_s) continue;
    f.t_x.push_back(xs.t_s[k]);
    f.v_x.push_back(xs.values[k](0));
  }
  return f;
}

/// Gauss-Newton iterations from `p` until the delay step is below tolerance_s; false when `r`
/// is final (its termination says why).
bool gauss_newton(FineFit& fit, Eigen::Vector3d& p, const LatencyOptions& options, LatencyResult& r) {
  for (r.iterations = 1; r.iterations <= options.max_iterations; ++r.iterations) {
    Eigen::Vector3d Jtr;
    fit.accumulate(p, &Jtr);
    if (fit.used < 10) {
      r.termination = "fewer than 10 residuals left (gaps)";
      return false;
    }
    Eigen::LDLT<Eigen::Matrix3d> ldlt(fit.JtJ);
    if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0)) {
      r.termination = "normal equations singular: the signal does not vary";
      return false;
    }
    const Eigen::Vector3d step = ldlt.solve(Jtr);
    p += step;
    if (!(std::abs(p(0)) <= options.max_lag_s)) {
      r.termination = "least-squares delay left the lag window";
      return false;
    }
    if (std::abs(step(0)) < options.tolerance_s) {
      r.converged = true;
      break;
    }
  }
  if (!r.converged) {
    r.iterations = options.max_iterations;
    r.termination = "max_iterations reached";
    return false;
  }
  return true;
}

/// The converged fit's figures: tau with its formal sigma, residual RMS, and offset and scale
/// turned into a ~ offset + scale * b(t - tau).
void report_fine_fit(FineFit& fit, const Eigen::Vector3d& p, LatencyResult& r) {
  // Covariance at the solution: sigma0^2 (J^T J)^-1 with 3 parameters fitted (2 when the offset
  // is held at 0).
  Eigen::Vector3d Jtr;
  fit.accumulate(p, &Jtr);
  const double num_params = fit.options.fit_offset ? 3.0 : 2.0;
  const double sigma0_sq = fit.sum_r2 / (double(fit.used) - num_params);
  const Eigen::Matrix3d cov = sigma0_sq * fit.JtJ.inverse();
  r.tau_s = fit.sign * p(0);
  r.sigma_s = std::sqrt(cov(0, 0));
  r.residual_rms = std::sqrt(fit.sum_r2 / double(fit.used));
  r.samples_used = fit.used;
  if (fit.x_is_a) {  // a ~ alpha + beta * b(t - tau)
    r.offset = p(1);
    r.scale = p(2);
  } else {  // b(t - tau) ~ alpha + beta * a(t)  =>  a(t) ~ (b(t - tau) - alpha) / beta
    r.scale = 1.0 / p(2);
    r.offset = -p(1) / p(2);
  }
  r.termination = "tau step below tolerance_s";
}

}  // namespace

LatencyResult estimate_latency(const ScalarSeries& a, const ScalarSeries& b,
                               const LatencyOptions& options) {
  const std::string pair = "latency '" + a.name + "' vs '" + b.name + "'";
  require_latency_inputs(a, b, options, pair);

  LatencyResult r;
  const double lo_s = std::max(a.start_s(), b.start_s());
  const double hi_s = std::min(a.end_s(), b.end_s());
  const TimeCheckReport ca = check_times(a), cb = check_times(b);
  const double dt_max_s = std::max(ca.median_dt_s, cb.median_dt_s);
  // The overlap must hold the whole lag window on both sides plus a few samples, or the
  // correlation at the extreme lags rests on nothing.
  if (!(hi_s - lo_s > 2 * options.max_lag_s + 10 * dt_max_s))
    throw std::invalid_argument(pair + ": overlap of " + std::to_string(std::max(0.0, hi_s - lo_s)) +
                                " s is too short for a lag window of +-" +
                                std::to_string(options.max_lag_s) + " s");

  // --- 1. coarse: normalised cross-correlation at a common rate -------------------------------
  if (!coarse_delay(a, b, lo_s, hi_s, std::max(ca.median_rate_hz, cb.median_rate_hz), options, r)) return r;

  // --- 2. fine: Gauss-Newton on x_k ~ alpha + beta * y(t_k + d) --------------------------------
  FineFit fit = make_fine_fit(a, b, ca, cb, dt_max_s, options);
  if (fit.t_x.size() < 10) {
    r.termination = "fewer than 10 samples inside the overlap for the least-squares fit";
    return r;
  }
  Eigen::Vector3d p(fit.sign * r.tau_xcorr_s, 0.0, 1.0);  // d, alpha, beta
  // Start offset and scale from the linear fit at the coarse delay: Gauss-Newton then starts
  // near the solution in all three parameters.
  {
    Eigen::Vector3d Jtr;
    fit.accumulate(p, &Jtr);
    const Eigen::Matrix2d N = fit.JtJ.bottomRightCorner<2, 2>();
    if (std::abs(N.determinant()) > 0) p.tail<2>() += N.ldlt().solve(Jtr.tail<2>().eval());
  }
  if (!gauss_newton(fit, p, options, r)) return r;
  report_fine_fit(fit, p, r);
  return r;
}

}  // namespace georeg::trajectory
