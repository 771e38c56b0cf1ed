#pragma once
// Loosely coupled 3-D error-state Kalman filter: strapdown INS (trajectory/ins/strapdown.hpp) corrected
// by GNSS positions (antenna lever arm and latency as states), GNSS velocities, odometer speed
// (scale error as a state), non-holonomic constraints in a vehicle frame whose mounting in the IMU
// frame is estimated, and zero-velocity updates; every update tested (trajectory/estimation/kalman_update.hpp:
// global test, w-test with data snooping, MDB; a failed global test that no single observation
// explains inflates the process noise of that step: the system-model test). The forward pass keeps
// what the Rauch-Tung-Striebel smoother (trajectory/ins/ins_smoother.hpp) needs.
//
// Error-state dynamics (Groves 2013, eq. 14.48-14.50 in an Earth-fixed frame; state order in
// trajectory/ins/ins_state.hpp):
//   dp' = dv
//   dv' = G dp - 2[w_ie x] dv - [(C f) x] phi - C dba - C n_a
//   phi' = -[w_ie x] phi - C dbg - C n_g
//   dbg' = n_bg, dba' = n_ba (random walks), calibration states: slow random walks
// with G the gravity gradient (2 g / r vertically, -g / r horizontally), discretised over each
// covariance step as Phi = I + F dt + (F dt)^2 / 2, Q = diag(noise densities^2) dt.
// Time: all streams on one time scale (the IMU's); GNSS stamps may lag, which tau absorbs.

#include "trajectory/geodesy/earth_model.hpp"
#include "trajectory/ins/ins_state.hpp"
#include "trajectory/estimation/kalman_update.hpp"
#include "trajectory/ins/strapdown.hpp"
#include "trajectory/estimation/variance_components.hpp"

#include <functional>
#include <string>
#include <vector>

namespace georeg::trajectory {

/// Inputs, every stream on the same clock, IMU in the body frame (x forward, y left, z up).
struct InsInputs {
  std::vector<ImuSample> imu;  ///< raw gyro [rad/s] and specific force [m/s^2]
  struct Position {
    double t_s;                ///< stamp of the fix
    Eigen::Vector3d p_t;       ///< antenna position in the tangent frame [m]
    Eigen::Vector3d sigma_m;   ///< 1-sigma east, north, up [m]
  };
  std::vector<Position> gnss;
  struct Velocity {
    double t_s;
    Eigen::Vector2d v_en;      ///< east, north velocity [m/s] (from speed and course)
    double sigma_mps;          ///< 1-sigma per component
  };
  std::vector<Velocity> gnss_velocity;
  struct Speed {
    double t_s;
    double speed_mps;          ///< forward speed measured by the odometer (>= 0 or signed)
  };
  std::vector<Speed> odometer;
};

struct InsOptions {
  // IMU noise densities (continuous white noise) and bias random walks.
  double gyro_noise_rad_per_sqrt_s = 1e-3;        ///< angle random walk [rad/s/sqrt(Hz)]
  double accel_noise_mps2_per_sqrt_hz = 0.05;     ///< velocity random walk [m/s^2/sqrt(Hz)]
  double gyro_bias_walk = 1e-5;                   ///< [rad/s/sqrt(s)]
  double accel_bias_walk = 1e-3;                  ///< [m/s^2/sqrt(s)]
  double calibration_walk = 0.0;                  ///< random walk of k, l, tau, m [unit/sqrt(s)]

  // Initial uncertainty (1-sigma). Zero keeps a state fixed at its initial value.
  double initial_position_sigma_m = 0.0;          ///< 0: from the first fix's own sigma
  double initial_velocity_sigma_mps = 0.5;
  double initial_roll_pitch_sigma_rad = 0.035;
  double initial_heading_sigma_rad = 0.1;
  double initial_gyro_bias_sigma = 0.01;          ///< [rad/s]
  double initial_accel_bias_sigma = 0.3;          ///< [m/s^2]
  double initial_odometer_scale_sigma = 0.02;
  double initial_lever_arm_sigma_m = 1.0;
  double initial_gnss_latency_sigma_s = 0.2;
  double initial_mount_sigma_rad = 0.09;

