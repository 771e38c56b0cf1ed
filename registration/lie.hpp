#pragma once
// SO(3) / SE(3) exponential maps for pose updates (Barfoot, "State Estimation for Robotics",
// 2017, eq. 7.14 and 7.85 with the Rodrigues form). Tangent 6-vectors are ordered
// [rotation (rad), translation (m)] throughout georeg.

#include "io/so3.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace georeg::registration {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

using io::skew;
using io::so3_exp;

/// exp: se(3) -> SE(3), xi = [omega, rho] (rotation first).
inline Eigen::Isometry3d se3_exp(const Vector6d& xi) {
  const Eigen::Vector3d omega = xi.head<3>();
  const Eigen::Vector3d rho = xi.tail<3>();
  const double theta_sq = omega.squaredNorm();
  const Eigen::Matrix3d W = skew(omega);
  Eigen::Matrix3d V;  // left Jacobian of SO(3)
  if (theta_sq < 1e-10) {
    V = Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 6.0;
  } else {
    const double theta = std::sqrt(theta_sq);
    V = Eigen::Matrix3d::Identity() + (1.0 - std::cos(theta)) / theta_sq * W +
        (theta - std::sin(theta)) / (theta_sq * theta) * W * W;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = so3_exp(omega).toRotationMatrix();
  T.translation() = V * rho;
  return T;
}

/// Rotation angle of R in radians, robust near 0 and pi.
inline double rotation_angle(const Eigen::Matrix3d& R) {
  return Eigen::AngleAxisd(R).angle();
}

}  // namespace georeg::registration
