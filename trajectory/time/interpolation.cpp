#include "trajectory/time/interpolation.hpp"

#include "trajectory/time/time_checks.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace georeg::trajectory {

namespace {

/// Finds, for a sequence of query times, the first sample strictly after each query. Sorted
/// queries advance a cursor (a few linear steps, then binary search over the rest), so a sorted
/// sweep costs O(n + m); a query going back in time restarts with a binary search.
class Cursor {
 public:
  explicit Cursor(const std::vector<double>& t_s) : t_(t_s) {}

  /// Index of the first sample with t > e (t_.size() if none).
  std::size_t upper(double e) {
    // 8 linear steps cover the usual case (epochs at a rate similar to the samples') without the
    // log n of a search; farther jumps switch to binary search.
    constexpr std::size_t kLinearSteps = 8;
    if (e < last_) {
      pos_ = std::size_t(std::upper_bound(t_.begin(), t_.end(), e) - t_.begin());
    } else {
      std::size_t steps = 0;
      while (pos_ < t_.size() && t_[pos_] <= e && steps < kLinearSteps) {
        ++pos_;
        ++steps;
      }
      if (pos_ < t_.size() && t_[pos_] <= e)
        pos_ = std::size_t(std::upper_bound(t_.begin() + pos_, t_.end(), e) - t_.begin());
    }
    last_ = e;
    return pos_;
  }

 private:
  const std::vector<double>& t_;
  std::size_t pos_ = 0;
  double last_ = -std::numeric_limits<double>::infinity();
};

void require_finite_epochs(const std::vector<double>& epochs_s, const std::string& name,
                           const char* what) {
  for (std::size_t k = 0; k < epochs_s.size(); ++k)
    if (!std::isfinite(epochs_s[k]))
      throw std::invalid_argument("stream '" + name + "': " + what + " " + std::to_string(k) +
                                  " is not a finite time");
}

[[noreturn]] void throw_refused(const std::string& name, std::size_t k, double e,
                                const std::vector<double>& t, const Bracket& b) {
  std::ostringstream msg;
  msg.precision(15);
  msg << "stream '" << name << "': epoch " << k << " (t = " << e << " s) ";
  if (b.status == EpochStatus::Outside) {
    msg << "is outside the stream's span [" << t.front() << ", " << t.back()
        << "] s; expected an epoch within it (or InterpolationOptions.outside = MarkNaN)";
  } else {
    msg << "falls in a gap of " << t[b.i0 + 1] - t[b.i0] << " s between records " << b.i0
        << " and " << b.i0 + 1 << ", longer than max_gap_s; (InterpolationOptions.in_gap = MarkNaN"
        << " reports it per epoch instead)";
  }
  throw std::invalid_argument(msg.str());
}

}  // namespace

void InterpolationOptions::validate() const {
  if (!(max_gap_s > 0.0))  // also rejects NaN; infinity is the documented "never"
    throw std::invalid_argument("InterpolationOptions.max_gap_s = " + std::to_string(max_gap_s) +
                                ": expected a length > 0 s (infinity: no limit)");
}

std::vector<Bracket> bracket_epochs(const std::vector<double>& t_s, const std::string& name,
                                    const std::vector<double>& epochs_s,
                                    const InterpolationOptions& options) {
  options.validate();
  if (t_s.empty())
    throw std::invalid_argument("stream '" + name + "': no samples; cannot interpolate");
  require_monotonic(t_s, name);
  require_finite_epochs(epochs_s, name, "epoch");

  const std::size_t n = t_s.size();
  std::vector<Bracket> out(epochs_s.size());
  Cursor cursor(t_s);
  for (std::size_t k = 0; k < epochs_s.size(); ++k) {
    const double e = epochs_s[k];
    Bracket& b = out[k];
    if (e < t_s.front() || e > t_s.back()) {
      b.status = EpochStatus::Outside;
      if (options.outside == RefusePolicy::Throw) throw_refused(name, k, e, t_s, b);
      continue;
    }
    if (n == 1) continue;  // e == t_s[0]: the sample itself, weight 0
    const std::size_t upper = cursor.upper(e);  // in [1, n] since t_s[0] <= e
    if (upper == n) {  // e == t_s.back(): the last sample, as the end of the last step
      b.i0 = n - 2;
      b.weight = 1.0;
      continue;
    }
    b.i0 = upper - 1;
    const double step_s = t_s[upper] - t_s[b.i0];
    b.weight = (e - t_s[b.i0]) / step_s;
    if (b.weight > 0.0 && step_s > options.max_gap_s) {
      b.status = EpochStatus::InGap;
      if (options.in_gap == RefusePolicy::Throw) throw_refused(name, k, e, t_s, b);
    }
  }
  return out;
}

