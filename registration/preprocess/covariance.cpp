#include "registration/preprocess/covariance.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace georeg::registration {

Eigen::Matrix3d neighbourhood_covariance(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& centre,
                                         const std::uint32_t* indices, std::size_t count) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
  for (std::size_t j = 0; j < count; ++j) {
    const Eigen::Vector3d d = points[indices[j]] - centre;
    sum += d;
    sum_sq.noalias() += d * d.transpose();
  }
  const Eigen::Vector3d mean = sum / static_cast<double>(count);
  return sum_sq / static_cast<double>(count) - mean * mean.transpose();
}

Eigen::Vector3d plane_normal(const Eigen::Matrix3d& cov) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  return eig.eigenvectors().col(0);  // eigenvalues ascending
}

std::vector<Eigen::Matrix3d> estimate_covariances(const std::vector<Eigen::Vector3d>& points,
                                                  const KdTree& tree,
                                                  const CovarianceOptions& options) {
  if (options.num_neighbors < 3) {
    throw std::invalid_argument("CovarianceOptions.num_neighbors must be >= 3");
  }
  const std::size_t n = points.size();
  const std::size_t k = static_cast<std::size_t>(options.num_neighbors);
  std::vector<Eigen::Matrix3d> covs(n);
  const Eigen::Vector3d regularised(options.plane_epsilon, 1.0, 1.0);

#pragma omp parallel num_threads(options.threads)
  {
    std::vector<std::uint32_t> idx(k);
    std::vector<double> d2(k);
    // Consecutive points are usually close (scan order, voxel order). The k neighbours of the
    // previous point lie within r_prev + |p - p_prev| of this one (triangle inequality), so that
    // radius bounds the search exactly and prunes it from the start.
    bool have_prev = false;
    Eigen::Vector3d prev = Eigen::Vector3d::Zero();
    double prev_radius = 0.0;
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      double bound = std::numeric_limits<double>::infinity();
      if (have_prev) {
        const double r = prev_radius + (points[i] - prev).norm();
        bound = r * r * (1.0 + 1e-9) + 1e-300;  // the k-th point itself must pass the strict test
      }
      std::size_t found = tree.knn(points[i], k, idx.data(), d2.data(), bound);
      if (found < k && have_prev) found = tree.knn(points[i], k, idx.data(), d2.data());  // rounding guard
      have_prev = found == k;
      prev = points[i];
      prev_radius = have_prev ? std::sqrt(d2[k - 1]) : 0.0;
      if (found < 3) {
        covs[i] = Eigen::Matrix3d::Identity();
        continue;
      }
      const Eigen::Matrix3d cov = neighbourhood_covariance(points, points[i], idx.data(), found);
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
      eig.computeDirect(cov);
      const Eigen::Matrix3d& U = eig.eigenvectors();  // eigenvalues ascending
      covs[i] = U * regularised.asDiagonal() * U.transpose();
    }
  }
  return covs;
}

std::vector<Eigen::Vector3d> normals_from_covariances(const std::vector<Eigen::Vector3d>& points,
                                                      const std::vector<Eigen::Matrix3d>& covs,
                                                      const Eigen::Vector3d& viewpoint,
                                                      int threads) {
  std::vector<Eigen::Vector3d> normals(covs.size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < covs.size(); ++i) {
    Eigen::Vector3d nrm = plane_normal(covs[i]);
    if (nrm.dot(viewpoint - points[i]) < 0.0) nrm = -nrm;
    normals[i] = nrm;
  }
  return normals;
}

}  // namespace georeg::registration
