#pragma once
// The sensor simulator: a simulated drive = a reference path
// (pipeline/simulation/simulate_path.hpp) plus IMU, odometer and GNSS readings with the sensors' error
// models (pipeline/simulation/simulate_sensors.hpp), seeded, with the exact truth alongside; and its file
// form, which the CLI reads back with column maps (examples/sim_imu.yaml, sim_odometer.yaml,
// sim_gnss.yaml; io/sensor_csv.hpp).
//
// Conventions the 3-D INS filter relies on: tangent frame t = Earth-fixed ENU at `path.origin`
// (trajectory/geodesy/earth_model.hpp), body FLU, attitude q_t_body (Hamilton, v_t = R(q) v_body), IMU
// readings are rates at the sample time (omega_ib^b, f^b), times are Relative seconds from the
// start of the drive, all series share that clock.

#include "pipeline/simulation/simulate_path.hpp"
#include "pipeline/simulation/simulate_sensors.hpp"
#include "trajectory/time/time_series.hpp"

#include <cstdint>
#include <string>

namespace georeg::simulation {

struct SimulationOptions {
  PathOptions path;
  ImuOptions imu;
  OdometerOptions odometer;
  GnssOptions gnss;
  std::uint64_t seed = 1;  ///< sensor noise (path.seed drives the urban grid's turns)

  /// Validates every part; std::invalid_argument names the field ("GnssOptions.sigma_h_m = -1: ...").
  void validate() const;
};

/// The exact trajectory at the IMU sample times.
struct DriveTruth {
  trajectory::Vector3Series position_t;   ///< body origin in t [m]
  trajectory::Vector3Series velocity_t;   ///< w.r.t. the Earth, in t [m/s]
  trajectory::AttitudeSeries q_t_body;    ///< attitude, v_t = R(q) v_body
  trajectory::ScalarSeries distance_m;    ///< distance driven [m]
};

/// Everything of one simulated run. The tangent frame is trajectory::TangentFrame(options.path.origin).
struct SimulatedDrive {
  SimulationOptions options;
  DriveTruth truth;
  ImuSimulation imu;            ///< readings + realised IMU errors (biases over time, M matrices)
  OdometerSimulation odometer;  ///< readings + scale error, lever arm
  GnssSimulation gnss;          ///< fixes + errors, outlier indices, lever arm
};

/// Simulates a drive; throws std::invalid_argument for bad options (naming the field).
SimulatedDrive simulate_drive(const SimulationOptions& options);

/// Writes `dir`/imu.csv, odometer.csv, gnss.csv, truth.csv and truth_constants.yaml (each through
/// io::AtomicFile: complete or absent), creating `dir` if needed. Full double precision (shortest
/// round-trip text). Columns:
///   imu.csv       t_s, gyro_x_radps, gyro_y_radps, gyro_z_radps, accel_x_mps2, accel_y_mps2, accel_z_mps2
///   odometer.csv  t_s, speed_mps
///   gnss.csv      t_s, lat_deg, lon_deg, height_m, east_m, north_m, up_m, sigma_h_m, sigma_v_m
///   truth.csv     t_s, east_m, north_m, up_m, vel_east_mps, vel_north_mps, vel_up_mps,
///                 q_w, q_x, q_y, q_z, lat_deg, lon_deg, height_m, roll_rad, pitch_rad, heading_rad,
///                 distance_m, gyro_bias_{x,y,z}_radps, accel_bias_{x,y,z}_mps2
/// east/north/up are t-frame coordinates; roll/pitch/heading are local-level (ENU at the point,
/// heading = azimuth clockwise from north). truth_constants.yaml holds the origin, IMU scale /
/// misalignment matrices, odometer scale error and lever arm, GNSS lever arm, latency, sigmas,
/// outages and outlier indices (0-based into gnss.csv data rows) with their offsets.
/// Throws io::InputError naming the file that cannot be written.
void write_simulated_drive(const std::string& dir, const SimulatedDrive& drive);

}  // namespace georeg::simulation
