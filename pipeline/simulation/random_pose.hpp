#pragma once
// Seeded random rigid motions for robustness tests and benchmarks: the start distributions the
// coarse-registration tests and georeg_bench_coarse share, so both draw the same starts from the
// same seeds (std::mt19937; reproducible for one standard library).

#include "core/constants.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace georeg::simulation {

/// Rotation uniform on SO(3) (unit quaternion from a 4-D Gaussian, Shoemake 1992), translation of
/// uniform direction and length uniform in [0, max_m].
inline Eigen::Isometry3d random_rigid_so3(std::mt19937& rng, double max_m) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
  Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
  P.linear() = q.toRotationMatrix();
  P.translation() = dir * (u(rng) * max_m);
  return P;
}

/// A vehicle's arbitrary start: yaw uniform in +-180 deg, roll and pitch uniform in +-tilt_deg,
/// offset of uniform direction and length uniform in [0, max_m].
inline Eigen::Isometry3d random_vehicle_pose(std::mt19937& rng, double tilt_deg, double max_m) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  const double d2r = kPi / 180.0;
  Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
  P.linear() = (Eigen::AngleAxisd(u(rng) * kPi, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(u(rng) * tilt_deg * d2r, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(u(rng) * tilt_deg * d2r, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  P.translation() = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized() * (0.5 * (u(rng) + 1.0) * max_m);
  return P;
}

}  // namespace georeg::simulation
