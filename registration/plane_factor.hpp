#pragma once
// Point-to-plane ICP factor (Chen & Medioni 1992): r = n_q . (T p - q) for the nearest target
// point q with unit normal n_q.

#include "registration/kdtree.hpp"
#include "registration/linear_system.hpp"
#include "registration/robust_kernel.hpp"

#include <vector>

namespace georeg::registration {

struct PlaneFactor {
  const KdTree& target_tree;
  std::uint32_t* hints;    ///< per source point: last nearest target point (search seed), updated
  std::uint32_t* matches;  ///< per source point: inlier match of the last add(), or kNoHint
  const std::vector<Eigen::Vector3d>& target_normals;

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
    const Eigen::Vector3d& n = target_normals[j];
    const double r = n.dot(tp - target_tree.points()[j]);
    sys.add_scalar(tp - T.translation(), n, r, kernel_weight(kernel, r * r));
    sys.cost += kernel_rho(kernel, r * r);
    ++sys.inliers;
    return true;
  }
  /// Cost of point i at T with the match of the last add() held fixed (0 if it had none).
  double cost(const Eigen::Isometry3d& T, const Eigen::Vector3d& p, std::size_t i, const KernelSpec& kernel) const {
    const std::uint32_t j = matches[i];
    if (j == KdTree::kNoHint) return 0.0;
    const double r = target_normals[j].dot(T * p - target_tree.points()[j]);
    return kernel_rho(kernel, r * r);
  }
  static constexpr int kResidualDim = 1;
};

}  // namespace georeg::registration
