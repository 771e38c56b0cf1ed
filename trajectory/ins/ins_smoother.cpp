#include "trajectory/ins/ins_smoother.hpp"

#include <Eigen/Cholesky>

#include <stdexcept>
#include <vector>

namespace georeg::trajectory {

using namespace ins;

void smooth_ins(InsSolution& solution, const InsOptions& options) {
  auto& epochs = solution.epochs;
  if (epochs.size() < 2) return;
  // States with variance at the first epoch take part; fixed ones have exactly zero rows.
  std::vector<int> active;
  for (int k = 0; k < kNumStates; ++k)
    if (epochs.front().P(k, k) > 0.0) active.push_back(k);
  const Eigen::Index n = static_cast<Eigen::Index>(active.size());
  auto sub = [&](const StateMatrix& M) {
    Eigen::MatrixXd S(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) S(i, j) = M(active[i], active[j]);
    return S;
  };
  auto sub_vec = [&](const StateVector& v) {
    Eigen::VectorXd s(n);
    for (Eigen::Index i = 0; i < n; ++i) s(i) = v(active[i]);
    return s;
  };

  Eigen::MatrixXd P_s = sub(epochs.back().P);  // smoothed covariance of epoch k+1
  Eigen::VectorXd e_next = Eigen::VectorXd::Zero(n);  // smoothed error of k+1 relative to x+_{k+1}
  epochs.back().smoothed = true;
  for (std::size_t k = epochs.size() - 1; k-- > 0;) {
    const InsEpoch& next = epochs[k + 1];
    InsEpoch& cur = epochs[k];
    const Eigen::MatrixXd Phi = sub(next.Phi);
    const Eigen::MatrixXd P_plus = sub(cur.P);
    const Eigen::MatrixXd P_minus =
        Phi * P_plus * Phi.transpose() + sub(ins_process_noise(options, next.dt_s) * next.noise_factor);
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(P_minus);
    if (ldlt.info() != Eigen::Success)
      throw std::runtime_error("ins smoother: predicted covariance not positive definite at epoch " +
                               std::to_string(k + 1));
    // A = P+ Phi^T P-^-1  <=>  A^T = P-^-1 Phi P+ (both symmetric).
    const Eigen::MatrixXd A = ldlt.solve(Phi * P_plus).transpose();
    const Eigen::VectorXd e = A * (sub_vec(next.correction) + e_next);
    const Eigen::MatrixXd P_k = P_plus + A * (P_s - P_minus) * A.transpose();
    StateVector e_full = StateVector::Zero();
    for (Eigen::Index i = 0; i < n; ++i) e_full(active[i]) = e(i);
    cur.nominal.correct(e_full);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) cur.P(active[i], active[j]) = 0.5 * (P_k(i, j) + P_k(j, i));
    cur.smoothed = true;
    P_s = sub(cur.P);
    e_next = e;
  }
}

}  // namespace georeg::trajectory
