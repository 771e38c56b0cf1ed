#pragma once
// The error state of the 3-D INS/GNSS/odometer filter (trajectory/ins/ins_filter.hpp) and the nominal
// quantities it corrects. 22 states, in this order:
//   dp (3)  position error, tangent frame t [m]
//   dv (3)  velocity error, t [m/s]
//   phi (3) attitude error, t axes: C_t_body = (I + [phi x]) C^_t_body   [rad]
//   bg (3)  gyro bias, body [rad/s]            (omega = gyro_measured - bg)
//   ba (3)  accelerometer bias, body [m/s^2]   (f = accel_measured - ba)
//   k (1)   odometer scale error: true speed = (1 + k) * measured speed
//   l (3)   GNSS antenna lever arm, body [m] (reference point -> antenna phase centre)
//   tau (1) GNSS position latency [s]: a fix stamped t is the antenna position at t - tau
//   m (2)   mounting pitch and yaw of the vehicle frame in the body frame [rad]: velocity in the
//           vehicle frame is C_vb v_body, C_vb = exp(-[(0, m_pitch, m_yaw) x]); the vehicle frame
//           is the one whose x axis the odometer measures along and in which the non-holonomic
//           constraints (no lateral, no vertical speed) hold.
// A state is kept fixed (not estimated) by giving it zero initial sigma and zero process noise;
// the filter and the smoother then carry it as a known constant.

#include "trajectory/ins/strapdown.hpp"

#include <Eigen/Core>

namespace georeg::trajectory::ins {

inline constexpr int kPos = 0, kVel = 3, kAtt = 6, kGyroBias = 9, kAccelBias = 12, kOdoScale = 15,
                     kLeverArm = 16, kGnssLatency = 19, kMount = 20, kNumStates = 22;

using StateVector = Eigen::Matrix<double, kNumStates, 1>;
using StateMatrix = Eigen::Matrix<double, kNumStates, kNumStates>;

/// The nominal (total) estimate the error state corrects.
struct Nominal {
  NavState nav;
  Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
  double odometer_scale_error = 0.0;
  Eigen::Vector3d gnss_lever_arm = Eigen::Vector3d::Zero();
  double gnss_latency_s = 0.0;
  Eigen::Vector2d mount_pitch_yaw = Eigen::Vector2d::Zero();

  /// C_vb: body -> vehicle frame.
  Eigen::Matrix3d R_vehicle_body() const;
  /// Adds an error-state correction (the reset of the error-state filter).
  void correct(const StateVector& dx);
};

}  // namespace georeg::trajectory::ins
