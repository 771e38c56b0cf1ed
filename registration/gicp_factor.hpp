#pragma once
// Generalized-ICP factor (Segal, Haehnel & Thrun 2009, eq. 2): for the nearest target point q,
// r = q - T p is weighted by (C_q + R C_p R^T)^-1 with plane-to-plane covariances C.

#include "registration/kdtree.hpp"
#include "registration/linear_system.hpp"
#include "registration/robust_kernel.hpp"

#include <vector>

namespace georeg::registration {

struct GicpFactor {
  const KdTree& target_tree;
  std::uint32_t* hints;    ///< per source point: last nearest target point (search seed), updated
  std::uint32_t* matches;  ///< per source point: inlier match of the last add(), or kNoHint
  const std::vector<Eigen::Matrix3d>& target_covs;
  const std::vector<Eigen::Matrix3d>& source_covs;

  bool add(const Eigen::Isometry3d& T, const Eigen::Vector3d& p, std::size_t i, double max_sq,
           const KernelSpec& kernel, LinearSystem& sys) const {
    const Eigen::Vector3d tp = T * p;
    std::uint32_t& j = hints[i];
    double d2;
    if (!target_tree.nearest_hinted(tp, j, d2, max_sq)) {
      matches[i] = KdTree::kNoHint;
      return false;
    }
    matches[i] = j;
    const Eigen::Matrix3d& R = T.linear();
    const Eigen::Matrix3d C = target_covs[j] + R * source_covs[i] * R.transpose();
    const Eigen::Matrix3d M = C.inverse();
    // Residual taken as T p - q (sign flipped from the paper; the cost is the same).
    const Eigen::Vector3d r = tp - target_tree.points()[j];
    const double m2 = r.dot(M * r);
    sys.add_weighted(tp - T.translation(), M, r, kernel_weight(kernel, m2));
    sys.cost += kernel_rho(kernel, m2);
    ++sys.inliers;
    return true;
  }
  /// Cost of point i at T with the match of the last add() held fixed (0 if it had none).
  double cost(const Eigen::Isometry3d& T, const Eigen::Vector3d& p, std::size_t i, const KernelSpec& kernel) const {
    const std::uint32_t j = matches[i];
    if (j == KdTree::kNoHint) return 0.0;
    const Eigen::Matrix3d& R = T.linear();
    const Eigen::Matrix3d C = target_covs[j] + R * source_covs[i] * R.transpose();
    const Eigen::Vector3d r = T * p - target_tree.points()[j];
    return kernel_rho(kernel, r.dot(C.inverse() * r));
  }
  static constexpr int kResidualDim = 3;
};

}  // namespace georeg::registration
