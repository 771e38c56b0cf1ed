#pragma once
// Pose errors against a reference (degrees, metres) and the seeded start perturbations the
// registration tests draw.

#include "core/constants.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <random>

namespace georeg::test {

struct PoseError {
  double rotation_deg;
  double translation_m;
};

/// Error of `estimate` against `reference`: angle and translation of reference^-1 * estimate.
inline PoseError pose_error(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& reference) {
  const Eigen::Isometry3d E = reference.inverse() * estimate;
  return {Eigen::AngleAxisd(E.linear()).angle() * 180.0 / kPi, E.translation().norm()};
}

/// A rotation about a uniformly random axis by an angle uniform in [-max_deg, max_deg], and a
/// translation uniform in the cube [-max_m, max_m]^3.
inline Eigen::Isometry3d random_perturbation(std::mt19937& rng, double max_deg, double max_m) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Vector3d axis(u(rng), u(rng), u(rng));
  while (axis.norm() < 1e-3) axis = Eigen::Vector3d(u(rng), u(rng), u(rng));
  Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
  P.linear() = Eigen::AngleAxisd(u(rng) * max_deg * kPi / 180.0, axis.normalized()).toRotationMatrix();
  P.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * max_m;
  return P;
}

/// A perturbation of exactly `deg` degrees about a random axis and `m` metres in a random direction.
inline Eigen::Isometry3d fixed_perturbation(std::mt19937& rng, double deg, double m) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Vector3d axis(n(rng), n(rng), n(rng)), dir(n(rng), n(rng), n(rng));
  Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
  P.linear() = Eigen::AngleAxisd(deg * kPi / 180.0, axis.normalized()).toRotationMatrix();
  P.translation() = dir.normalized() * m;
  return P;
}

}  // namespace georeg::test
