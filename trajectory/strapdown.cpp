#include "trajectory/strapdown.hpp"

#include "io/so3.hpp"

#include <algorithm>
#include <cmath>

namespace georeg::trajectory {

void strapdown_step(NavState& state, const ImuSample& s0, const ImuSample& s1, const TangentFrame& frame) {
  const double dt = s1.t_s - s0.t_s;
  const Eigen::Vector3d& w_ie = frame.omega_ie();
  const Eigen::Quaterniond q0 = state.q_t_body;
  const Eigen::Quaterniond q1 =
      (io::so3_exp(-w_ie * dt) * q0 * io::so3_exp(0.5 * (s0.gyro + s1.gyro) * dt)).normalized();
  const Eigen::Vector3d f_t = 0.5 * (q0 * s0.accel + q1 * s1.accel);
  // Coriolis and gravity at mid-step: one predictor pass with the old velocity is enough.
  const Eigen::Vector3d g = frame.gravity(state.p_t + 0.5 * dt * state.v_t);
  const Eigen::Vector3d v_pred = state.v_t + (f_t + g - 2.0 * w_ie.cross(state.v_t)) * dt;
  const Eigen::Vector3d v_mid = 0.5 * (state.v_t + v_pred);
  const Eigen::Vector3d v1 = state.v_t + (f_t + g - 2.0 * w_ie.cross(v_mid)) * dt;
  state.p_t += 0.5 * (state.v_t + v1) * dt;
  state.v_t = v1;
  state.q_t_body = q1;
  state.t_s = s1.t_s;
}

ImuSample interpolate_sample(const ImuSample& s0, const ImuSample& s1, double t_s) {
  const double span = s1.t_s - s0.t_s;
  const double a = span > 0.0 ? (t_s - s0.t_s) / span : 0.0;
  return {t_s, (1.0 - a) * s0.gyro + a * s1.gyro, (1.0 - a) * s0.accel + a * s1.accel};
}

Eigen::Matrix3d rotation_from_roll_pitch_heading(double roll, double pitch, double heading) {
  return (Eigen::AngleAxisd(0.5 * M_PI - heading, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(-pitch, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d roll_pitch_heading(const Eigen::Matrix3d& R) {
  // R = Rz(yaw) Ry(-pitch) Rx(roll) with yaw = pi/2 - heading. Body x in ENU: (cos p cos y, cos p sin y, sin p).
  const double pitch = std::asin(std::clamp(R(2, 0), -1.0, 1.0));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  // Third row of Rz Ry(-p) Rx(r): (sin p, cos p sin r, cos p cos r).
  const double roll = std::atan2(R(2, 1), R(2, 2));
  double heading = 0.5 * M_PI - yaw;
  heading = std::remainder(heading, 2.0 * M_PI);
  if (heading < 0.0) heading += 2.0 * M_PI;
  return {roll, pitch, heading};
}

}  // namespace georeg::trajectory
