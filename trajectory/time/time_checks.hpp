#pragma once
// Time-stamp checks of one stream: rate, gaps, duplicates and non-monotonic steps. Faults are
// reported, never repaired: a reordered or de-duplicated log hides a logger or clock problem
// that the user must see, and which record to keep is the caller's decision.

#include "trajectory/time/time_series.hpp"

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace georeg::trajectory {

struct TimeCheckOptions {
  /// A step dt > gap_factor * median dt is a gap [-]. 3: well above the jitter of a regular
  /// logger (comma2k19 CAN at ~83 Hz has dt 0.2..26 ms), well below a lost second.
  double gap_factor = 3.0;
  /// And a gap is at least this long [s] (0: the factor alone decides); keeps a jittery stream's
  /// long-but-harmless steps out of the report.
  double min_gap_s = 0.0;

  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

/// A gap between record `index` and record `index + 1`.
struct TimeGap {
  std::size_t index = 0;  ///< last record before the gap
  double start_s = 0.0;   ///< t[index]
  double end_s = 0.0;     ///< t[index + 1]
  double length_s = 0.0;  ///< end_s - start_s
};

/// A step that does not advance time: t[index] - t[index - 1] = dt_s <= 0.
struct TimeStep {
  std::size_t index = 0;  ///< the later record of the step
  double dt_s = 0.0;
};

struct TimeCheckReport {
  std::string name;  ///< stream name
  TimeScale time_scale = TimeScale::Relative;
  std::size_t num_samples = 0;
  double start_s = std::numeric_limits<double>::quiet_NaN();  ///< first finite time
  double end_s = std::numeric_limits<double>::quiet_NaN();    ///< last finite time
  /// Median of the positive steps [s] (duplicates and backward steps excluded, so a fault does not
  /// bias the rate); NaN with fewer than two increasing samples.
  double median_dt_s = std::numeric_limits<double>::quiet_NaN();
  double median_rate_hz = std::numeric_limits<double>::quiet_NaN();  ///< 1 / median_dt_s
  /// (num_samples - 1) / (end_s - start_s): the rate a logger with gaps actually delivered.
  double mean_rate_hz = std::numeric_limits<double>::quiet_NaN();
  double max_dt_s = std::numeric_limits<double>::quiet_NaN();  ///< longest positive step [s]
  std::vector<TimeGap> gaps;
  std::vector<std::size_t> duplicates;  ///< records whose time equals the previous record's
  std::vector<TimeStep> non_monotonic;  ///< records whose time is before the previous record's
  std::vector<std::size_t> non_finite;  ///< records with a NaN or infinite time

  /// No duplicates, no backward steps, no non-finite times (gaps are allowed: a stream with gaps
  /// is usable, interpolation refuses inside them by option).
  bool monotonic() const { return duplicates.empty() && non_monotonic.empty() && non_finite.empty(); }
  /// One line, e.g. (comma2k19 CAN speed) "can_speed: 4974 samples, 46408.589503..46468.577617 s
  /// (device_boot), median dt 11.211 ms (89.20 Hz), mean 82.90 Hz, max dt 26.461 ms, 0 gaps
  /// (longest 0.000 s), 0 duplicates, 0 backward steps, 0 non-finite times".
  std::string brief_report() const;
};

/// Checks the times of a stream. O(n log n) (the median); never throws for bad times, only for
/// bad options.
TimeCheckReport check_times(const std::vector<double>& t_s, const std::string& name,
                            TimeScale time_scale = TimeScale::Relative,
                            const TimeCheckOptions& options = {});
template <class Value>
TimeCheckReport check_times(const Series<Value>& series, const TimeCheckOptions& options = {}) {
  return check_times(series.t_s, series.name, series.time_scale, options);
}

/// Throws std::invalid_argument naming the stream and the first record whose time is not finite
/// or not strictly after the previous one (with both times and dt): what every synchronisation
/// step demands before it relies on binary search.
void require_monotonic(const std::vector<double>& t_s, const std::string& name);
template <class Value>
void require_monotonic(const Series<Value>& series) {
  require_monotonic(series.t_s, series.name);
}

}  // namespace georeg::trajectory
