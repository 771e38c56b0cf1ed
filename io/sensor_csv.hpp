#pragma once
// IMU and odometer CSV ingest through a declared column map. A CSV log names its
// columns in a header row; the map (a small YAML file, read only here at the edge) says which column
// holds which quantity and in which unit, so every stream comes out in SI: seconds, rad/s, m/s^2, m/s.
//
// YAML layout (every quantity is {column: NAME, unit: UNIT}; unknown keys are errors, not ignored,
// so a typo cannot silently drop a stream):
//   time:     {column: t_boot_s, unit: s, scale: t_boot}        # unit s | ms | us | ns
//   gyro:                                                       # x/y/z, or yaw_rate alone
//     x: {column: gyro_fwd_radps, unit: rad/s}                  # rad/s | deg/s | deg/h
//     increments: false                                         # true: units rad | deg per sample
//   accel:
//     x: {column: acc_fwd_mps2, unit: m/s^2}                    # m/s^2 | g (g = 9.80665 m/s^2)
//   odometer:
//     speed: {column: speed_mps, unit: m/s}                     # m/s | km/h
//     # or pulses: {column: ticks, pulses_per_m: 1000.0}        # pulses counted per sample interval
//   scalars:                                                    # any other named column
//     wheel_fl: {column: wheel_fl_mps, unit: m/s}               # unit from kScalarUnits (sensor_csv.cpp)

#include <cstddef>
#include <string>
#include <vector>

namespace georeg::io {

/// One mapped column: its header name and the unit label it is written in ("" = not mapped).
struct SensorColumn {
  std::string column;
  std::string unit;
  bool mapped() const { return !column.empty(); }
};

/// The declared column map of a sensor CSV. Plain struct; YAML maps 1:1 onto it.
struct SensorCsvMap {
  SensorColumn time;           ///< unit s | ms | us | ns
  std::string time_scale;      ///< label of the time scale ("t_boot", "gps_tow", "unix"), carried through
  SensorColumn gyro[3];        ///< x, y, z; unit rad/s | deg/s | deg/h (rad | deg with gyro_increments)
  SensorColumn yaw_rate;       ///< a single z-rate column instead of gyro[]; same units
  bool gyro_increments = false;  ///< values are angle increments per sample, not rates
  SensorColumn accel[3];       ///< x, y, z; unit m/s^2 | g
  SensorColumn odo_speed;      ///< unit m/s | km/h
  std::string odo_pulses_column;  ///< pulse count per sample interval (alternative to odo_speed)
  double pulses_per_m = 0.0;      ///< pulses per metre, > 0 when odo_pulses_column is set
  struct Scalar {
    std::string name;  ///< stream name in the result
    SensorColumn col;  ///< unit from the scalar table (m, m/s, km/h, rad, deg, deg/s, g, uT, 1, ...)
  };
  std::vector<Scalar> scalars;

  /// Throws std::invalid_argument naming the bad field ("gyro.x.unit: unknown unit 'deg/min'").
  void validate() const;
};

/// Reads a column map from YAML. Throws InputError naming the file, the line and the key for a
/// YAML syntax error, an unknown key, a missing column or unit and an unknown unit.
SensorCsvMap load_sensor_csv_map(const std::string& yaml_path);

/// One SI stream: sample times (seconds, on the map's time scale) and values.
struct SensorStream {
  std::string name;          ///< gyro_x, gyro_y, gyro_z, accel_x/y/z, odo_speed, or the scalar's name
  std::string unit;          ///< SI unit of `value` ("rad/s", "m/s^2", "m/s", ...)
  std::vector<double> t_s;
  std::vector<double> value;
  std::size_t nan_dropped = 0;  ///< NaN samples of this stream, dropped (not fatal)
};

struct SensorCsvData {
  std::string time_scale;
  std::size_t rows = 0;          ///< data rows read
  std::size_t nan_dropped = 0;   ///< NaN samples over all streams
  std::vector<SensorStream> streams;
  /// The stream with this name, nullptr if the map did not declare it.
  const SensorStream* find(const std::string& name) const;
};

/// Reads a sensor CSV under `map` (validated first). Increments (gyro angles, odometer pulses) are
/// turned into rates by dividing by the time step to the previous row, so the first row of an
/// increment stream has no rate and is dropped. Throws InputError naming the file (and line and
/// column) for: an empty file, binary bytes ("not a text CSV"), a mapped column missing from the
/// header, a bad number, a short line (a truncated last line included), a header without data, and
/// time not strictly increasing. A NaN value is dropped from its stream and counted; a NaN time is
/// an error, since no stream could place that row.
SensorCsvData read_sensor_csv(const std::string& csv_path, const SensorCsvMap& map);

}  // namespace georeg::io
