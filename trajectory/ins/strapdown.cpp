#include "trajectory/ins/strapdown.hpp"

#include "core/so3.hpp"

#include <cmath>

namespace georeg::trajectory {

void strapdown_step(NavState& state, const ImuSample& s0, const ImuSample& s1, const TangentFrame& frame) {
  const double dt = s1.t_s - s0.t_s;
  const Eigen::Vector3d& w_ie = frame.omega_ie();
  const Eigen::Quaterniond q0 = state.q_t_body;
  const Eigen::Quaterniond q1 =
      (so3_exp(-w_ie * dt) * q0 * so3_exp(0.5 * (s0.gyro + s1.gyro) * dt)).normalized();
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

}  // namespace georeg::trajectory
