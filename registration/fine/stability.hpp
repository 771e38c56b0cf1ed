#pragma once
// Quality of an alignment, measured the same way for every method: inliers = source points whose
// nearest target point lies within the gate; fitness = inlier fraction; RMSE of those distances.
// Geometric stability after Gelfand, Ikemoto, Rusinkiewicz & Levoy 2003 ("Geometrically stable
// sampling for the ICP algorithm", sec. 3): the 6x6 matrix sum g g^T with g = [(p x n) / L; n]
// over inlier pairs (L = RMS radius of the points, so rotation and translation are commensurate);
// the ratio of its smallest to largest eigenvalue tends to 0 when a motion slides freely
// (a plane, a corridor, a cylinder). The same sampled pairs give the point-to-plane residuals,
// whose spread tells an alignment from unrelated surfaces (validity.hpp).

#include "registration/search/kdtree.hpp"

#include <Eigen/Geometry>

#include <vector>

namespace georeg::registration {

struct QualityFigures {
  std::size_t num_inliers = 0;
  double fitness = 0.0;
  double inlier_rmse = 0.0;  ///< [m]
  double plane_rmse = 0.0;   ///< RMS point-to-plane residual of the sampled inliers [m]
  double degeneracy_ratio = 0.0;
};

/// Normals of the matched target points come from `target_covs` (smallest eigenvector) when given,
/// else from `num_neighbors` neighbours; at most ~2000 evenly strided inliers are used, which is
/// plenty for the eigenvalue ratio.
/// Median roughness of a cloud's surfaces: over an evenly strided sample of at most `sample`
/// points, the square root of the smallest eigenvalue of each one's raw k-neighbourhood covariance
/// [m] (a noisy plane's noise sigma; curvature adds to it). It does not depend on any pose.
double surface_roughness(const KdTree& cloud, int num_neighbors, std::size_t sample = 1000);

/// Unit normal of target point j from its raw k-neighbourhood (zero with fewer than 3 neighbours).
Eigen::Vector3d local_normal(const KdTree& tree, std::uint32_t j, int k, std::vector<std::uint32_t>& idx,
                             std::vector<double>& d2);

QualityFigures evaluate_alignment(const std::vector<Eigen::Vector3d>& source, const KdTree& target,
                                  const Eigen::Isometry3d& T_target_source, double max_distance,
                                  const std::vector<Eigen::Matrix3d>& target_covs, int num_neighbors,
                                  int threads);

}  // namespace georeg::registration
