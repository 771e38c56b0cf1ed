#include "trajectory/time/time_series.hpp"

#include "core/enum_names.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace georeg::trajectory {

namespace {
constexpr EnumName<TimeScale> kTimeScaleNames[] = {
    {TimeScale::Relative, "relative"},
    {TimeScale::Unix, "unix"},
    {TimeScale::GpsWeekSeconds, "gps_week_seconds"},
    {TimeScale::DeviceBoot, "device_boot"},
};
}  // namespace

const char* to_string(TimeScale value) { return enum_name(kTimeScaleNames, value); }
TimeScale parse_time_scale(std::string_view name) { return parse_enum(kTimeScaleNames, name, "time scale"); }

namespace detail {

void throw_bad_value(const std::string& name, std::size_t index, const std::string& problem) {
  throw std::invalid_argument("stream '" + name + "': record " + std::to_string(index) + ": " +
                              problem);
}

void validate_times(const std::string& name, const std::vector<double>& t_s,
                    std::size_t num_values) {
  if (t_s.size() != num_values)
    throw std::invalid_argument("stream '" + name + "': " + std::to_string(t_s.size()) +
                                " times but " + std::to_string(num_values) +
                                " values; expected one value per time");
  for (std::size_t i = 0; i < t_s.size(); ++i)
    if (!std::isfinite(t_s[i])) throw_bad_value(name, i, "time is not finite");
}

}  // namespace detail

void validate_values(const AttitudeSeries& series) {
  detail::validate_times(series.name, series.t_s, series.values.size());
  for (std::size_t i = 0; i < series.values.size(); ++i) {
    const Eigen::Quaterniond& q = series.values[i];
    if (!q.coeffs().allFinite()) detail::throw_bad_value(series.name, i, "quaternion is not finite");
    // 1e-6: files print quaternions to ~7 digits; a larger defect is a wrong column, not rounding.
    if (std::abs(q.norm() - 1.0) > 1e-6) {
      std::ostringstream msg;
      msg << "quaternion norm " << q.norm() << ", expected a unit quaternion";
      detail::throw_bad_value(series.name, i, msg.str());
    }
  }
}

ScalarSeries make_scalar_series(std::string name, TimeScale scale, std::vector<double> t_s,
                                const std::vector<double>& values) {
  ScalarSeries s;
  s.name = std::move(name);
  s.time_scale = scale;
  s.t_s = std::move(t_s);
  s.values.reserve(values.size());
  for (double v : values) s.values.push_back(Eigen::Matrix<double, 1, 1>(v));
  detail::validate_times(s.name, s.t_s, s.values.size());
  return s;
}

}  // namespace georeg::trajectory
