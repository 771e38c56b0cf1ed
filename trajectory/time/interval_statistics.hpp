#pragma once
// Data reduction for plots and reports: a stream cut into equal time intervals, each summarised by
// representative values (mean, weighted mean, median), its extremes, its spread and a confidence
// interval for its mean, both with the normal quantile (sigma known, or n large) and with Student's
// t (sigma estimated from the n samples of the interval, the honest choice for small n).

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace georeg::trajectory {

struct IntervalOptions {
  double interval_s = 1.0;   ///< interval length [s], > 0
  double confidence = 0.95;  ///< two-sided confidence level of the intervals for the mean, in (0, 1)
  /// Start of the first interval [s]; NaN: the first sample's time.
  double t0_s = std::numeric_limits<double>::quiet_NaN();
};

struct IntervalStatistics {
  double t_begin_s = 0.0, t_end_s = 0.0;  ///< [t_begin, t_end)
  std::size_t count = 0;                  ///< finite samples in the interval
  double mean = 0.0;
  double weighted_mean = std::numeric_limits<double>::quiet_NaN();  ///< sum(w v)/sum(w); NaN without weights
  double median = 0.0;
  double min = 0.0, max = 0.0;
  double std_dev = std::numeric_limits<double>::quiet_NaN();  ///< sample standard deviation (n - 1); NaN if n < 2
  double ci_normal_low = std::numeric_limits<double>::quiet_NaN(), ci_normal_high = ci_normal_low;
  double ci_t_low = ci_normal_low, ci_t_high = ci_normal_low;  ///< Student-t, n - 1 degrees of freedom
};

struct IntervalReduction {
  std::vector<IntervalStatistics> intervals;  ///< intervals with at least one sample, in time order
  std::size_t skipped_non_finite = 0;         ///< samples with a NaN / inf value (or weight) left out
};

/// Summarises samples (t_s[i], value[i]) per interval; `weights` is empty or one per sample (> 0,
/// e.g. 1/sigma^2). Throws std::invalid_argument naming `stream` and the record when sizes differ,
/// a time is not finite or time goes backwards, or an option is out of range.
IntervalReduction reduce_by_interval(const std::string& stream, const std::vector<double>& t_s,
                                     const std::vector<double>& value, const std::vector<double>& weights,
                                     const IntervalOptions& options = {});

/// Writes the intervals as CSV (header t_begin_s,t_end_s,count,mean,weighted_mean,median,min,max,
/// std_dev,ci_normal_low,ci_normal_high,ci_t_low,ci_t_high; empty field for NaN), atomically.
void write_interval_csv(const std::string& path, const IntervalReduction& reduction);

}  // namespace georeg::trajectory
