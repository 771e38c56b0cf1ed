#pragma once
// The two SO(3) primitives every module needs: the cross-product matrix and the exponential map
// (Barfoot, "State Estimation for Robotics", 2017, eq. 7.14, Rodrigues form). They live in io, the
// module all others build on, so registration (pose updates) and trajectory (strapdown attitude)
// share one implementation.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace georeg::io {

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

}  // namespace georeg::io
