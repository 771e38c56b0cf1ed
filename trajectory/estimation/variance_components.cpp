#include "trajectory/estimation/variance_components.hpp"

#include "core/enum_names.hpp"
#include "core/options.hpp"
#include "io/atomic_file.hpp"
#include "core/distributions.hpp"
#include "io/text_parse.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace georeg::trajectory {

namespace {
constexpr EnumName<ObservationGroup> kObservationGroupNames[] = {
    {ObservationGroup::GnssPosition, "gnss_position"},
    {ObservationGroup::GnssVelocity, "gnss_velocity"},
    {ObservationGroup::OdometerSpeed, "odometer_speed"},
    {ObservationGroup::NonHolonomic, "non_holonomic"},
    {ObservationGroup::Zupt, "zupt"},
};
}  // namespace

const char* to_string(ObservationGroup value) { return enum_name(kObservationGroupNames, value); }

void VarianceComponentOptions::validate() const {
  if (!(window_s > 0.0) || !std::isfinite(window_s)) throw std::invalid_argument("window_s must be finite and > 0 [s]");
  if (!(min_redundancy > 0.0) || !std::isfinite(min_redundancy)) throw std::invalid_argument("min_redundancy must be finite and > 0");
  if (!(alpha > 0.0 && alpha < 1.0)) throw std::invalid_argument("alpha must lie in (0, 1)");
  if (!(max_factor >= 1.0) || !std::isfinite(max_factor)) throw std::invalid_argument("max_factor must be finite and >= 1");
}

VarianceComponentEstimator::VarianceComponentEstimator(const VarianceComponentOptions& options)
    : options_(options) {
  validate_as("VarianceComponentOptions", options);
  factor_.fill(1.0);
}

void VarianceComponentEstimator::add(double t_s, const std::vector<ObservationGroup>& groups, const UpdateTest& test) {
  if (groups.size() != test.num_observations || test.redundancy.size() != test.num_observations) {
    throw std::invalid_argument("VarianceComponentEstimator::add: " + std::to_string(groups.size()) +
                                " groups for " + std::to_string(test.num_observations) + " observations");
  }
  if (!open_) {
    open_ = true;
    t_start_s_ = t_s;
  }
  while (t_s >= t_start_s_ + options_.window_s) close(t_start_s_ + options_.window_s);
  std::array<std::size_t, kNumObservationGroups> component{};
  for (std::size_t i = 0; i < groups.size(); ++i) {
    const auto g = static_cast<std::size_t>(groups[i]);
    const std::size_t c = component[g]++;
    const bool used = !test.excluded[i] && test.redundancy[i] > 0.0;
    if (c < kMaxComponents) {  // whiteness of the w-values, pairs of consecutive used values
      if (used && have_last_[g][c]) {
        lag_product_[g] += test.w[i] * last_w_[g][c];
        lag_square_[g] += test.w[i] * test.w[i];
        ++lag_pairs_[g];
      }
      have_last_[g][c] = used;
      last_w_[g][c] = test.w[i];
    }
    if (!used) continue;
    redundancy_[g] += test.redundancy[i];
    weighted_[g] += test.weighted_residual[i];
    ++count_[g];
  }
}

void VarianceComponentEstimator::finish(double t_s) {
  if (open_) close(std::max(t_s, t_start_s_));
  open_ = false;
}

