#include "trajectory/time/interval_statistics.hpp"

#include "io/atomic_file.hpp"
#include "core/distributions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace georeg::trajectory {

namespace {

std::string record(const std::string& stream, std::size_t i) {
  return stream + ": sample " + std::to_string(i);
}

/// Fills the statistics of one interval from its finite values (and weights).
void summarise(std::vector<double>& values, const std::vector<double>& weights, double confidence,
               IntervalStatistics& s) {
  const std::size_t n = values.size();
  s.count = n;
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(n);
  if (!weights.empty()) {
    double sw = 0.0, swv = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      sw += weights[k];
      swv += weights[k] * values[k];
    }
    s.weighted_mean = swv / sw;
  }
  const auto [mn, mx] = std::minmax_element(values.begin(), values.end());
  s.min = *mn;
  s.max = *mx;
  const std::size_t half = n / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<long>(half), values.end());
  s.median = values[half];
  if (n % 2 == 0) {
    s.median = 0.5 * (s.median + *std::max_element(values.begin(), values.begin() + static_cast<long>(half)));
  }
  if (n < 2) return;
  double ss = 0.0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.std_dev = std::sqrt(ss / static_cast<double>(n - 1));
  const double se = s.std_dev / std::sqrt(static_cast<double>(n));
  const double p = 0.5 + 0.5 * confidence;
  const double z = normal_quantile(p), t = student_t_quantile(p, static_cast<double>(n - 1));
  s.ci_normal_low = s.mean - z * se;
  s.ci_normal_high = s.mean + z * se;
  s.ci_t_low = s.mean - t * se;
  s.ci_t_high = s.mean + t * se;
}

}  // namespace

IntervalReduction reduce_by_interval(const std::string& stream, const std::vector<double>& t_s,
                                     const std::vector<double>& value, const std::vector<double>& weights,
                                     const IntervalOptions& options) {
  if (t_s.size() != value.size()) {
    throw std::invalid_argument(stream + ": " + std::to_string(t_s.size()) + " times but " +
                                std::to_string(value.size()) + " values");
  }
  if (!weights.empty() && weights.size() != value.size()) {
    throw std::invalid_argument(stream + ": " + std::to_string(weights.size()) + " weights for " +
                                std::to_string(value.size()) + " values (expected none or one each)");
  }
  if (!(options.interval_s > 0.0) || !std::isfinite(options.interval_s)) {
    throw std::invalid_argument(stream + ": IntervalOptions.interval_s must be > 0 [s]");
  }
  if (!(options.confidence > 0.0 && options.confidence < 1.0)) {
    throw std::invalid_argument(stream + ": IntervalOptions.confidence must be in (0, 1)");
  }
  IntervalReduction out;
  if (t_s.empty()) return out;
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    if (!std::isfinite(t_s[i])) throw std::invalid_argument(record(stream, i) + ": time is not finite");
    if (i > 0 && t_s[i] < t_s[i - 1]) {
      throw std::invalid_argument(record(stream, i) + ": time goes backwards (" + std::to_string(t_s[i - 1]) +
                                  " s, then " + std::to_string(t_s[i]) + " s)");
    }
  }
  const double t0 = std::isnan(options.t0_s) ? t_s.front() : options.t0_s;
  std::vector<double> values, w;
  std::size_t i = 0;
  while (i < t_s.size() && t_s[i] < t0) ++i;  // samples before t0 belong to no interval
  while (i < t_s.size()) {
    const double k = std::floor((t_s[i] - t0) / options.interval_s);
    IntervalStatistics s;
    s.t_begin_s = t0 + k * options.interval_s;
    s.t_end_s = s.t_begin_s + options.interval_s;
    values.clear();
    w.clear();
    for (; i < t_s.size() && t_s[i] < s.t_end_s; ++i) {
      const bool weight_ok = weights.empty() || (std::isfinite(weights[i]) && weights[i] > 0.0);
      if (!std::isfinite(value[i]) || !weight_ok) {
        ++out.skipped_non_finite;
        continue;
      }
      values.push_back(value[i]);
      if (!weights.empty()) w.push_back(weights[i]);
    }
    if (values.empty()) continue;
    summarise(values, w, options.confidence, s);
    out.intervals.push_back(s);
  }
  return out;
}

void write_interval_csv(const std::string& path, const IntervalReduction& reduction) {
  io::AtomicFile file(path);
  auto& o = file.stream();
  o << "t_begin_s,t_end_s,count,mean,weighted_mean,median,min,max,std_dev,ci_normal_low,ci_normal_high,ci_t_low,"
       "ci_t_high\n";
  auto field = [&o](double v) {
    if (std::isnan(v)) return;  // empty field
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    o << buf;
  };
  for (const IntervalStatistics& s : reduction.intervals) {
    field(s.t_begin_s);
    o << ',';
    field(s.t_end_s);
    o << ',' << s.count;
    for (double v : {s.mean, s.weighted_mean, s.median, s.min, s.max, s.std_dev, s.ci_normal_low, s.ci_normal_high,
                     s.ci_t_low, s.ci_t_high}) {
      o << ',';
      field(v);
    }
    o << '\n';
  }
  file.commit();
}

}  // namespace georeg::trajectory
