#include "trajectory/ins/ins_state.hpp"

#include "core/so3.hpp"

namespace georeg::trajectory::ins {

Eigen::Matrix3d Nominal::R_vehicle_body() const {
  return so3_exp(-Eigen::Vector3d(0.0, mount_pitch_yaw.x(), mount_pitch_yaw.y())).toRotationMatrix();
}

void Nominal::correct(const StateVector& dx) {
  nav.p_t += dx.segment<3>(kPos);
  nav.v_t += dx.segment<3>(kVel);
  nav.q_t_body = (so3_exp(dx.segment<3>(kAtt)) * nav.q_t_body).normalized();
  gyro_bias += dx.segment<3>(kGyroBias);
  accel_bias += dx.segment<3>(kAccelBias);
  odometer_scale_error += dx(kOdoScale);
  gnss_lever_arm += dx.segment<3>(kLeverArm);
  gnss_latency_s += dx(kGnssLatency);
  mount_pitch_yaw += dx.segment<2>(kMount);
}

}  // namespace georeg::trajectory::ins
