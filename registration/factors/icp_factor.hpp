#pragma once
// Point-to-point ICP factor (Besl & McKay 1992): r = T p - q for the nearest target point q.

#include "registration/factors/correspondences.hpp"
#include "registration/factors/linear_system.hpp"
#include "registration/factors/robust_kernel.hpp"

namespace georeg::registration {

template <typename Search>
struct IcpFactor {
  Correspondences<Search> corr;

  bool add(const Eigen::Isometry3d& T, const Eigen::Vector3d& p, std::size_t i, double max_sq,
           const KernelSpec& kernel, LinearSystem& sys) const {
    const Eigen::Vector3d tp = T * p;
    std::uint32_t j;
    double d2;
    if (!corr.find(i, tp, max_sq, j, d2)) return false;
    sys.add_weighted(tp - T.translation(), Eigen::Matrix3d::Identity(), tp - corr.target(j), kernel_weight(kernel, d2));
    sys.cost += kernel_rho(kernel, d2);
    ++sys.inliers;
    return true;
  }

  /// Cost of point i at T with the match of the last add() held fixed (0 if it had none).
  double cost(const Eigen::Isometry3d& T, const Eigen::Vector3d& p, std::size_t i, const KernelSpec& kernel) const {
    std::uint32_t j;
    return corr.matched(i, j) ? kernel_rho(kernel, (T * p - corr.target(j)).squaredNorm()) : 0.0;
  }
  static constexpr int kResidualDim = 3;
};

}  // namespace georeg::registration