Eigen::Quaterniond slerp_shortest(const Eigen::Quaterniond& q0, const Eigen::Quaterniond& q1,
                                  double weight) {
  // q(w) = q0 * exp(w * log(q0^-1 q1)); q and -q are one rotation, so the relative quaternion is
  // taken with w >= 0, its rotation angle in [0, pi]: the shorter way round.
  Eigen::Quaterniond d = q0.conjugate() * q1;
  if (d.w() < 0) d.coeffs() = -d.coeffs();
  const double s = d.vec().norm();
  if (s == 0.0) return q0;
  const double half_angle = std::atan2(s, d.w());
  const double h = weight * half_angle;
  Eigen::Quaterniond step;
  step.w() = std::cos(h);
  step.vec() = (std::sin(h) / s) * d.vec();
  return q0 * step;
}

Interpolated<Eigen::Quaterniond> interpolate(const AttitudeSeries& s,
                                             const std::vector<double>& epochs_s,
                                             const InterpolationOptions& options) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  return detail::interpolate_with(s, epochs_s, options, Eigen::Quaterniond(nan, nan, nan, nan),
                                  slerp_shortest);
}

std::vector<double> equidistant_epochs(double start_s, double end_s, double rate_hz) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz))
    throw std::invalid_argument("equidistant_epochs: rate_hz = " + std::to_string(rate_hz) +
                                ": expected a finite rate > 0 Hz");
  if (!std::isfinite(start_s) || !std::isfinite(end_s) || end_s < start_s)
    throw std::invalid_argument("equidistant_epochs: span [" + std::to_string(start_s) + ", " +
                                std::to_string(end_s) + "] s: expected finite start <= end");
  const double period_s = 1.0 / rate_hz;
  // 1e-9 of a period: a span that is a whole number of periods up to rounding keeps its last epoch.
  const auto count = std::size_t(std::floor((end_s - start_s) * rate_hz + 1e-9)) + 1;
  std::vector<double> epochs(count);
  for (std::size_t k = 0; k < count; ++k) epochs[k] = std::min(start_s + double(k) * period_s, end_s);
  return epochs;
}

EventMatch align_nearest(const std::vector<double>& t_s, const std::string& name,
                         const std::vector<double>& events_s, double tolerance_s) {
  if (!(tolerance_s >= 0.0))
    throw std::invalid_argument("align_nearest: tolerance_s = " + std::to_string(tolerance_s) +
                                ": expected a tolerance >= 0 s");
  require_monotonic(t_s, name);
  require_finite_epochs(events_s, name, "event");

  EventMatch m;
  m.index.assign(events_s.size(), -1);
  m.dt_s.assign(events_s.size(), std::numeric_limits<double>::quiet_NaN());
  if (t_s.empty()) return m;
  Cursor cursor(t_s);
  for (std::size_t k = 0; k < events_s.size(); ++k) {
    const double e = events_s[k];
    const std::size_t upper = cursor.upper(e);
    // Candidates: the last sample at or before e, and the first after it.
    std::size_t best = upper;
    if (upper == t_s.size() || (upper > 0 && e - t_s[upper - 1] <= t_s[upper] - e)) best = upper - 1;
    const double dt = t_s[best] - e;
    if (std::abs(dt) <= tolerance_s) {
      m.index[k] = std::ptrdiff_t(best);
      m.dt_s[k] = dt;
      ++m.num_matched;
    }
  }
  return m;
}

}  // namespace georeg::trajectory