  // Initial values of the calibration states.
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
  double odometer_scale_error = 0.0;
  Eigen::Vector3d gnss_lever_arm_m = Eigen::Vector3d::Zero();
  double gnss_latency_s = 0.0;
  double gnss_velocity_latency_s = 0.0;           ///< fixed, not estimated
  Eigen::Vector2d mount_pitch_yaw_rad = Eigen::Vector2d::Zero();
  Eigen::Vector3d odometer_lever_arm_m = Eigen::Vector3d::Zero();  ///< body origin -> wheel contact

  // Measurement noise.
  double odometer_sigma_mps = 0.05;
  double nhc_sigma_mps = 0.1;                     ///< lateral and vertical speed of the vehicle
  double zupt_sigma_mps = 0.01;
  double zupt_speed_threshold_mps = 0.01;         ///< odometer speed at or below: stationary
  bool use_odometer = true;
  bool use_nhc = true;
  bool use_zupt = true;
  double odometer_interval_s = 0.1;               ///< odometer samples averaged over this window

  double max_covariance_step_s = 0.1;             ///< covariance propagated at least this often
  double alignment_window_s = 1.0;                ///< levelling window at the start
  double alignment_min_speed_mps = 2.0;           ///< heading from GNSS course above this speed
  TestLevels tests;
  double system_noise_inflation = 10.0;           ///< Q factor after a failed system-model test
  VarianceComponentOptions variance_components;   ///< per-sensor variance factors over windows
  /// Optional outage: GNSS (positions and velocities) between these times is ignored.
  double gnss_outage_start_s = 0.0, gnss_outage_end_s = 0.0;

  /// Throws std::invalid_argument naming the option.
  void validate() const;
};

/// One update and its tests.
struct InsUpdateRecord {
  enum class Sensor { GnssPosition, GnssVelocity, Odometer, Zupt };
  double t_s = 0.0;
  Sensor sensor = Sensor::GnssPosition;
  std::size_t input_index = 0;           ///< index in the input stream (first sample of a window)
  UpdateTest test;
  bool system_noise_inflated = false;    ///< the system-model test failed at this update
};
const char* to_string(InsUpdateRecord::Sensor sensor);

/// One covariance epoch of the forward pass: the corrected nominal state, its covariance, and the
/// transition from the previous epoch (for the smoother).
struct InsEpoch {
  ins::Nominal nominal;
  ins::StateMatrix P;          ///< after the updates of this epoch
  ins::StateMatrix Phi;        ///< from the previous epoch to this one (identity at the first)
  double dt_s = 0.0;           ///< covariance step from the previous epoch
  double noise_factor = 1.0;   ///< Q scale used (system_noise_inflation after a failed test)
  ins::StateVector correction = ins::StateVector::Zero();  ///< sum of the updates' corrections here
  bool smoothed = false;
};

struct InsSolution {
  TangentFrame frame;
  std::vector<InsEpoch> epochs;
  std::vector<InsUpdateRecord> updates;
  std::size_t imu_samples_used = 0, imu_samples_dropped = 0;  ///< dropped: time not increasing
  std::size_t imu_gaps = 0;                 ///< steps longer than 5 nominal intervals, bridged
  std::size_t gnss_dropped = 0, gnss_velocity_dropped = 0, odometer_dropped = 0;  ///< time not increasing
  double alignment_time_s = 0.0;
  bool static_alignment = false;
  std::vector<VarianceComponentWindow> variance_components;  ///< empty unless enabled
  explicit InsSolution(const TangentFrame& f) : frame(f) {}
};

/// Progress callback: fraction of the IMU stream processed (0..1). The library never prints.
using Progress = std::function<void(double)>;

/// Runs the forward filter. `frame` defines t (usually at the first fix). Throws
/// std::invalid_argument when streams are empty, do not overlap, or the alignment cannot be done.
InsSolution run_ins_filter(const InsInputs& inputs, const InsOptions& options, const TangentFrame& frame,
                           const Progress& progress = {});

/// Process noise of one covariance step (shared by filter and smoother).
ins::StateMatrix ins_process_noise(const InsOptions& options, double dt_s);

}  // namespace georeg::trajectory
