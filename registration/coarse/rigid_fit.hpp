#pragma once
// Closed-form rigid transform between corresponding point sets: the weighted least-squares
// minimiser of sum_i w_i |b_i - (R a_i + t)|^2 (Horn 1987, with the SVD form and the reflection
// guard of Umeyama 1991, eq. 39-41; Arun et al. 1987). Used inside RANSAC (3-point minimal fits),
// GNC-TLS (one weighted fit per GNC step) and target-based alignment.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>

namespace georeg::registration {

/// Rotation R (proper, det +1) maximising sum_i w_i b_i^T R a_i for translation-free vectors
/// (Umeyama 1991 eq. 39-41 with the centred covariance replaced by `H` = sum_i w_i b_i a_i^T).
Eigen::Matrix3d rotation_from_cross_covariance(const Eigen::Matrix3d& H);

/// T with b ~ T a from pairs (a[i], b[i]), i < n, weights w (nullptr = all 1). Returns false if the
/// total weight is not positive; a rank-deficient configuration (collinear points) still returns
/// the minimum-norm SVD solution, the caller judges geometry.
bool fit_rigid(const Eigen::Vector3d* a, const Eigen::Vector3d* b, const double* w, std::size_t n,
               Eigen::Isometry3d& T_b_a);

/// As fit_rigid over the pairs (a[idx[k]], b[idx[k]]), k < count, unit weights.
bool fit_rigid_indexed(const Eigen::Vector3d* a, const Eigen::Vector3d* b, const std::uint32_t* idx,
                       std::size_t count, Eigen::Isometry3d& T_b_a);

}  // namespace georeg::registration
