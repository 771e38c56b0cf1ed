#pragma once
// Rauch-Tung-Striebel fixed-interval smoother (Rauch, Tung & Striebel 1965, "Maximum likelihood
// estimates of linear dynamic systems", AIAA J. 3(8):1445), generic over the filter that produced
// its input. Backward from the last epoch N (x^s_N = x+_N):
//   G_k   = P+_k T_k^T (P-_{k+1})^-1
//   x^s_k = x+_k + G_k (x^s_{k+1} - x-_{k+1})
//   P^s_k = P+_k + G_k (P^s_{k+1} - P-_{k+1}) G_k^T
// with T_k the transition (for an EKF: its Jacobian at x+_k) from epoch k to k + 1 and x-_{k+1},
// P-_{k+1} the prediction the filter made from epoch k. States are plain vectors: a filter with
// angles keeps them unwrapped (continuous) so that x^s - x- needs no wrapping.

#include <Eigen/Core>

#include <vector>

namespace georeg::trajectory {

/// What the forward filter kept for epoch k (the *_next members describe the step k -> k + 1 and
/// are ignored on the last epoch).
struct RtsEpoch {
  Eigen::VectorXd x_filtered;   ///< x+_k
  Eigen::MatrixXd P_filtered;   ///< P+_k
  Eigen::MatrixXd T_next;       ///< T_k (Jacobian of the transition k -> k + 1)
  Eigen::VectorXd x_predicted_next;  ///< x-_{k+1}
  Eigen::MatrixXd P_predicted_next;  ///< P-_{k+1}
};

struct RtsResult {
  std::vector<Eigen::VectorXd> x;  ///< smoothed states, one per epoch
  std::vector<Eigen::MatrixXd> P;  ///< smoothed covariances
};

/// Throws std::invalid_argument for mismatched sizes or a P-_{k+1} that is not positive definite
/// (naming the epoch).
RtsResult rts_smooth(const std::vector<RtsEpoch>& epochs);

}  // namespace georeg::trajectory
