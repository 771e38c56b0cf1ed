#include "trajectory/estimation/kalman_update.hpp"

#include "core/distributions.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <utility>

namespace georeg::trajectory {

namespace {

// Quantiles cost a root search each; filters call this at 100+ Hz with a handful of (alpha, dof)
// pairs, so each thread remembers the ones it has used (no locking, results identical).
double cached_chi_square_quantile(double p, std::size_t dof) {
  thread_local std::map<std::pair<double, std::size_t>, double> cache;
  const auto key = std::make_pair(p, dof);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, chi_square_quantile(p, static_cast<double>(dof))).first;
  return it->second;
}

double cached_lambda0(double alpha, double power) {
  thread_local std::map<std::pair<double, double>, double> cache;
  const auto key = std::make_pair(alpha, power);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, noncentrality_for_power(alpha, power, 1.0)).first;
  return it->second;
}

[[noreturn]] void bad(const std::string& what) { throw std::invalid_argument("tested_update: " + what); }

std::string dims(Eigen::Index r, Eigen::Index c) { return std::to_string(r) + " x " + std::to_string(c); }

/// Test figures of one round on the kept observations `keep` (indices into d).
struct Round {
  double statistic = 0.0;
  Eigen::VectorXd w;        ///< per kept observation
  Eigen::VectorXd qinv_ii;  ///< diagonal of Q_dd^-1 (kept subset), for the MDB
};

