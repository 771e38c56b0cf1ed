#include "trajectory/time/time_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace georeg::trajectory {

void TimeCheckOptions::validate() const {
  if (!(gap_factor > 1.0) || !std::isfinite(gap_factor))
    throw std::invalid_argument("TimeCheckOptions.gap_factor = " + std::to_string(gap_factor) +
                                ": expected a finite factor > 1");
  if (!(min_gap_s >= 0.0) || !std::isfinite(min_gap_s))
    throw std::invalid_argument("TimeCheckOptions.min_gap_s = " + std::to_string(min_gap_s) +
                                ": expected a finite length >= 0 s");
}

TimeCheckReport check_times(const std::vector<double>& t_s, const std::string& name,
                            TimeScale time_scale, const TimeCheckOptions& options) {
  options.validate();
  TimeCheckReport r;
  r.name = name;
  r.time_scale = time_scale;
  r.num_samples = t_s.size();

  // One pass classifies each step between consecutive finite times; a non-finite time is
  // reported and skipped, so the step over it is measured from the last finite time.
  std::vector<double> positive_dt;
  positive_dt.reserve(t_s.size());
  std::vector<std::size_t> positive_index;  // the earlier record of each positive step
  positive_index.reserve(t_s.size());
  bool have_prev = false;
  std::size_t prev = 0;
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (!std::isfinite(t_s[i])) {
      r.non_finite.push_back(i);
      continue;
    }
    if (!have_prev) {
      r.start_s = t_s[i];
    } else {
      const double dt = t_s[i] - t_s[prev];
      if (dt > 0) {
        positive_dt.push_back(dt);
        positive_index.push_back(prev);
      } else if (dt == 0) {
        r.duplicates.push_back(i);
      } else {
        r.non_monotonic.push_back({i, dt});
      }
    }
    r.end_s = t_s[i];
    have_prev = true;
    prev = i;
  }
  if (positive_dt.empty()) return r;

  std::vector<double> sorted = positive_dt;
  const std::size_t mid = sorted.size() / 2;
  std::nth_element(sorted.begin(), sorted.begin() + mid, sorted.end());
  double median = sorted[mid];
  if (sorted.size() % 2 == 0) {
    median = 0.5 * (median + *std::max_element(sorted.begin(), sorted.begin() + mid));
  }
  r.median_dt_s = median;
  r.median_rate_hz = 1.0 / median;
  r.max_dt_s = *std::max_element(positive_dt.begin(), positive_dt.end());
  if (r.end_s > r.start_s) r.mean_rate_hz = double(r.num_samples - 1) / (r.end_s - r.start_s);

  const double gap_threshold_s = std::max(options.gap_factor * median, options.min_gap_s);
  for (std::size_t k = 0; k < positive_dt.size(); ++k) {
    if (positive_dt[k] > gap_threshold_s) {
      const std::size_t i = positive_index[k];
      r.gaps.push_back({i, t_s[i], t_s[i] + positive_dt[k], positive_dt[k]});
    }
  }
  return r;
}

std::string TimeCheckReport::brief_report() const {
  double longest_gap_s = 0.0;
  for (const TimeGap& g : gaps) longest_gap_s = std::max(longest_gap_s, g.length_s);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s: %zu samples, %.6f..%.6f s (%s), median dt %.3f ms (%.2f Hz), mean %.2f Hz, "
                "max dt %.3f ms, %zu gaps (longest %.3f s), %zu duplicates, %zu backward steps, "
                "%zu non-finite times",
                name.c_str(), num_samples, start_s, end_s, to_string(time_scale),
                median_dt_s * 1e3, median_rate_hz, mean_rate_hz, max_dt_s * 1e3, gaps.size(),
                longest_gap_s, duplicates.size(), non_monotonic.size(), non_finite.size());
  return buf;
}

void require_monotonic(const std::vector<double>& t_s, const std::string& name) {
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    const bool finite = std::isfinite(t_s[i]);
    if (finite && (i == 0 || t_s[i] > t_s[i - 1])) continue;
    // Only the failing record pays for message formatting.
    std::ostringstream msg;
    msg.precision(17);
    msg << "stream '" << name << "': record " << i << ": time " << t_s[i];
    if (!finite) {
      msg << " is not finite; expected strictly increasing finite times";
    } else {
      msg << " s is " << (t_s[i] == t_s[i - 1] ? "equal to" : "before") << " record " << i - 1
          << " (" << t_s[i - 1] << " s, dt " << t_s[i] - t_s[i - 1]
          << " s); expected strictly increasing times (check_times reports all faults)";
    }
    throw std::invalid_argument(msg.str());
  }
}

}  // namespace georeg::trajectory
