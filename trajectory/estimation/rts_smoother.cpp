#include "trajectory/estimation/rts_smoother.hpp"

#include <Eigen/Cholesky>

#include <stdexcept>
#include <string>

namespace georeg::trajectory {

RtsResult rts_smooth(const std::vector<RtsEpoch>& epochs) {
  RtsResult r;
  const std::size_t n = epochs.size();
  if (n == 0) return r;
  const Eigen::Index m = epochs.back().x_filtered.size();
  r.x.resize(n);
  r.P.resize(n);
  r.x[n - 1] = epochs[n - 1].x_filtered;
  r.P[n - 1] = epochs[n - 1].P_filtered;
  for (std::size_t k = n - 1; k-- > 0;) {
    const RtsEpoch& e = epochs[k];
    if (e.x_filtered.size() != m || e.P_filtered.rows() != m || e.P_filtered.cols() != m || e.T_next.rows() != m ||
        e.T_next.cols() != m || e.x_predicted_next.size() != m || e.P_predicted_next.rows() != m ||
        e.P_predicted_next.cols() != m) {
      throw std::invalid_argument("rts_smooth: epoch " + std::to_string(k) + " does not have state size " +
                                  std::to_string(m) + " in every member");
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(e.P_predicted_next);
    if (llt.info() != Eigen::Success) {
      throw std::invalid_argument("rts_smooth: predicted covariance after epoch " + std::to_string(k) +
                                  " is not positive definite");
    }
    // G^T = (P-)^-1 T P+  (P- and P+ symmetric), so one Cholesky solve gives the gain.
    const Eigen::MatrixXd G = llt.solve(e.T_next * e.P_filtered).transpose();
    r.x[k] = e.x_filtered + G * (r.x[k + 1] - e.x_predicted_next);
    const Eigen::MatrixXd Ps = e.P_filtered + G * (r.P[k + 1] - e.P_predicted_next) * G.transpose();
    r.P[k] = 0.5 * (Ps + Ps.transpose());
  }
  return r;
}

}  // namespace georeg::trajectory
