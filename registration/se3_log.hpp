#pragma once
// The inverse direction of lie.hpp: the SE(3) logarithm, the adjoint and the inverse right
// Jacobian, which pose interpolation (de-skewing), motion models and pose graphs need (Barfoot,
// "State Estimation for Robotics", 2017, eqs. 7.37, 7.86 and 7.95 with the closed form of the
// SO(3) left Jacobian inverse, eq. 7.45). Tangent 6-vectors are [rotation (rad), translation (m)],
// as everywhere in georeg, so the matrices below are Barfoot's with their 3x3 blocks swapped.

#include "registration/lie.hpp"

#include <cmath>

namespace georeg::registration {

/// log: SO(3) -> so(3), the rotation vector (angle in [0, pi]).
inline Eigen::Vector3d so3_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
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

/// log: SE(3) -> se(3), xi = [omega, rho] with se3_exp(se3_log(T)) == T.
inline Vector6d se3_log(const Eigen::Isometry3d& T) {
  Vector6d xi;
  xi.head<3>() = so3_log(T.linear());
  xi.tail<3>() = so3_left_jacobian_inverse(xi.head<3>()) * T.translation();
  return xi;
}

/// Adjoint of T: T * exp(xi) * T^-1 == exp(adjoint(T) * xi); [[R, 0], [t^ R, R]] in our ordering.
inline Matrix6d se3_adjoint(const Eigen::Isometry3d& T) {
  Matrix6d A = Matrix6d::Zero();
  const Eigen::Matrix3d R = T.linear();
  A.topLeftCorner<3, 3>() = R;
  A.bottomRightCorner<3, 3>() = R;
  A.bottomLeftCorner<3, 3>() = skew(T.translation()) * R;
  return A;
}

/// Inverse right Jacobian of SE(3) to second order, I + ad(xi)/2 + ad(xi)^2/12 (Barfoot eq. 7.95
/// series): log(exp(xi) exp(d)) ~ xi + Jr^-1(xi) d. Exact enough for Gauss-Newton, whose
/// residuals are small; the converged solution does not depend on it.
inline Matrix6d se3_right_jacobian_inverse(const Vector6d& xi) {
  Matrix6d ad = Matrix6d::Zero();
  const Eigen::Matrix3d W = skew(xi.head<3>());
  ad.topLeftCorner<3, 3>() = W;
  ad.bottomRightCorner<3, 3>() = W;
  ad.bottomLeftCorner<3, 3>() = skew(xi.tail<3>());
  return Matrix6d::Identity() + 0.5 * ad + ad * ad / 12.0;
}

}  // namespace georeg::registration
