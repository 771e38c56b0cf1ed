#pragma once
// Point-to-point ICP factor (Besl & McKay 1992): r = T p - q for the nearest target point q.

#include "registration/kdtree.hpp"
#include "registration/linear_system.hpp"
#include "registration/robust_kernel.hpp"

namespace georeg::registration {

struct IcpFactor {
  const KdTree& target_tree;
  std::uint32_t* hints;    ///< per source point: last nearest target point (search seed), updated
  std::uint32_t* matches;  ///< per source point: inlier match of the last add(), or kNoHint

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
    const Eigen::Vector3d r = tp - target_tree.points()[j];
    sys.add_weighted(tp - T.translation(), Eigen::Matrix3d::Identity(), r, kernel_weight(kernel, d2));
    sys.cost += kernel_rho(kernel, d2);
    ++sys.inliers;
    return true;
  }
  /// Cost of point i at T with the match of the last add() held fixed (0 if it had none).
  double cost(const Eigen::Isometry3d& T, const Eigen::Vector3d& p, std::size_t i, const KernelSpec& kernel) const {
    if (matches[i] == KdTree::kNoHint) return 0.0;
    return kernel_rho(kernel, (T * p - target_tree.points()[matches[i]]).squaredNorm());
  }
  static constexpr int kResidualDim = 3;
};

}  // namespace georeg::registration
