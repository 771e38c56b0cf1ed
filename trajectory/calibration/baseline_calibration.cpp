#include "trajectory/calibration/baseline_calibration.hpp"

#include "core/constants.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace georeg::trajectory {

namespace {

/// Trapezoid integral of a scalar series over [a, b], linear inside samples; requires a, b within
/// the series span.
double integrate(const TimeSeries<1>& s, double a, double b) {
  const auto& t = s.t_s;
  auto value_at = [&](std::size_t i, double x) {
    const double w = (x - t[i]) / (t[i + 1] - t[i]);
    return (1.0 - w) * s.values[i](0) + w * s.values[i + 1](0);
  };
  std::size_t i = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), a) - t.begin());
  i = std::max<std::size_t>(i, 1) - 1;
  double sum = 0.0, x0 = a, v0 = value_at(i, a);
  for (; i + 1 < t.size() && t[i + 1] < b; ++i) {
    sum += 0.5 * (v0 + s.values[i + 1](0)) * (t[i + 1] - x0);
    x0 = t[i + 1];
    v0 = s.values[i + 1](0);
  }
  const std::size_t j = std::min(i, t.size() - 2);
  sum += 0.5 * (v0 + value_at(j, b)) * (b - x0);
  return sum;
}

CalibrationEstimate summarise(std::vector<double> values, const char* what) {
  if (values.empty()) throw std::invalid_argument(std::string(what) + ": no baseline fits the data");
  CalibrationEstimate e;
  const double n = static_cast<double>(values.size());
  for (double v : values) e.value += v / n;
  if (values.size() > 1) {
    double ss = 0.0;
    for (double v : values) ss += (v - e.value) * (v - e.value);
    e.std_dev = std::sqrt(ss / (n - 1.0));
    e.sigma_mean = e.std_dev / std::sqrt(n);
  }
  e.per_baseline = std::move(values);
  return e;
}

}  // namespace

CalibrationEstimate odometer_scale_from_gnss(const std::vector<double>& t_s, const std::vector<Eigen::Vector2d>& en_m,
                                             const TimeSeries<1>& odometer_speed_mps, double min_length_m,
                                             double step_m) {
  if (t_s.size() != en_m.size()) throw std::invalid_argument("odometer_scale_from_gnss: times and positions differ in size");
  if (!(min_length_m > step_m && step_m > 0.0)) throw std::invalid_argument("odometer_scale_from_gnss: need min_length_m > step_m > 0");
  std::vector<double> scales;
  std::size_t start = 0;
  while (start < t_s.size()) {
    // Walk fixes at least step_m apart until the path reaches min_length_m.
    double path = 0.0;
    std::size_t last = start, end = start;
    for (std::size_t k = start + 1; k < t_s.size() && path < min_length_m; ++k) {
      const double d = (en_m[k] - en_m[last]).norm();
      if (d >= step_m) {
        path += d;
        last = k;
        end = k;
      }
    }
    if (path < min_length_m || end == start) break;
    if (t_s[start] >= odometer_speed_mps.start_s() && t_s[end] <= odometer_speed_mps.end_s()) {
      const double odo = integrate(odometer_speed_mps, t_s[start], t_s[end]);
      if (odo > 0.0) scales.push_back(path / odo);
    }
    start = end;
  }
  return summarise(std::move(scales), "odometer_scale_from_gnss");
}

CalibrationEstimate gyro_z_offset_from_gnss(const std::vector<double>& t_s, const std::vector<double>& course_rad,
                                            const TimeSeries<1>& yaw_rate_radps, double duration_s) {
  if (t_s.size() != course_rad.size()) throw std::invalid_argument("gyro_z_offset_from_gnss: times and courses differ in size");
  if (!(duration_s > 0.0)) throw std::invalid_argument("gyro_z_offset_from_gnss: duration_s must be > 0");
  std::vector<double> offsets;
  std::size_t start = 0;
  while (start < t_s.size()) {
    std::size_t end = start;
    while (end + 1 < t_s.size() && t_s[end] - t_s[start] < duration_s) ++end;
    const double dt = t_s[end] - t_s[start];
    if (dt < duration_s) break;
    if (t_s[start] >= yaw_rate_radps.start_s() && t_s[end] <= yaw_rate_radps.end_s()) {
      // Azimuth change wrapped to (-pi, pi]: baselines are short enough not to turn further.
      const double d_az = std::remainder(course_rad[end] - course_rad[start], 2.0 * kPi);
      offsets.push_back((integrate(yaw_rate_radps, t_s[start], t_s[end]) - d_az) / dt);
    }
    start = end;
  }
  return summarise(std::move(offsets), "gyro_z_offset_from_gnss");
}

}  // namespace georeg::trajectory
