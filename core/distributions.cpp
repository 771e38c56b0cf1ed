#include "core/distributions.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace georeg {

namespace {
void require_probability(double p, const char* where) {
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument(std::string(where) + ": probability must be in (0, 1), got " + std::to_string(p));
  }
}

/// Continued fraction of I_x(a, b) (Numerical Recipes eq. 6.4.5), modified Lentz.
double beta_continued_fraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0, d = 1.0 - qab * x / qap;
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 300; ++m) {
    const int m2 = 2 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::abs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-16) break;
  }
  return h;
}

/// Regularised lower incomplete gamma P(a, x) by its series (Numerical Recipes 3rd ed., eq. 6.2.5);
/// converges fast for x < a + 1.
double gamma_p_series(double a, double x) {
  double ap = a, del = 1.0 / a, sum = del;
  for (int n = 0; n < 1000; ++n) {
    ap += 1.0;
    del *= x / ap;
    sum += del;
    if (std::abs(del) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

/// Regularised upper incomplete gamma Q(a, x) by its continued fraction (NR eq. 6.2.7, modified
/// Lentz); converges fast for x >= a + 1.
double gamma_q_continued_fraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::abs(del - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

/// P(a, x) for a > 0, x >= 0 (NR sec. 6.2: series below a + 1, continued fraction above).
double gamma_p(double a, double x) {
  if (x <= 0.0) return 0.0;
  return x < a + 1.0 ? gamma_p_series(a, x) : 1.0 - gamma_q_continued_fraction(a, x);
}

void require_dof(double dof, const char* where) {
  if (!(dof > 0.0) || !std::isfinite(dof)) {
    throw std::invalid_argument(std::string(where) + ": degrees of freedom must be finite and > 0, got " +
                                std::to_string(dof));
  }
}

/// CDF of the non-central chi^2(dof, lambda) as the Poisson mixture of central chi^2 CDFs
/// F(x) = sum_j e^(-lambda/2) (lambda/2)^j / j! * P(dof/2 + j, x/2) (Johnson, Kotz & Balakrishnan,
/// "Continuous univariate distributions" vol. 2, eq. 29.2), summed outwards from the Poisson mode
/// so no weight underflows before it matters.
double noncentral_chi_square_cdf(double x, double dof, double lambda) {
  if (x <= 0.0) return 0.0;
  const double mu = 0.5 * lambda;
  if (mu == 0.0) return gamma_p(0.5 * dof, 0.5 * x);
  const long mode = static_cast<long>(std::floor(mu));
  auto weight = [&](long j) { return std::exp(-mu + j * std::log(mu) - std::lgamma(j + 1.0)); };
  double sum = 0.0;
  for (long j = mode; j < mode + 100000; ++j) {  // upwards: weights and P both fall
    const double w = weight(j);
    sum += w * gamma_p(0.5 * dof + j, 0.5 * x);
    if (w < 1e-17 && j > mode) break;
  }
  for (long j = mode - 1; j >= 0; --j) {  // downwards: weights fall, P rises to <= 1
    const double w = weight(j);
    sum += w * gamma_p(0.5 * dof + j, 0.5 * x);
    if (w < 1e-17) break;
  }
  return std::min(1.0, sum);
}
}  // namespace

double normal_quantile(double p) {
  require_probability(p, "normal_quantile");
  // Acklam's coefficients (central and tail regions).
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                             1.383577518672690e+02, -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00, 2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  const double lo = 0.02425, hi = 1.0 - lo;
  double x;
  if (p < lo) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= hi) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log(1.0 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  // One Halley step on Phi(x) - p with Phi from erfc (full double precision).
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2.0 * M_PI) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

double incomplete_beta(double a, double b, double x) {
  if (!(a > 0.0 && b > 0.0) || !(x >= 0.0 && x <= 1.0)) {
    throw std::invalid_argument("incomplete_beta: need a, b > 0 and 0 <= x <= 1");
  }
  if (x == 0.0 || x == 1.0) return x;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) +
                                b * std::log1p(-x));
  // The continued fraction converges fast for x < (a + 1) / (a + b + 2); use symmetry otherwise.
  if (x < (a + 1.0) / (a + b + 2.0)) return front * beta_continued_fraction(a, b, x) / a;
  return 1.0 - front * beta_continued_fraction(b, a, 1.0 - x) / b;
}

double student_t_cdf(double t, double dof) {
  if (!(dof > 0.0)) throw std::invalid_argument("student_t_cdf: degrees of freedom must be > 0");
  const double x = dof / (dof + t * t);
  const double tail = 0.5 * incomplete_beta(0.5 * dof, 0.5, x);  // P(T > |t|)
  return t >= 0.0 ? 1.0 - tail : tail;
}

double student_t_quantile(double p, double dof) {
  require_probability(p, "student_t_quantile");
  if (!(dof > 0.0)) throw std::invalid_argument("student_t_quantile: degrees of freedom must be > 0");
  if (p == 0.5) return 0.0;
  // Bracket, then Newton steps kept inside the bracket (bisection when a step leaves it).
  double lo = -1.0, hi = 1.0;
  while (student_t_cdf(lo, dof) > p) lo *= 2.0;
  while (student_t_cdf(hi, dof) < p) hi *= 2.0;
  double t = normal_quantile(p);
  if (!(t > lo && t < hi)) t = 0.5 * (lo + hi);
  const double log_norm = std::lgamma(0.5 * (dof + 1.0)) - std::lgamma(0.5 * dof) - 0.5 * std::log(dof * M_PI);
  for (int it = 0; it < 200; ++it) {
    const double f = student_t_cdf(t, dof) - p;
    if (f > 0.0) hi = t; else lo = t;
    const double pdf = std::exp(log_norm - 0.5 * (dof + 1.0) * std::log1p(t * t / dof));
    double next = t - f / pdf;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - t) <= 1e-14 * std::max(1.0, std::abs(t))) return next;
    t = next;
  }
  return t;
}

