#pragma once
// Graduated non-convexity with a truncated-least-squares cost (Yang, Antonante, Tzoumas & Carlone
// 2020, "Graduated Non-Convexity for Robust Spatial Perception: From Non-Minimal Solvers to Global
// Outlier Rejection", RA-L): minimise sum_i min(r_i^2, c^2) through the surrogates
//   rho_mu(r) = r^2 (r^2 <= mu/(mu+1) c^2),  c^2 (r^2 >= (mu+1)/mu c^2),
//               2 c |r| sqrt(mu(mu+1)) - mu (c^2 + r^2) between,
// convex for mu -> 0 and equal to TLS for mu -> infinity; mu grows by `factor` per step. Each step alternates a weighted least-squares solve (closed form here: Horn /
// Umeyama, rigid_fit.hpp) with the TLS weight update of eq. 14:
//   w = 1 if r^2 <= mu/(mu+1) c^2,  w = 0 if r^2 >= (mu+1)/mu c^2,  else w = c sqrt(mu(mu+1))/|r| - mu.
// mu starts at c^2 / (2 max r^2 - c^2) (sec. V-B); iterations stop when the weights are binary or
// the weighted cost no longer changes.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <vector>

namespace georeg::registration {

struct GncOptions {
  double noise_bound = 0.1;  ///< c: residual norm bound of an inlier (units of the residual, > 0)
  double factor = 1.4;       ///< mu growth per step (> 1)
  int max_iterations = 100;
  double cost_tolerance = 1e-9;  ///< relative change of the weighted cost that ends the iterations
};

struct GncResult {
  std::vector<double> weights;  ///< final decision: 1 if the residual is within noise_bound, else 0
  int iterations = 0;
  bool converged = false;       ///< weights became binary or the cost stalled before max_iterations
};

/// Rotation R with b_i ~ R a_i for translation-free vectors (TEASER's translation-invariant
/// measurements: differences of two correspondences).
GncResult gnc_tls_rotation(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                           const GncOptions& options, Eigen::Matrix3d& R);

/// Translation t with t_i ~ t (t_i = b_i - R a_i once R is known).
GncResult gnc_tls_translation(const std::vector<Eigen::Vector3d>& t_i, const GncOptions& options,
                              Eigen::Vector3d& t);

/// Rotation and translation together, b_i ~ R a_i + t, one weighted Horn fit per step.
GncResult gnc_tls_rigid(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                        const GncOptions& options, Eigen::Isometry3d& T_b_a);

}  // namespace georeg::registration
