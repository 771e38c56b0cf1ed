#include "pipeline/simulation/ins_simulation.hpp"

#include <algorithm>

namespace georeg::simulation {

trajectory::InsInputs ins_inputs(const SimulatedDrive& d) {
  trajectory::InsInputs in;
  in.imu.reserve(d.imu.gyro_radps.size());
  for (std::size_t i = 0; i < d.imu.gyro_radps.size(); ++i)
    in.imu.push_back({d.imu.gyro_radps.t_s[i], d.imu.gyro_radps.values[i], d.imu.accel_mps2.values[i]});
  for (std::size_t i = 0; i < d.odometer.speed_mps.size(); ++i)
    in.odometer.push_back({d.odometer.speed_mps.t_s[i], d.odometer.speed_mps.values[i](0)});
  const Eigen::Vector3d sigma(d.gnss.sigma_h_m, d.gnss.sigma_h_m, d.gnss.sigma_v_m);
  for (std::size_t i = 0; i < d.gnss.antenna_t.size(); ++i)
    in.gnss.push_back({d.gnss.antenna_t.t_s[i], d.gnss.antenna_t.values[i], sigma});
  return in;
}

trajectory::InsOptions ins_options_for(const SimulatedDrive& d) {
  const ImuGrade& g = d.options.imu.grade;
  trajectory::InsOptions o;
  // Floors keep Q positive definite for an ideal (error-free) grade.
  o.gyro_noise_rad_per_sqrt_s = std::max(g.gyro.noise_density, 1e-7);
  o.accel_noise_mps2_per_sqrt_hz = std::max(g.accel.noise_density, 1e-6);
  o.gyro_bias_walk = std::max(g.gyro.bias_random_walk, 1e-9);
  o.accel_bias_walk = std::max(g.accel.bias_random_walk, 1e-8);
  o.initial_gyro_bias_sigma = g.gyro.bias_sigma;
  o.initial_accel_bias_sigma = g.accel.bias_sigma;
  o.odometer_sigma_mps = d.options.odometer.noise_sigma_mps;
  // A simulated odometer reads its white noise, not zero, at a standstill: stationary below 3 sigma.
  o.zupt_speed_threshold_mps = 3.0 * d.options.odometer.noise_sigma_mps;
  o.nhc_sigma_mps = 0.02;
  o.initial_odometer_scale_sigma = 0.01;
  o.initial_lever_arm_sigma_m = 2.0;
  o.initial_gnss_latency_sigma_s = 0.05;
  o.initial_mount_sigma_rad = 0.02;
  o.initial_heading_sigma_rad = 0.05;
  return o;
}

}  // namespace georeg::simulation
