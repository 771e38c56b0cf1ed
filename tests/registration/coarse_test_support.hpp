#pragma once
// Helpers shared by the coarse-registration unit tests: the downsampled point sets the FPFH and
// matching tests compute descriptors on (test_fpfh, test_feature_matching), and the synthetic
// correspondences with a known outlier fraction the solvers run on (test_gnc_tls,
// test_robust_global).

#include "io/point_cloud.hpp"
#include "registration/preprocess/preprocess.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

namespace georeg::test {

/// The voxel centroids of a cloud, as the point set the descriptors are computed on.
inline std::vector<Eigen::Vector3d> downsampled(const io::PointCloud& c, double voxel) {
  return registration::voxel_downsample(c, voxel).points;
}

/// n correspondences of which the first (1 - outlier_fraction) n follow T with noise `sigma`; the
/// rest are random points in a 20 m cube.
inline void synthetic_correspondences(std::mt19937& rng, std::size_t n, double outlier_fraction, double sigma,
                                      const Eigen::Isometry3d& T, std::vector<Eigen::Vector3d>& a,
                                      std::vector<Eigen::Vector3d>& b) {
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::normal_distribution<double> noise(0.0, sigma);
  a.resize(n);
  b.resize(n);
  const std::size_t inliers = static_cast<std::size_t>(std::round(n * (1.0 - outlier_fraction)));
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = Eigen::Vector3d(u(rng), u(rng), u(rng));
    b[i] = i < inliers ? Eigen::Vector3d(T * a[i] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)))
                       : Eigen::Vector3d(u(rng), u(rng), u(rng));
  }
}

}  // namespace georeg::test
