#pragma once
// SE(3): the exponential and logarithm maps, the adjoint and the inverse right Jacobian, for pose
// updates, pose interpolation (de-skewing), motion models and pose graphs (Barfoot, "State
// Estimation for Robotics", 2017, eqs. 7.85, 7.86 and 7.95). Tangent 6-vectors are ordered
// [rotation (rad), translation (m)] throughout georeg, so the matrices below are Barfoot's with
// their 3x3 blocks swapped.

#include "core/so3.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>

namespace georeg {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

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

}  // namespace georeg
