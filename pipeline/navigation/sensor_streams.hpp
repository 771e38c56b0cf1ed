#pragma once
// Sensor CSV streams as the pipeline needs them, read through their YAML column maps
// (io/sensor_csv.hpp): a scalar stream by name, GNSS fixes from the scalars lat, lon, height
// (and speed, course when mapped), and the IMU as body-frame samples.

#include "pipeline/navigation/sensor_calibration.hpp"
#include "trajectory/ins/strapdown.hpp"
#include "trajectory/time/time_series.hpp"

#include <string>
#include <string_view>
#include <vector>

namespace georeg::pipeline {

/// The stream `name` of `csv` under the column map `map_path`. Throws io::InputError naming the
/// map when it declares no such stream.
trajectory::ScalarSeries read_scalar_stream(const std::string& csv, const std::string& map_path, const std::string& name);

/// GNSS fixes: the map must declare the scalars lat, lon, height (degrees / metres); speed and
/// course are read when declared (else NaN). Rows with a NaN position are an error naming the file.
GnssStream read_gnss_stream(const std::string& csv, const std::string& map_path, bool need_speed_course);

/// Axes of an IMU file: georeg's body frame is forward-left-up; forward-right-down files (comma2k19,
/// many automotive IMUs) are turned into it at this edge (y and z negated).
enum class ImuAxes { Flu, Frd };
const char* to_string(ImuAxes axes);  ///< "flu", "frd"
ImuAxes parse_imu_axes(std::string_view name);

/// IMU samples (the map's gyro x/y/z and accel x/y/z) in the body frame FLU.
std::vector<trajectory::ImuSample> read_imu_stream(const std::string& csv, const std::string& map_path, ImuAxes axes);

}  // namespace georeg::pipeline
