#pragma once
// SO(3): the cross-product matrix, the exponential and logarithm maps and the inverse of the left
// Jacobian (Barfoot, "State Estimation for Robotics", 2017, eqs. 7.14 (Rodrigues form) and 7.45).
// Registration (pose updates) and trajectory (strapdown attitude) share this one implementation.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace georeg {

/// [v x]: skew(v) * w == v.cross(w).
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

/// exp: so(3) -> SO(3) as a quaternion (exact for all angles, Taylor-safe near zero).
inline Eigen::Quaterniond so3_exp(const Eigen::Vector3d& omega) {
  const double theta_sq = omega.squaredNorm();
  double imag_factor, real_factor;
  if (theta_sq < 1e-10) {
    imag_factor = 0.5 - theta_sq / 48.0;
    real_factor = 1.0 - theta_sq / 8.0;
  } else {
    const double theta = std::sqrt(theta_sq);
    imag_factor = std::sin(0.5 * theta) / theta;
    real_factor = std::cos(0.5 * theta);
  }
  Eigen::Quaterniond q(real_factor, imag_factor * omega.x(), imag_factor * omega.y(),
                       imag_factor * omega.z());
  q.normalize();
  return q;
}

/// log: SO(3) -> so(3), the rotation vector (angle in [0, pi]).
inline Eigen::Vector3d so3_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// Rotation angle of R in radians, robust near 0 and pi.
inline double rotation_angle(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle();
}

/// Inverse of the SO(3) left Jacobian (Barfoot eq. 7.45), Taylor form near zero.
inline Eigen::Matrix3d so3_left_jacobian_inverse(const Eigen::Vector3d& omega) {
  const double theta = omega.norm();
  const Eigen::Matrix3d W = skew(omega);
  if (theta < 1e-5) return Eigen::Matrix3d::Identity() - 0.5 * W + W * W / 12.0;
  const double half = 0.5 * theta;
  const double cot_term = (1.0 - half * std::cos(half) / std::sin(half)) / (theta * theta);
  return Eigen::Matrix3d::Identity() - 0.5 * W + cot_term * W * W;
}

}  // namespace georeg
