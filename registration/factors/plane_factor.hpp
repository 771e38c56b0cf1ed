#pragma once
// Point-to-plane ICP factor (Chen & Medioni 1992): r = n_q . (T p - q) for the nearest target
// point q with unit normal n_q.

#include "registration/factors/correspondences.hpp"
#include "registration/factors/linear_system.hpp"
#include "registration/factors/robust_kernel.hpp"

#include <vector>

namespace georeg::registration {

template <typename Search>
struct PlaneFactor {
  Correspondences<Search> corr;
  const std::vector<Eigen::Vector3d>& target_normals;

  bool add(const Eigen::Isometry3d& T, const Eigen::Vector3d& p, std::size_t i, double max_sq,
           const KernelSpec& kernel, LinearSystem& sys) const {
    const Eigen::Vector3d tp = T * p;
    std::uint32_t j;
    double d2;
    if (!corr.find(i, tp, max_sq, j, d2)) return false;
    const double r = target_normals[j].dot(tp - corr.target(j));
    sys.add_scalar(tp - T.translation(), target_normals[j], r, kernel_weight(kernel, r * r));
    sys.cost += kernel_rho(kernel, r * r);
    ++sys.inliers;
    return true;
  }

  /// Cost of point i at T with the match of the last add() held fixed (0 if it had none).
  double cost(const Eigen::Isometry3d& T, const Eigen::Vector3d& p, std::size_t i, const KernelSpec& kernel) const {
    std::uint32_t j;
    if (!corr.matched(i, j)) return 0.0;
    const double r = target_normals[j].dot(T * p - corr.target(j));
    return kernel_rho(kernel, r * r);
  }
  static constexpr int kResidualDim = 1;
};

}  // namespace georeg::registration
