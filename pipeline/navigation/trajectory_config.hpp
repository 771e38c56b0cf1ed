#pragma once
// `georeg trajectory --config traj.yaml`: the YAML that names the sensor streams, their column
// maps, units, lever arms, noise and test levels, turned into the filter's inputs and options.
// YAML is read only here (docs/design.md: YAML at the edge, plain structs inside).
//
// Layout (every key is checked; an unknown key, a missing required key or a bad value is an
// io::InputError naming the file and the key path, e.g. "gnss.lever_arm_m"):
//   model: ins                         # ins (3-D filter) | planar-straight | planar-circle |
//                                      # planar-kinematic (pipeline/navigation/planar_run.hpp)
//   data_root: ${GEOREG_DATA}          # base of relative stream paths (env vars expanded);
//                                      # default: the YAML's own folder
//   time_scale: device_boot            # relative | unix | gps_week_seconds | device_boot
//   imu:
//     file: trajectory/comma2k19_example1/csv/imu.csv
//     columns: comma2k19_imu.yaml      # column map (io/sensor_csv.hpp), relative to this YAML
//     axes: frd                        # flu | frd
//     gyro_noise_rad_per_sqrt_s: 1.0e-3     gyro_bias_walk_rad_per_s_sqrt_s: 1.0e-5
//     accel_noise_mps2_per_sqrt_hz: 0.05    accel_bias_walk_mps2_sqrt_s: 1.0e-3
//     gyro_bias_sigma_rad_per_s: 0.01       accel_bias_sigma_mps2: 0.3
//   odometer:                          # optional
//     file: ..., columns: ..., stream: odo_speed
//     sigma_mps: 0.05, scale_sigma: 0.02, interval_s: 0.1
//     nhc_sigma_mps: 0.1, mount_sigma_rad: 0.09, zupt_sigma_mps: 0.01
//   gnss:
//     file: ..., columns: comma2k19_gnss.yaml   # scalars lat, lon, height
//     sigma_m: [1.0, 1.0, 2.0]         # east, north, up
//     lever_arm_m: [0.0, 0.0, 0.0]     # required: body origin -> antenna, body axes
//     lever_arm_sigma_m: 0.5           # 0 keeps it fixed
//     latency_s: auto                  # a number, or auto: from the sensors (calibrate_sensors)
//     latency_sigma_s: 0.05            # ignored for auto (the calibration's own sigma)
//     outage_s: [20, 40]               # optional: GNSS ignored in this window, seconds after the
//                                      # first IMU sample (outage studies)
//   tests: {alpha_global: 0.01, alpha_local: 0.001, power: 0.8, snooping: true,
//           system_noise_inflation: 10,
//           variance_components: {window_s: 60, adapt: false,   # optional: VCE per sensor group
//                                 min_redundancy: 5, alpha: 0.01, max_factor: 100}}
// `--set key.path=value` overrides any key before it is interpreted (the value is parsed as YAML,
// so `--set gnss.sigma_m=[2,2,4]` works).

#include "pipeline/navigation/sensor_calibration.hpp"
#include "trajectory/geodesy/earth_model.hpp"
#include "trajectory/ins/ins_filter.hpp"
#include "trajectory/time/time_series.hpp"

#include <optional>
#include <string>
#include <vector>

namespace georeg::pipeline {

struct TrajectoryConfig {
  std::string path;                 ///< the YAML file
  std::string model = "ins";
  trajectory::TimeScale time_scale = trajectory::TimeScale::Relative;
  trajectory::InsInputs inputs;
  trajectory::InsOptions options;
  trajectory::Geodetic origin;      ///< tangent-frame origin: the first GNSS fix
  std::string latency_source;       ///< "config", "sensors (calibrate_sensors)" or "prior (auto failed)"
  /// What an automatic estimate could not do, and what was used instead; never fatal.
  std::vector<std::string> warnings;
  /// With `latency_s: auto`: the whole sensor calibration (odometer scale, gyro offset, latencies),
  /// which the planar models use as fixed corrections.
  std::optional<SensorCalibration> calibration;
  std::size_t gnss_fixes = 0, imu_samples = 0, odometer_samples = 0;
};

/// Reads `yaml_path`, applies `overrides` ("key.path=value"), reads every stream it names.
TrajectoryConfig load_trajectory_config(const std::string& yaml_path, const std::vector<std::string>& overrides = {});

}  // namespace georeg::pipeline
