#pragma once
// `georeg sensors calibrate`: odometer scale, gyro z offset and GNSS latencies estimated from the
// sensors alone (never from a reference), each with its standard deviation.
//   - odometer_scale: GNSS path / odometer distance over >= 100 m baselines (baseline_calibration);
//   - gyro_z_offset_rad_per_s: (integrated yaw rate - GNSS course change) / time, 10 s baselines;
//   - gnss_speed_latency_s: the receiver's Doppler speed against the odometer speed (latency.hpp);
//   - gnss_position_latency_s: speed from central differences of GNSS positions (symmetric, so it
//     adds no delay of its own) against the odometer speed.
// Receivers filter Doppler speed and positions differently, so the two latencies differ (comma2k19:
// ~0.17 s vs ~0.08 s); a georeferencing filter applies the position latency to positions.
// Time scale: whatever the three streams share (comma2k19: the logger's boot clock).

#include "trajectory/time/time_series.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace georeg::pipeline {

/// One GNSS stream: positions as geodetic degrees + ellipsoidal height, Doppler speed [m/s] and
/// course [deg from north], at `t_s`.
struct GnssStream {
  std::vector<double> t_s, lat_deg, lon_deg, h_m, speed_mps, course_deg;
};

struct SensorCalibration {
  double odometer_scale = 1.0, odometer_scale_sigma = 0.0;
  double gyro_z_offset_rad_per_s = 0.0, gyro_z_offset_rad_per_s_sigma = 0.0;
  double gnss_speed_latency_s = 0.0, gnss_speed_latency_s_sigma = 0.0;
  double gnss_position_latency_s = 0.0, gnss_position_latency_s_sigma = 0.0;
  std::size_t odometer_baselines = 0, gyro_baselines = 0;
  /// Which estimates succeeded; a failed one keeps its neutral value (scale 1, offset and
  /// latencies 0, sigma 0) and says why in `warnings`.
  bool odometer_scale_estimated = false, gyro_offset_estimated = false, latency_estimated = false;
  std::vector<std::string> warnings;
  bool complete() const { return odometer_scale_estimated && gyro_offset_estimated && latency_estimated; }
};

/// Each estimate on the clean spans of the streams: the GNSS speeds from positions leave out
/// windows across an outage (a step over 3 median fix intervals) or a displaced fix (a step that
/// disagrees with the Doppler speeds by more than 3 m), and no interpolation bridges a gap over
/// 1 s. An estimate that still fails is reported in `warnings`, never thrown.
SensorCalibration calibrate_sensors(const GnssStream& gnss, const trajectory::ScalarSeries& yaw_rate_radps,
                                    const trajectory::ScalarSeries& odometer_speed_mps);

/// comma2k19 stream folders (each with `t` and `value` .npy arrays; see the data README):
/// live_gnss_ublox (lat, lon, speed, utc_ms, altitude, bearing) and a scalar column of any other.
GnssStream read_comma2k19_gnss(const std::string& dir);
trajectory::ScalarSeries read_comma2k19_scalar(const std::string& dir, std::size_t column, const std::string& name);

/// calib.yaml: each value with a `_sigma` twin key, units in the key names.
void write_calibration_yaml(const std::string& path, const SensorCalibration& c);

/// `georeg sensors calibrate` as one call: where the three streams are and how to read them.
struct SensorCalibrationJob {
  std::string gnss, imu, odo;  ///< comma2k19: stream folders; csv: CSV files
  std::string out;             ///< calib.yaml to write; empty: none
  std::string format = "comma2k19";  ///< "comma2k19" (stream folders) or "csv" (files + column maps)
  std::string gnss_map, imu_map, odo_map;  ///< csv: column maps (examples/comma2k19_*.yaml)
  std::string gyro_stream = "gyro_z", odo_stream = "odo_speed";  ///< csv: stream names in the maps
  /// comma2k19: value columns of the yaw rate [rad/s, positive clockwise from above] and the speed
  /// [m/s]. The device frame is forward-right-down, so the yaw rate is the down axis.
  std::size_t gyro_column = 2;
  std::size_t odo_column = 0;

  /// Throws std::invalid_argument for an unknown format ("--format: ...") or, for csv, a missing map.
  void validate() const;
};

/// Reads the job's streams (GNSS with speed and course), calibrates them (calibrate_sensors) and
/// writes `out` when set. Throws std::invalid_argument (bad job, too little data) or io::InputError
/// naming an unreadable file, before anything is written.
SensorCalibration calibrate_sensors_from_files(const SensorCalibrationJob& job);

}  // namespace georeg::pipeline
