#pragma once
// Sensor error models (Groves, "Principles of GNSS, Inertial, and Multisensor Integrated
// Navigation Systems", 2nd ed., 2013, sec. 4.4), applied at the edge where raw readings become
// measurements: a linear model  corrected = (1 + m) * raw + offset  for gyroscope, accelerometer
// and odometer (m: scale error, unitless; offset in the reading's unit), the accelerometer
// inclination correction  a = a_m - g * epsilon  for a sensor tilted by the small angle epsilon
// [rad] (gravity leaking into a horizontal axis), and the lever-arm reduction of an antenna
// position to the vehicle's reference point.

#include <Eigen/Geometry>

namespace georeg::trajectory {

struct LinearErrorModel {
  double scale_error = 0.0;  ///< m [-]: corrected = (1 + m) raw + offset
  double offset = 0.0;       ///< in the reading's unit (rad/s, m/s^2, m/s)

  double correct(double raw) const { return (1.0 + scale_error) * raw + offset; }
  /// The raw reading that corrects to `corrected` (for simulation).
  double raw_for(double corrected) const { return (corrected - offset) / (1.0 + scale_error); }
};

/// Standard gravity [m/s^2] (CGPM 1901); a local model replaces it where it matters.
inline constexpr double kStandardGravity = 9.80665;

/// a = a_m - g * epsilon: removes the gravity component a horizontal accelerometer axis senses when
/// it is tilted by the small angle `epsilon_rad` (positive nose up for a forward axis).
inline double correct_inclination(double measured_mps2, double epsilon_rad, double g_mps2 = kStandardGravity) {
  return measured_mps2 - g_mps2 * epsilon_rad;
}

/// Reference-point position from an antenna position: p_ref = p_antenna - R_world_body * l_body,
/// with the lever arm l_body from the reference point to the antenna phase centre in the body frame.
inline Eigen::Vector3d reduce_lever_arm(const Eigen::Vector3d& p_world_antenna, const Eigen::Matrix3d& R_world_body,
                                        const Eigen::Vector3d& lever_arm_body) {
  return p_world_antenna - R_world_body * lever_arm_body;
}

}  // namespace georeg::trajectory
