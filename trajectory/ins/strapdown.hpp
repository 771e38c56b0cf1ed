#pragma once
// Strapdown inertial navigation in the Earth-fixed tangent frame t (trajectory/geodesy/earth_model.hpp):
// the nominal state and one integration step from two IMU samples.
//
// Integration (second order, rates sampled at both ends of the step; Groves 2013 sec. 5.3 and 5.5):
//   attitude  C+ = exp(-[omega_ie x] dt) C exp([w_mean x] dt),   w_mean = (w0 + w1) / 2
//   velocity  v+ = v + (1/2 (C f0 + C+ f1) - 2 omega_ie x v_mid + g(r_mid)) dt
//   position  r+ = r + (v + v+) / 2 dt
// with w and f already corrected for the estimated biases. Coning and sculling need increments,
// which rate-output IMUs (comma2k19, the simulator) do not give; at 100-200 Hz and vehicle
// dynamics the omitted terms stay far below MEMS noise.

#include "trajectory/geodesy/earth_model.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace georeg::trajectory {

/// Position, velocity and attitude of the body (IMU) frame in the tangent frame t.
struct NavState {
  double t_s = 0.0;
  Eigen::Vector3d p_t = Eigen::Vector3d::Zero();  ///< position of the body origin [m]
  Eigen::Vector3d v_t = Eigen::Vector3d::Zero();  ///< velocity w.r.t. the Earth, t axes [m/s]
  Eigen::Quaterniond q_t_body = Eigen::Quaterniond::Identity();  ///< v_t = q * v_body
};

/// One corrected IMU sample: angular rate omega_ib^b [rad/s] and specific force f^b [m/s^2].
struct ImuSample {
  double t_s = 0.0;
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
};

/// Advances `state` from s0.t_s to s1.t_s (state.t_s must equal s0.t_s).
void strapdown_step(NavState& state, const ImuSample& s0, const ImuSample& s1, const TangentFrame& frame);

/// Linear interpolation of two samples at time t (s0.t_s <= t <= s1.t_s).
ImuSample interpolate_sample(const ImuSample& s0, const ImuSample& s1, double t_s);

}  // namespace georeg::trajectory