Round test_round(const Eigen::MatrixXd& Qdd_all, const Eigen::VectorXd& d_all, const std::vector<Eigen::Index>& keep) {
  const Eigen::Index k = static_cast<Eigen::Index>(keep.size());
  Eigen::MatrixXd Qdd(k, k);
  Eigen::VectorXd d(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    d(i) = d_all(keep[i]);
    for (Eigen::Index j = 0; j < k; ++j) Qdd(i, j) = Qdd_all(keep[i], keep[j]);
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(Qdd);
  if (llt.info() != Eigen::Success) bad("Q_dd = H P H^T + R is not positive definite");
  const Eigen::MatrixXd Qinv = llt.solve(Eigen::MatrixXd::Identity(k, k));
  const Eigen::VectorXd Qinv_d = Qinv * d;
  Round r;
  r.statistic = d.dot(Qinv_d);  // Teunissen (2009) eq. 4.7: T = d^T Q_dd^-1 d
  r.qinv_ii = Qinv.diagonal();
  // w_i = c_i^T Q_dd^-1 d / sqrt(c_i^T Q_dd^-1 c_i) (Baarda 1968; Teunissen 2009 eq. 4.20)
  r.w = Qinv_d.array() / r.qinv_ii.array().sqrt();
  return r;
}

/// Refuses mismatched sizes, non-finite values and test levels outside (0, 1).
void require_valid_inputs(const Eigen::Ref<Eigen::VectorXd>& x, const Eigen::Ref<Eigen::MatrixXd>& P,
                          const Eigen::VectorXd& d, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R,
                          const TestLevels& levels) {
  const Eigen::Index m = x.size(), n = d.size();
  if (n == 0) bad("no observations (innovation of size 0)");
  if (P.rows() != m || P.cols() != m) bad("P is " + dims(P.rows(), P.cols()) + ", expected " + dims(m, m));
  if (H.rows() != n || H.cols() != m) bad("H is " + dims(H.rows(), H.cols()) + ", expected " + dims(n, m));
  if (R.rows() != n || R.cols() != n) bad("R is " + dims(R.rows(), R.cols()) + ", expected " + dims(n, n));
  if (!d.allFinite() || !H.allFinite() || !R.allFinite() || !x.allFinite() || !P.allFinite()) {
    bad("non-finite value in x, P, d, H or R");
  }
  if (!(levels.alpha_global > 0.0 && levels.alpha_global < 1.0)) bad("levels.alpha_global must be in (0, 1)");
  if (!(levels.alpha_local > 0.0 && levels.alpha_local < 1.0)) bad("levels.alpha_local must be in (0, 1)");
  if (!(levels.power > 0.0 && levels.power < 1.0)) bad("levels.power must be in (0, 1)");
}

/// The first round, on all observations `keep`: the global test, the w-tests and the MDBs into `t`.
Round global_test(const Eigen::MatrixXd& Qdd, const Eigen::VectorXd& d, const std::vector<Eigen::Index>& keep,
                  const TestLevels& levels, UpdateTest& t) {
  const Eigen::Index n = d.size();
  Round round = test_round(Qdd, d, keep);
  t.global_statistic = round.statistic;
  t.global_critical = cached_chi_square_quantile(1.0 - levels.alpha_global, t.num_observations);
  t.global_passed = t.global_statistic <= t.global_critical;
  t.w.assign(round.w.data(), round.w.data() + n);
  // MDB_i = sqrt(lambda0 / (c_i^T Q_dd^-1 c_i)) (Baarda 1968; Teunissen 2009 eq. 4.37), 1-D lambda0.
  const double lambda0 = cached_lambda0(levels.alpha_local, levels.power);
  t.mdb.resize(t.num_observations);
  for (Eigen::Index i = 0; i < n; ++i) t.mdb[i] = std::sqrt(lambda0 / round.qinv_ii(i));
  return round;
}

/// Iterated data snooping from the first round `round`: exclude the largest |w| beyond its critical
/// value while the global test on the remaining observations fails (identification + adaptation by
/// exclusion). Removes the excluded ones from `keep`; the final test goes into `t`.
void data_snooping(const Eigen::MatrixXd& Qdd, const Eigen::VectorXd& d, const TestLevels& levels, Round round,
                   std::vector<Eigen::Index>& keep, UpdateTest& t) {
  const std::size_t max_exclusions = levels.max_exclusions == 0 ? t.num_observations - 1 : levels.max_exclusions;
  double statistic = round.statistic, critical = t.global_critical;
  while (levels.snooping && statistic > critical && t.num_excluded < max_exclusions) {
    Eigen::Index worst = 0;
    round.w.cwiseAbs().maxCoeff(&worst);
    if (std::abs(round.w(worst)) <= t.w_critical) break;  // no single observation explains the failure
    t.excluded[static_cast<std::size_t>(keep[worst])] = true;
    ++t.num_excluded;
    keep.erase(keep.begin() + worst);
    if (keep.empty()) {
      statistic = critical = 0.0;
      break;
    }
    round = test_round(Qdd, d, keep);
    statistic = round.statistic;
    critical = cached_chi_square_quantile(1.0 - levels.alpha_global, keep.size());
  }
  t.dof = keep.size();
  t.final_statistic = statistic;
  t.final_critical = critical;
}

/// The update's matrices restricted to the kept observations.
struct KeptRows {
  Eigen::MatrixXd H, R, Qdd, PHt;
  Eigen::VectorXd d;
};

KeptRows kept_rows(const Eigen::VectorXd& d, const Eigen::MatrixXd& H, const Eigen::MatrixXd& R,
                   const Eigen::MatrixXd& PHt, const Eigen::MatrixXd& Qdd, const std::vector<Eigen::Index>& keep) {
  const Eigen::Index k = static_cast<Eigen::Index>(keep.size()), m = H.cols();
  KeptRows o{Eigen::MatrixXd(k, m), Eigen::MatrixXd(k, k), Eigen::MatrixXd(k, k), Eigen::MatrixXd(m, k),
             Eigen::VectorXd(k)};
  for (Eigen::Index i = 0; i < k; ++i) {
    o.H.row(i) = H.row(keep[i]);
    o.PHt.col(i) = PHt.col(keep[i]);
    o.d(i) = d(keep[i]);
    for (Eigen::Index j = 0; j < k; ++j) {
      o.R(i, j) = R(keep[i], keep[j]);
      o.Qdd(i, j) = Qdd(keep[i], keep[j]);
    }
  }
  return o;
}

/// Joseph-form update on the kept rows (Bucy & Joseph 1968): P+ = (I - K H) P- (I - K H)^T + K R K^T
/// stays symmetric positive semi-definite for any gain, unlike (I - K H) P-. Also the kept
/// observations' redundancy numbers and weighted residuals into `t`.
void joseph_update(Eigen::Ref<Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> P, const KeptRows& kept,
                   const std::vector<Eigen::Index>& keep, UpdateTest& t) {
  const Eigen::Index m = x.size(), k = static_cast<Eigen::Index>(keep.size());
  const Eigen::LLT<Eigen::MatrixXd> llt(kept.Qdd);
  const Eigen::MatrixXd K = llt.solve(kept.PHt.transpose()).transpose();  // K = P- H^T Q_dd^-1
  const Eigen::MatrixXd RQinv = llt.solve(kept.R).transpose();            // R Q_dd^-1 (both symmetric)
  const Eigen::VectorXd Qinv_d = llt.solve(kept.d);                       // = R^-1 v
  const Eigen::VectorXd v = kept.R * Qinv_d;
  for (Eigen::Index i = 0; i < k; ++i) {
    t.redundancy[static_cast<std::size_t>(keep[i])] = RQinv(i, i);
    t.weighted_residual[static_cast<std::size_t>(keep[i])] = v(i) * Qinv_d(i);
  }
  x += K * kept.d;
  const Eigen::MatrixXd IKH = Eigen::MatrixXd::Identity(m, m) - K * kept.H;
  const Eigen::MatrixXd Pp = IKH * P * IKH.transpose() + K * kept.R * K.transpose();
  P = 0.5 * (Pp + Pp.transpose());
}

}  // namespace

UpdateTest tested_update(Eigen::Ref<Eigen::VectorXd> x, Eigen::Ref<Eigen::MatrixXd> P, const Eigen::VectorXd& d,
                         const Eigen::MatrixXd& H, const Eigen::MatrixXd& R, const TestLevels& levels) {
  require_valid_inputs(x, P, d, H, R, levels);
  const Eigen::Index n = d.size();

  const Eigen::MatrixXd PHt = P * H.transpose();
  const Eigen::MatrixXd Qdd = H * PHt + R;  // covariance of the innovation under H0

  UpdateTest t;
  t.num_observations = static_cast<std::size_t>(n);
  t.w_critical = normal_quantile(1.0 - 0.5 * levels.alpha_local);
  t.excluded.assign(t.num_observations, false);

  std::vector<Eigen::Index> keep(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) keep[i] = i;
  Round round = global_test(Qdd, d, keep, levels, t);
  data_snooping(Qdd, d, levels, std::move(round), keep, t);
  t.redundancy.assign(t.num_observations, 0.0);
  t.weighted_residual.assign(t.num_observations, 0.0);
  if (keep.empty()) return t;  // every observation excluded: x and P untouched

  joseph_update(x, P, kept_rows(d, H, R, PHt, Qdd, keep), keep, t);
  t.updated = true;
  return t;
}

}  // namespace georeg::trajectory