void VarianceComponentEstimator::close(double t_end_s) {
  for (std::size_t g = 0; g < kNumObservationGroups; ++g) {
    if (count_[g] == 0) continue;
    VarianceComponentWindow w;
    w.t_start_s = t_start_s_;
    w.t_end_s = t_end_s;
    w.group = static_cast<ObservationGroup>(g);
    w.observations = count_[g];
    w.redundancy = redundancy_[g];
    w.weighted_sum = weighted_[g];
    w.factor_in_use = w.factor_next = factor_[g];
    w.lag1_pairs = lag_pairs_[g];
    if (w.lag1_pairs > 0 && lag_square_[g] > 0.0) {
      w.lag1_autocorrelation = lag_product_[g] / lag_square_[g];
      w.white = std::abs(w.lag1_autocorrelation) * std::sqrt(static_cast<double>(w.lag1_pairs)) <=
                normal_quantile(1.0 - 0.5 * options_.alpha);
    }
    if (w.redundancy >= options_.min_redundancy) {
      w.variance_factor = w.weighted_sum / w.redundancy;
      w.variance_factor_sd = w.variance_factor * std::sqrt(2.0 / w.redundancy);
      w.chi2_lower = chi_square_quantile(0.5 * options_.alpha, w.redundancy);
      w.chi2_upper = chi_square_quantile(1.0 - 0.5 * options_.alpha, w.redundancy);
      w.passed = w.weighted_sum >= w.chi2_lower && w.weighted_sum <= w.chi2_upper;
      // Inflating R is always safe; shrinking it only on white innovations, where a factor below
      // 1 means noise overstated, not time-correlated errors (same signature: both colour them).
      if (options_.adapt && !w.passed && (w.white || w.variance_factor > 1.0)) {
        factor_[g] = std::clamp(factor_[g] * w.variance_factor, 1.0 / options_.max_factor, options_.max_factor);
        w.factor_next = factor_[g];
      }
    } else {
      w.variance_factor = w.variance_factor_sd = 0.0;  // too little redundancy: not estimated
    }
    windows_.push_back(w);
  }
  redundancy_.fill(0.0);
  weighted_.fill(0.0);
  count_.fill(0);
  lag_product_.fill(0.0);
  lag_square_.fill(0.0);
  lag_pairs_.fill(0);
  t_start_s_ = t_end_s;
}

PooledVarianceComponent pool_variance_components(const std::vector<VarianceComponentWindow>& windows,
                                                 ObservationGroup group) {
  PooledVarianceComponent p;
  p.group = group;
  for (const VarianceComponentWindow& w : windows) {
    if (w.group != group || w.variance_factor_sd == 0.0) continue;  // not estimated: too little redundancy
    ++p.windows;
    p.rejected += !w.passed;
    p.not_white += !w.white;
    p.observations += w.observations;
    p.redundancy += w.redundancy;
    p.weighted_sum += w.weighted_sum;
    p.mean_lag1_autocorrelation += w.lag1_autocorrelation;
  }
  if (p.windows == 0) return p;
  p.variance_factor = p.weighted_sum / p.redundancy;
  p.variance_factor_sd = p.variance_factor * std::sqrt(2.0 / p.redundancy);
  p.mean_lag1_autocorrelation /= static_cast<double>(p.windows);
  return p;
}

void write_variance_components_csv(const std::string& path, const std::vector<VarianceComponentWindow>& windows) {
  std::string text =
      "t_start_s,t_end_s,group,observations,redundancy,weighted_sum,variance_factor,variance_factor_sd,chi2_lower,"
      "chi2_upper,passed,factor_in_use,factor_next,lag1_autocorrelation,lag1_pairs,white\n";
  for (const VarianceComponentWindow& w : windows) {
    for (double v : {w.t_start_s, w.t_end_s}) {
      io::append_number(text, v);
      text += ',';
    }
    text += to_string(w.group);
    text += ',' + std::to_string(w.observations) + ',';
    for (double v : {w.redundancy, w.weighted_sum, w.variance_factor, w.variance_factor_sd, w.chi2_lower, w.chi2_upper}) {
      io::append_number(text, v);
      text += ',';
    }
    text += w.passed ? "1," : "0,";
    io::append_number(text, w.factor_in_use);
    text += ',';
    io::append_number(text, w.factor_next);
    text += ',';
    io::append_number(text, w.lag1_autocorrelation);
    text += ',' + std::to_string(w.lag1_pairs) + (w.white ? ",1\n" : ",0\n");
  }
  io::AtomicFile file(path);
  file.stream() << text;
  file.commit();
}

}  // namespace georeg::trajectory
