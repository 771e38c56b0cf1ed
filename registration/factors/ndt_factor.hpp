#pragma once
// NDT point-to-distribution factor (Magnusson 2009, eq. 6.9-6.12). The score of a transformed
// point x against cell (mu, Sigma) is  -d1 exp(-d2/2 (x-mu)^T Sigma^-1 (x-mu)).  Its gradient is
// exactly that of a least-squares term weighted by w = -d1 d2 exp(...); we keep the
// positive-semidefinite part of the Hessian (w J^T Sigma^-1 J), i.e. IRLS with a Gaussian kernel,
// and let Levenberg-Marquardt guard the step. Cost = sum over DIRECT7 cells of d1 exp(...) (< 0).

#include "registration/factors/linear_system.hpp"
#include "registration/search/ndt_map.hpp"
#include "registration/factors/robust_kernel.hpp"

#include <cmath>

namespace georeg::registration {

/// Magnusson 2009 eq. 6.8: Gaussian-plus-uniform fit constants for a cell edge and outlier ratio.
struct NdtConstants {
  double d1, d2;
  NdtConstants(double resolution, double outlier_ratio) {
    const double c1 = 10.0 * (1.0 - outlier_ratio);
    const double c2 = outlier_ratio / (resolution * resolution * resolution);
    const double d3 = -std::log(c2);
    d1 = -std::log(c1 + c2) - d3;
    d2 = -2.0 * std::log((-std::log(c1 * std::exp(-0.5) + c2) - d3) / d1);
  }
};

struct NdtFactor {
  const NdtMap& map;
  NdtConstants k;

  bool add(const Eigen::Isometry3d& T, const Eigen::Vector3d& p, std::size_t /*i*/, double /*max_sq*/,
           const KernelSpec& /*kernel*/, LinearSystem& sys) const {
    const Eigen::Vector3d tp = T * p;
    std::uint32_t cells[7];
    const int n = map.neighbours(tp, cells);
    if (n == 0) return false;
    const Eigen::Vector3d v = tp - T.translation();
    for (int c = 0; c < n; ++c) {
      const NdtCell& cell = map.cell(cells[c]);
      const Eigen::Vector3d r = tp - cell.mean;
      const double e = std::exp(-0.5 * k.d2 * r.dot(cell.inv_cov * r));
      sys.add_weighted(v, cell.inv_cov, r, -k.d1 * k.d2 * e);  // weight > 0 (d1 < 0)
      sys.cost += k.d1 * e;
    }
    ++sys.inliers;
    return true;
  }
  /// NDT's score is a function of T alone (cells are looked up again), so no match is held.
  double cost(const Eigen::Isometry3d& T, const Eigen::Vector3d& p, std::size_t /*i*/, const KernelSpec& /*kernel*/) const {
    const Eigen::Vector3d tp = T * p;
    std::uint32_t cells[7];
    const int n = map.neighbours(tp, cells);
    double c = 0.0;
    for (int m = 0; m < n; ++m) {
      const NdtCell& cell = map.cell(cells[m]);
      const Eigen::Vector3d r = tp - cell.mean;
      c += k.d1 * std::exp(-0.5 * k.d2 * r.dot(cell.inv_cov * r));
    }
    return c;
  }
  static constexpr int kResidualDim = 3;
};

}  // namespace georeg::registration
