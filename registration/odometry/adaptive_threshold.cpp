#include "registration/odometry/adaptive_threshold.hpp"

#include "core/options.hpp"

#include <cmath>
#include <stdexcept>

namespace georeg::registration {

void AdaptiveThresholdOptions::validate() const {
  if (!(initial_threshold > 0.0) || !std::isfinite(initial_threshold)) throw std::invalid_argument("initial_threshold must be > 0 [m]");
  if (!(min_motion >= 0.0) || !std::isfinite(min_motion)) throw std::invalid_argument("min_motion must be >= 0 [m]");
  if (!(max_range > 0.0) || !std::isfinite(max_range)) throw std::invalid_argument("max_range must be > 0 [m]");
}

AdaptiveThreshold::AdaptiveThreshold(const AdaptiveThresholdOptions& options) : options_(options) {
  validate_as("AdaptiveThresholdOptions", options_);
}

double AdaptiveThreshold::model_error(const Eigen::Isometry3d& model_deviation, double max_range) {
  const double theta = Eigen::AngleAxisd(model_deviation.linear()).angle();
  return 2.0 * max_range * std::sin(0.5 * theta) + model_deviation.translation().norm();
}

void AdaptiveThreshold::update(const Eigen::Isometry3d& model_deviation, const Eigen::Isometry3d& motion) {
  if (motion.translation().norm() < options_.min_motion) return;
  const double delta = model_error(model_deviation, options_.max_range);
  sum_sq_ += delta * delta;
  ++samples_;
}

double AdaptiveThreshold::sigma() const {
  return samples_ == 0 ? 0.0 : std::sqrt(sum_sq_ / static_cast<double>(samples_));
}

double AdaptiveThreshold::threshold() const {
  return samples_ == 0 ? options_.initial_threshold : 3.0 * sigma();
}

}  // namespace georeg::registration
