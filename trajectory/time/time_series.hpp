#pragma once
// A stream of timestamped samples from one sensor, on its own clock. docs/design.md: each sensor
// stream keeps its own timestamps and synchronisation is explicit (trajectory/time/interpolation.hpp),
// so a series never resamples or reorders itself; it only carries what was recorded.
//
// Time: double seconds on the stated `time_scale`. A double keeps 0.24 us resolution at UNIX
// epoch values (~1.7e9 s) and 0.06 ns at GPS seconds of week, both far below any sensor's
// timing accuracy, so no offset/epoch split is needed.
//
// The design is deliberately plain data (struct of two vectors): times and values sit in
// contiguous arrays for binary search and tight loops, and the values are fixed-size Eigen vectors
// (TimeSeries<3> for a position, TimeSeries<1> for a speed), Eigen::Dynamic for a width known only
// at run time, or unit quaternions for attitude. One template (`Series`) carries all of them so
// checks, interpolation and alignment are written once.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace georeg::trajectory {

/// The clock a stream's times are counted on. Streams on different scales must be converted
/// (io does that at the edge) before they are synchronised.
enum class TimeScale {
  Relative,        ///< seconds from an arbitrary, stated start (simulation, unknown origin)
  Unix,            ///< seconds since 1970-01-01 00:00:00 UTC (leap seconds not counted)
  GpsWeekSeconds,  ///< GPS seconds of week (GPS time, no leap seconds); the week is stated elsewhere
  DeviceBoot,      ///< a logger's monotonic clock, seconds since its boot (comma2k19 `t_boot_s`)
};

/// "relative", "unix", "gps_week_seconds", "device_boot": the names used in messages and files.
const char* to_string(TimeScale scale);
TimeScale parse_time_scale(std::string_view name);  ///< throws std::invalid_argument naming the choices

/// Samples of one stream: t_s[i] is the time of values[i]. Times are expected strictly increasing
/// (check with check_times / require_monotonic in trajectory/time/time_checks.hpp; interpolation
/// requires it and says which record breaks it).
template <class Value>
struct Series {
  using value_type = Value;

  std::string name;                          ///< stream name used in every message ("can_speed")
  TimeScale time_scale = TimeScale::Relative;
  std::vector<double> t_s;                   ///< sample times [s] on time_scale
  std::vector<Value> values;                 ///< one value per time; units as the stream states

  std::size_t size() const { return t_s.size(); }
  bool empty() const { return t_s.empty(); }
  void reserve(std::size_t n) {
    t_s.reserve(n);
    values.reserve(n);
  }
  void push_back(double t, const Value& v) {
    t_s.push_back(t);
    values.push_back(v);
  }
  /// First and last time [s]; the series must not be empty.
  double start_s() const { return t_s.front(); }
  double end_s() const { return t_s.back(); }
};

/// Vector stream of fixed size N (or Eigen::Dynamic, each value sized alike).
template <int N>
using TimeSeries = Series<Eigen::Matrix<double, N, 1>>;
using ScalarSeries = TimeSeries<1>;   ///< e.g. speed [m/s], yaw rate [rad/s]
using Vector3Series = TimeSeries<3>;  ///< e.g. position [m], angular rate [rad/s]
using DynamicSeries = TimeSeries<Eigen::Dynamic>;
/// Attitude stream: unit quaternions (Hamilton), each q_<to>_<from> as the stream states.
using AttitudeSeries = Series<Eigen::Quaterniond>;

/// Checks that times and values pair up (same count), that every time is finite and every value
/// finite (a quaternion also of unit norm within 1e-6) and, for a dynamic series, that all values
/// have one size. Throws std::invalid_argument naming the stream and the first bad record. Does not
/// check time order: that is check_times / require_monotonic.
template <int N>
void validate_values(const TimeSeries<N>& series);
void validate_values(const AttitudeSeries& series);

namespace detail {
/// Count match and finite times; throws std::invalid_argument naming `name` and the record.
void validate_times(const std::string& name, const std::vector<double>& t_s,
                    std::size_t num_values);
[[noreturn]] void throw_bad_value(const std::string& name, std::size_t index,
                                  const std::string& problem);
}  // namespace detail

template <int N>
void validate_values(const TimeSeries<N>& series) {
  detail::validate_times(series.name, series.t_s, series.values.size());
  const Eigen::Index dim = series.values.empty() ? 0 : series.values.front().size();
  for (std::size_t i = 0; i < series.values.size(); ++i) {
    const auto& v = series.values[i];
    if (v.size() != dim)
      detail::throw_bad_value(series.name, i, "value has " + std::to_string(v.size()) +
                                                  " components, expected " + std::to_string(dim));
    if (!v.allFinite()) detail::throw_bad_value(series.name, i, "value is not finite");
  }
}

/// A scalar stream from two columns (the common case of reading a file): t_s and values.
ScalarSeries make_scalar_series(std::string name, TimeScale scale, std::vector<double> t_s,
                                const std::vector<double>& values);

}  // namespace georeg::trajectory
