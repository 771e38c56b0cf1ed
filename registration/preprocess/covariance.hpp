#pragma once
// Local surface covariances and normals from k nearest neighbours.
//
// GICP (Segal et al. 2009, sec. III-B "plane-to-plane") replaces each covariance's eigenvalues by
// (epsilon, 1, 1) so every point is modelled as a small patch of a plane; normals are the
// eigenvector of the smallest eigenvalue, oriented towards `viewpoint` when one is given.

#include "registration/search/kdtree.hpp"

#include <Eigen/Core>

#include <vector>

namespace georeg::registration {

struct CovarianceOptions {
  int num_neighbors = 20;        ///< k of the k-NN neighbourhood (>= 3)
  double plane_epsilon = 1e-3;   ///< regularised smallest eigenvalue (relative, unitless)
  int threads = 1;
};

/// Regularised (plane-to-plane) covariance of each point [m^2, scaled to unit in-plane variance].
/// Points with fewer than 3 neighbours get the isotropic identity covariance.
std::vector<Eigen::Matrix3d> estimate_covariances(const std::vector<Eigen::Vector3d>& points,
                                                  const KdTree& tree,
                                                  const CovarianceOptions& options = {});

/// Covariance (divided by the count) of points[indices[0..count)] about their mean. The sums are
/// taken relative to `centre` (the query point), which keeps precision at UTM-scale coordinates.
Eigen::Matrix3d neighbourhood_covariance(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centre,
                                         const std::uint32_t* indices, std::size_t count);

/// Unit normal of a (regularised or raw) covariance: the eigenvector of its smallest eigenvalue,
/// sign arbitrary.
Eigen::Vector3d plane_normal(const Eigen::Matrix3d& cov);

/// Unit normals from (regularised or raw) covariances: the eigenvector of the smallest eigenvalue,
/// flipped to face `viewpoint`.
std::vector<Eigen::Vector3d> normals_from_covariances(const std::vector<Eigen::Vector3d>& points,
                                                      const std::vector<Eigen::Matrix3d>& covs,
                                                      const Eigen::Vector3d& viewpoint,
                                                      int threads = 1);

}  // namespace georeg::registration
