#include "registration/fine/stability.hpp"

#include "registration/preprocess/covariance.hpp"
#include "core/se3.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace georeg::registration {

Eigen::Vector3d local_normal(const KdTree& tree, std::uint32_t j, int k, std::vector<std::uint32_t>& idx,
                             std::vector<double>& d2) {
  const auto& pts = tree.points();
  const std::size_t found = tree.knn(pts[j], static_cast<std::size_t>(k), idx.data(), d2.data());
  if (found < 3) return Eigen::Vector3d::Zero();
  return plane_normal(neighbourhood_covariance(pts, pts[j], idx.data(), found));
}

namespace {

/// sqrt of the smallest eigenvalue of point j's raw neighbourhood covariance [m]; -1 without one.
double local_roughness(const KdTree& tree, std::uint32_t j, int k, std::vector<std::uint32_t>& idx,
                       std::vector<double>& d2) {
  const auto& pts = tree.points();
  const std::size_t found = tree.knn(pts[j], static_cast<std::size_t>(k), idx.data(), d2.data());
  if (found < 3) return -1.0;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(neighbourhood_covariance(pts, pts[j], idx.data(), found),
                                                           Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
}
}  // namespace

double surface_roughness(const KdTree& cloud, int num_neighbors, std::size_t sample) {
  const std::size_t n = cloud.size();
  if (n < 3) return 0.0;
  std::vector<std::uint32_t> idx(static_cast<std::size_t>(num_neighbors));
  std::vector<double> d2(static_cast<std::size_t>(num_neighbors));
  std::vector<double> roughness;
  const std::size_t stride = std::max<std::size_t>(1, n / std::max<std::size_t>(sample, 1));
  for (std::size_t j = 0; j < n; j += stride) {
    if (const double s = local_roughness(cloud, static_cast<std::uint32_t>(j), num_neighbors, idx, d2); s >= 0.0) {
      roughness.push_back(s);
    }
  }
  if (roughness.empty()) return 0.0;
  const auto mid = roughness.begin() + static_cast<std::ptrdiff_t>(roughness.size() / 2);
  std::nth_element(roughness.begin(), mid, roughness.end());
  return *mid;
}

QualityFigures evaluate_alignment(const std::vector<Eigen::Vector3d>& source, const KdTree& target,
                                  const Eigen::Isometry3d& T, double max_distance,
                                  const std::vector<Eigen::Matrix3d>& target_covs, int num_neighbors,
                                  int threads) {
  QualityFigures q;
  const std::size_t n = source.size();
  if (n == 0) return q;
  std::vector<std::uint32_t> match(n);
  std::vector<double> dist_sq(n);
  const double max_sq = max_distance * max_distance;
#pragma omp parallel for schedule(static) num_threads(threads)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t j = 0;
    double d2 = 0.0;
    if (target.nearest(T * source[i], j, d2, max_sq)) {
      match[i] = j;
      dist_sq[i] = d2;
    } else {
      dist_sq[i] = -1.0;
    }
  }
  std::vector<std::size_t> inliers;
  inliers.reserve(n);
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (dist_sq[i] < 0.0) continue;
    inliers.push_back(i);
    sum_sq += dist_sq[i];
  }
  q.num_inliers = inliers.size();
  q.fitness = static_cast<double>(q.num_inliers) / static_cast<double>(n);
  if (q.num_inliers == 0) return q;
  q.inlier_rmse = std::sqrt(sum_sq / static_cast<double>(q.num_inliers));

  // Stability of the inlier pairs, about their centroid.
  const std::size_t stride = std::max<std::size_t>(1, inliers.size() / 1000);
  std::vector<std::size_t> used;
  for (std::size_t m = 0; m < inliers.size(); m += stride) used.push_back(inliers[m]);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::size_t i : used) centroid += target.points()[match[i]];
  centroid /= static_cast<double>(used.size());
  double radius_sq = 0.0;
  for (std::size_t i : used) radius_sq += (target.points()[match[i]] - centroid).squaredNorm();
  const double L = std::sqrt(radius_sq / static_cast<double>(used.size()));
  if (!(L > 0.0)) return q;

  std::vector<std::uint32_t> idx(static_cast<std::size_t>(num_neighbors));
  std::vector<double> d2(static_cast<std::size_t>(num_neighbors));
  Matrix6d G = Matrix6d::Zero();
  double plane_sum_sq = 0.0;
  for (std::size_t i : used) {
    const std::uint32_t j = match[i];
    Eigen::Vector3d nrm;
    if (target_covs.empty()) {
      nrm = local_normal(target, j, num_neighbors, idx, d2);
    } else {
      nrm = plane_normal(target_covs[j]);
    }
    const double r = nrm.dot(T * source[i] - target.points()[j]);
    plane_sum_sq += r * r;
    Vector6d g;
    g.head<3>() = (target.points()[j] - centroid).cross(nrm) / L;
    g.tail<3>() = nrm;
    G.noalias() += g * g.transpose();
  }
  q.plane_rmse = std::sqrt(plane_sum_sq / static_cast<double>(used.size()));
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(G, Eigen::EigenvaluesOnly);
  const double lmax = eig.eigenvalues()(5);
  q.degeneracy_ratio = lmax > 0.0 ? std::max(0.0, eig.eigenvalues()(0)) / lmax : 0.0;
  return q;
}

}  // namespace georeg::registration
