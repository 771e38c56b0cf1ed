#pragma once
// Normal equations accumulated over per-point factors.
//
// For a right perturbation T * exp(delta) of T = (R, t), the Jacobian of the transformed point is
//   d(T exp(delta) p)/d delta = [-R [p]x, R] = [-[v]x, I] * diag(R, R),   v = R p,
// so the per-point work only needs A = [-[v]x, I]: factors accumulate A^T W A and A^T W r, and
// to_right_perturbation() applies diag(R, R) once per linearisation. With S = [v]x and A^T W A
// written in blocks ([[-S W S, S W], [-W S, W]]) a 3x3 weight costs a few 3x3 products, not the
// 6x3x3x6 product of the textbook form. Tangent order: [rotation, translation].

#include "core/se3.hpp"

namespace georeg::registration {

/// H delta = -b with cost = sum of kernel rho.
struct LinearSystem {
  Matrix6d H = Matrix6d::Zero();
  Vector6d b = Vector6d::Zero();
  double cost = 0.0;
  std::size_t inliers = 0;

  void set_zero() {
    H.setZero();
    b.setZero();
    cost = 0.0;
    inliers = 0;
  }
  LinearSystem& operator+=(const LinearSystem& o) {
    H += o.H;
    b += o.b;
    cost += o.cost;
    inliers += o.inliers;
    return *this;
  }

  /// Adds w * A^T W A and w * A^T W r for a 3-D residual r with symmetric weight W, v = R p.
  void add_weighted(const Eigen::Vector3d& v, const Eigen::Matrix3d& W, const Eigen::Vector3d& r, double w) {
    const Eigen::Matrix3d S = skew(v);
    const Eigen::Matrix3d SW = S * W;
    const Eigen::Vector3d Wr = W * r;
    H.topLeftCorner<3, 3>().noalias() -= w * (SW * S);
    H.topRightCorner<3, 3>().noalias() += w * SW;
    H.bottomLeftCorner<3, 3>().noalias() += w * SW.transpose();
    H.bottomRightCorner<3, 3>().noalias() += w * W;
    b.head<3>().noalias() += w * v.cross(Wr);
    b.tail<3>().noalias() += w * Wr;
  }

  /// Adds w * a a^T and w * a r for a scalar residual r = n . (T p - q): a = [v x n; n].
  void add_scalar(const Eigen::Vector3d& v, const Eigen::Vector3d& n, double r, double w) {
    Vector6d a;
    a.head<3>() = v.cross(n);
    a.tail<3>() = n;
    H.noalias() += (w * a) * a.transpose();
    b.noalias() += (w * r) * a;
  }

  /// Converts sums over A into the right-perturbation system: H <- D^T H D, b <- D^T b, D = diag(R, R).
  void to_right_perturbation(const Eigen::Matrix3d& R) {
    Matrix6d D = Matrix6d::Zero();
    D.topLeftCorner<3, 3>() = R;
    D.bottomRightCorner<3, 3>() = R;
    H = D.transpose() * H * D;
    b = D.transpose() * b;
  }
};

/// d(T * exp(delta) * p) / d delta at delta = 0: [-R [p]x, R] (3x6). Kept for tests and for
/// factors that are not worth the blocked form.
inline Eigen::Matrix<double, 3, 6> point_jacobian(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>() = -R * skew(p);
  J.rightCols<3>() = R;
  return J;
}

}  // namespace georeg::registration
