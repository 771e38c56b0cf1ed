#pragma once
// Generalized-ICP factor (Segal, Haehnel & Thrun 2009, eq. 2): for the nearest target point q,
// r = T p - q (the paper's q - T p, same cost) weighted by (C_q + R C_p R^T)^-1 with
// plane-to-plane covariances C.

#include "registration/factors/correspondences.hpp"
#include "registration/factors/linear_system.hpp"
#include "registration/factors/robust_kernel.hpp"

#include <vector>

namespace georeg::registration {

template <typename Search>
struct GicpFactor {
  Correspondences<Search> corr;
  const std::vector<Eigen::Matrix3d>& target_covs;
  const std::vector<Eigen::Matrix3d>& source_covs;

  bool add(const Eigen::Isometry3d& T, const Eigen::Vector3d& p, std::size_t i, double max_sq,
           const KernelSpec& kernel, LinearSystem& sys) const {
    const Eigen::Vector3d tp = T * p;
    std::uint32_t j;
    double d2;
    if (!corr.find(i, tp, max_sq, j, d2)) return false;
    const Eigen::Matrix3d M = weight(T, i, j);
    const Eigen::Vector3d r = tp - corr.target(j);
    const double m2 = r.dot(M * r);
    sys.add_weighted(tp - T.translation(), M, r, kernel_weight(kernel, m2));
    sys.cost += kernel_rho(kernel, m2);
    ++sys.inliers;
    return true;
  }

  /// Cost of point i at T with the match of the last add() held fixed (0 if it had none).
  double cost(const Eigen::Isometry3d& T, const Eigen::Vector3d& p, std::size_t i, const KernelSpec& kernel) const {
    std::uint32_t j;
    if (!corr.matched(i, j)) return 0.0;
    const Eigen::Vector3d r = T * p - corr.target(j);
    return kernel_rho(kernel, r.dot(weight(T, i, j) * r));
  }
  static constexpr int kResidualDim = 3;

 private:
  Eigen::Matrix3d weight(const Eigen::Isometry3d& T, std::size_t i, std::uint32_t j) const {
    const Eigen::Matrix3d& R = T.linear();
    return (target_covs[j] + R * source_covs[i] * R.transpose()).inverse();
  }
};

}  // namespace georeg::registration
