// The Lie algebra the optimiser steps in: se3_exp (core/se3.hpp) of small and large rotations, and
// the point Jacobian of the factors (registration/factors/linear_system.hpp) against a numerical
// derivative.

#include "core/se3.hpp"
#include "registration/factors/linear_system.hpp"

#include <gtest/gtest.h>

using namespace georeg;
using namespace georeg::registration;

TEST(Lie, ExpOfSmallAndLargeRotationsIsOrthonormal) {
  for (double angle : {0.0, 1e-9, 1e-4, 0.5, 3.0}) {
    Vector6d xi;
    xi << angle, -0.3 * angle, 0.2 * angle, 1.0, 2.0, 3.0;
    const Eigen::Isometry3d T = se3_exp(xi);
    EXPECT_LT((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  }
  Vector6d xi = Vector6d::Zero();
  xi.tail<3>() << 1, 2, 3;
  EXPECT_LT((se3_exp(xi).translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
}

TEST(Lie, PointJacobianMatchesNumericalDerivative) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() << 4, -5, 6;
  const Eigen::Vector3d p(1.5, -0.5, 2.0);
  const Eigen::Matrix<double, 3, 6> J = point_jacobian(T.linear(), p);
  const double h = 1e-7;
  for (int k = 0; k < 6; ++k) {
    Vector6d d = Vector6d::Zero();
    d(k) = h;
    const Eigen::Vector3d num = ((T * se3_exp(d)) * p - (T * se3_exp(-d)) * p) / (2 * h);
    EXPECT_LT((num - J.col(k)).norm(), 1e-6) << "column " << k;
  }
}