double chi_square_cdf(double x, double dof) {
  require_dof(dof, "chi_square_cdf");
  if (std::isnan(x)) throw std::invalid_argument("chi_square_cdf: x is NaN");
  if (x == std::numeric_limits<double>::infinity()) return 1.0;
  return gamma_p(0.5 * dof, 0.5 * x);
}

double chi_square_quantile(double p, double dof) {
  require_probability(p, "chi_square_quantile");
  require_dof(dof, "chi_square_quantile");
  // Bracket [lo, hi] with cdf(lo) < p <= cdf(hi), then Newton on cdf(x) - p with the density,
  // bisecting whenever a step leaves the bracket (safeguarded Newton; NR sec. 9.4).
  double lo = 0.0, hi = std::max(1.0, dof);
  while (chi_square_cdf(hi, dof) < p) {
    lo = hi;
    hi *= 2.0;
  }
  // Start: Wilson-Hilferty (1931) cube-root normal approximation, good to ~1 % for dof >= 1.
  const double z = normal_quantile(p), c = 2.0 / (9.0 * dof);
  double x = dof * std::pow(std::max(1.0 - c + z * std::sqrt(c), 1e-3), 3.0);
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  const double k = 0.5 * dof, log_norm = -k * std::log(2.0) - std::lgamma(k);
  for (int it = 0; it < 300; ++it) {
    const double f = chi_square_cdf(x, dof) - p;
    if (f == 0.0) return x;
    if (f > 0.0) hi = x; else lo = x;
    const double pdf = std::exp(log_norm + (k - 1.0) * std::log(x) - 0.5 * x);
    double next = pdf > 0.0 ? x - f / pdf : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    // Relative tolerances: quantiles for dof < 2 and small p lie far below 1 (1e-24 at p 1e-6, dof 0.5).
    if (std::abs(next - x) <= 1e-14 * x || hi - lo <= 1e-15 * hi) return next;
    x = next;
  }
  return x;
}

double noncentrality_for_power(double alpha, double power, double dof) {
  require_probability(alpha, "noncentrality_for_power (alpha)");
  require_probability(power, "noncentrality_for_power (power)");
  require_dof(dof, "noncentrality_for_power");
  const double critical = chi_square_quantile(1.0 - alpha, dof);
  if (power <= alpha) return 0.0;  // the central distribution already rejects with probability alpha
  // Power of the test 1 - F_nc(critical; dof, lambda) rises monotonically with lambda: bracket and
  // bisect. For dof = 1 this is P(|z + sqrt(lambda)| > z_{1-alpha/2}), whose solution is Baarda's
  // (z_{1-alpha/2} + z_power)^2 up to the negligible far tail (17.07 for 0.001 / 0.80).
  auto miss = [&](double lambda) { return noncentral_chi_square_cdf(critical, dof, lambda) - (1.0 - power); };
  double lo = 0.0, hi = 1.0;
  while (miss(hi) > 0.0) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e7) throw std::invalid_argument("noncentrality_for_power: no solution below 1e7");
  }
  for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (miss(mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace georeg
