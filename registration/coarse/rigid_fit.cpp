#include "registration/coarse/rigid_fit.hpp"

#include <Eigen/SVD>

#include <cstdint>

namespace georeg::registration {

Eigen::Matrix3d rotation_from_cross_covariance(const Eigen::Matrix3d& H) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // Umeyama eq. 39: S = diag(1, 1, det(U V^T)) turns a reflection into the nearest rotation.
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;
  return svd.matrixU() * S * svd.matrixV().transpose();
}

namespace {
// Two passes (means, then centred sums) keep precision when coordinates are large.
template <typename Index, typename Weight>
bool fit(const Eigen::Vector3d* a, const Eigen::Vector3d* b, std::size_t n, const Index& at,
         const Weight& weight, Eigen::Isometry3d& T) {
  double wsum = 0.0;
  Eigen::Vector3d ma = Eigen::Vector3d::Zero(), mb = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const double w = weight(k);
    wsum += w;
    ma += w * a[at(k)];
    mb += w * b[at(k)];
  }
  if (!(wsum > 0.0)) return false;
  ma /= wsum;
  mb /= wsum;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const double w = weight(k);
    if (w == 0.0) continue;
    H.noalias() += w * (b[at(k)] - mb) * (a[at(k)] - ma).transpose();
  }
  T = Eigen::Isometry3d::Identity();
  T.linear() = rotation_from_cross_covariance(H);
  T.translation() = mb - T.linear() * ma;
  return true;
}
}  // namespace

bool fit_rigid(const Eigen::Vector3d* a, const Eigen::Vector3d* b, const double* w, std::size_t n,
               Eigen::Isometry3d& T_b_a) {
  return fit(a, b, n, [](std::size_t k) { return k; },
             [w](std::size_t k) { return w ? w[k] : 1.0; }, T_b_a);
}

bool fit_rigid_indexed(const Eigen::Vector3d* a, const Eigen::Vector3d* b, const std::uint32_t* idx,
                       std::size_t count, Eigen::Isometry3d& T_b_a) {
  return fit(a, b, count, [idx](std::size_t k) { return idx[k]; }, [](std::size_t) { return 1.0; }, T_b_a);
}

}  // namespace georeg::registration
