#include "pipeline/navigation/sensor_streams.hpp"

#include "core/constants.hpp"
#include "core/enum_names.hpp"
#include "io/error.hpp"
#include "io/sensor_csv.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace georeg::pipeline {

trajectory::ScalarSeries read_scalar_stream(const std::string& csv, const std::string& map_path, const std::string& name) {
  const io::SensorCsvData data = io::read_sensor_csv(csv, io::load_sensor_csv_map(map_path));
  const io::SensorStream* s = data.find(name);
  if (!s) throw io::InputError(map_path, "", "maps no stream named '" + name + "' (needed for " + csv + ")");
  return trajectory::make_scalar_series(name, trajectory::TimeScale::DeviceBoot, s->t_s, s->value);
}

GnssStream read_gnss_stream(const std::string& csv, const std::string& map_path, bool need_speed_course) {
  const io::SensorCsvData data = io::read_sensor_csv(csv, io::load_sensor_csv_map(map_path));
  const char* names[] = {"lat", "lon", "height", "speed", "course"};
  const io::SensorStream* s[5];
  for (int k = 0; k < 5; ++k) {
    s[k] = data.find(names[k]);
    const bool required = k < 3 || need_speed_course;
    if (!s[k] && required)
      throw io::InputError(map_path, "", std::string("a GNSS map needs the scalar '") + names[k] + "' (lat, lon, height" +
                                             (need_speed_course ? ", speed, course)" : ")"));
    if (s[k] && s[k]->t_s.size() != s[0]->t_s.size())
      throw io::InputError(csv, "", std::string("column '") + names[k] + "' has NaN rows; fixes must be complete");
  }
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  GnssStream g;
  g.t_s = s[0]->t_s;
  for (std::size_t i = 0; i < g.t_s.size(); ++i) {
    g.lat_deg.push_back(s[0]->value[i] * kDegPerRad);
    g.lon_deg.push_back(s[1]->value[i] * kDegPerRad);
    g.h_m.push_back(s[2]->value[i]);
    g.speed_mps.push_back(s[3] ? s[3]->value[i] : kNaN);
    g.course_deg.push_back(s[4] ? s[4]->value[i] * kDegPerRad : kNaN);
  }
  return g;
}

namespace {
constexpr EnumName<ImuAxes> kImuAxesNames[] = {{ImuAxes::Flu, "flu"}, {ImuAxes::Frd, "frd"}};
}  // namespace

const char* to_string(ImuAxes axes) { return enum_name(kImuAxesNames, axes); }
ImuAxes parse_imu_axes(std::string_view name) { return parse_enum(kImuAxesNames, name, "imu axes"); }

std::vector<trajectory::ImuSample> read_imu_stream(const std::string& csv, const std::string& map_path, ImuAxes axes) {
  const io::SensorCsvData data = io::read_sensor_csv(csv, io::load_sensor_csv_map(map_path));
  const char* names[] = {"gyro_x", "gyro_y", "gyro_z", "accel_x", "accel_y", "accel_z"};
  const io::SensorStream* s[6];
  for (int k = 0; k < 6; ++k) {
    s[k] = data.find(names[k]);
    if (!s[k]) throw io::InputError(map_path, "", std::string("an IMU map needs gyro x/y/z and accel x/y/z; '") + names[k] + "' is missing");
    if (s[k]->t_s.size() != s[0]->t_s.size())
      throw io::InputError(csv, "", std::string("stream '") + names[k] + "' has NaN rows; IMU samples must be complete");
  }
  const double sign = axes == ImuAxes::Frd ? -1.0 : 1.0;
  std::vector<trajectory::ImuSample> imu;
  imu.reserve(s[0]->t_s.size());
  for (std::size_t i = 0; i < s[0]->t_s.size(); ++i)
    imu.push_back({s[0]->t_s[i], Eigen::Vector3d(s[0]->value[i], sign * s[1]->value[i], sign * s[2]->value[i]),
                   Eigen::Vector3d(s[3]->value[i], sign * s[4]->value[i], sign * s[5]->value[i])});
  return imu;
}

}  // namespace georeg::pipeline
