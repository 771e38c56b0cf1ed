#include "registration/targets/target_alignment.hpp"

#include "core/constants.hpp"
#include "core/options.hpp"
#include "core/se3.hpp"
#include "registration/coarse/rigid_fit.hpp"
#include "core/distributions.hpp"

#include <ceres/ceres.h>
#include <ceres/gradient_checker.h>
#include <ceres/rotation.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <limits>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

namespace georeg::registration {

namespace {

constexpr const char* kAxis[] = {"x", "y", "z"};

/// The whitened misclosure of one pair, S (s Exp(dtheta) R_hat a + t - b), with S^T S = Sigma_f^-1
/// held fixed within one reweighting round. Parameters: dtheta [3] (left increment to R_hat, so
/// the tangent of the statistics is the solver's own), t [3], s [1].
struct TargetCost {
  TargetCost(const Eigen::Vector3d& Ra, const Eigen::Vector3d& b, const Eigen::Matrix3d& sqrt_information)
      : Ra_(Ra), b_(b), S_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* dtheta, const T* t, const T* s, T* residual) const {
    const T q[3] = {T(Ra_.x()), T(Ra_.y()), T(Ra_.z())};
    T p[3];
    ceres::AngleAxisRotatePoint(dtheta, q, p);  // exact derivative at dtheta = 0 (first-order branch)
    T f[3];
    for (int k = 0; k < 3; ++k) f[k] = s[0] * p[k] + t[k] - T(b_[k]);
    for (int r = 0; r < 3; ++r) residual[r] = T(S_(r, 0)) * f[0] + T(S_(r, 1)) * f[1] + T(S_(r, 2)) * f[2];
    return true;
  }

  static ceres::CostFunction* create(const Eigen::Vector3d& Ra, const Eigen::Vector3d& b, const Eigen::Matrix3d& S) {
    return new ceres::AutoDiffCostFunction<TargetCost, 3, 3, 3, 1>(new TargetCost(Ra, b, S));
  }

  Eigen::Vector3d Ra_, b_;
  Eigen::Matrix3d S_;
};

/// Sigma_f = s^2 R Sigma_a R^T + Sigma_b: first-order propagation of both centres' covariances
/// into the misclosure (the Gauss-Helmert model linearised into a Gauss-Markov one, Förstner &
/// Wrobel 2016 ch. 4), evaluated at the current estimate.
Eigen::Matrix3d misclosure_covariance(const TargetPair& p, const Eigen::Matrix3d& R, double s) {
  return s * s * R * p.source.covariance * R.transpose() + p.target.covariance;
}

/// S with S^T S = Sigma^-1 (S = L^-1 for Sigma = L L^T).
Eigen::Matrix3d sqrt_information(const Eigen::Matrix3d& Sigma) {
  const Eigen::LLT<Eigen::Matrix3d> llt(Sigma);
  return llt.matrixL().solve(Eigen::Matrix3d::Identity());
}

void check_observation(const TargetObservation& o, const char* side) {
  const std::string who = std::string(side) + " target " + std::to_string(o.id);
  if (!o.centre.allFinite()) throw std::invalid_argument(who + ": centre is not finite");
  const Eigen::Matrix3d& C = o.covariance;
  if (!C.allFinite() || (C - C.transpose()).norm() > 1e-9 * C.norm()) {
    throw std::invalid_argument(who + ": covariance is not finite and symmetric");
  }
  if (Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(C).eigenvalues().minCoeff() <= 0.0) {
    throw std::invalid_argument(who + ": covariance is not positive definite");
  }
}

/// The pairs of one round in coordinates reduced by the weighted centroids.
struct Reduced {
  std::vector<std::size_t> index;  // into the input pairs
  std::vector<Eigen::Vector3d> a, b;
  std::vector<double> weight;      // scalar weights of the closed-form start and the centroids
  Eigen::Vector3d a0 = Eigen::Vector3d::Zero(), b0 = Eigen::Vector3d::Zero();
  double spread = 1.0;             // RMS distance of the reduced source centres [m]
};

Reduced reduce(const std::vector<TargetPair>& pairs, const std::vector<std::size_t>& active) {
  Reduced r;
  r.index = active;
  double wsum = 0.0;
  for (std::size_t i : active) {
    // 3 / trace: the inverse mean variance, a fair scalar weight for the closed form.
    const double w = 3.0 / (pairs[i].source.covariance.trace() + pairs[i].target.covariance.trace());
    r.weight.push_back(w);
    r.a0 += w * pairs[i].source.centre;
    r.b0 += w * pairs[i].target.centre;
    wsum += w;
  }
  r.a0 /= wsum;
  r.b0 /= wsum;
  double sq = 0.0;
  for (std::size_t i : active) {
    r.a.push_back(pairs[i].source.centre - r.a0);
    r.b.push_back(pairs[i].target.centre - r.b0);
    sq += r.a.back().squaredNorm();
  }
  r.spread = std::max(std::sqrt(sq / active.size()), 1e-9);
  return r;
}

struct Estimate {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double s = 1.0;
  bool usable = false;
  int iterations = 0;
  std::string message;
};

/// Closed form: weighted Horn/Umeyama rotation (rigid_fit.hpp), Umeyama's scale (1991 eq. 42:
/// s = sum w b'^T R a' / sum w |a'|^2 for centred sets), translation from the centroids.
Estimate closed_form(const Reduced& r, bool with_scale) {
  Estimate e;
  Eigen::Isometry3d T;
  if (!fit_rigid(r.a.data(), r.b.data(), r.weight.data(), r.a.size(), T)) return e;
  e.R = T.linear();
  if (with_scale) {
    double num = 0.0, den = 0.0;
    for (std::size_t k = 0; k < r.a.size(); ++k) {
      num += r.weight[k] * r.b[k].dot(e.R * r.a[k]);
      den += r.weight[k] * r.a[k].squaredNorm();
    }
    if (den > 0.0 && num > 0.0) e.s = num / den;
  }
  e.t.setZero();  // t = b0' - s R a0', and the weighted centroids of the reduced sets are 0
  e.usable = true;
  return e;
}

/// A start a gross error cannot pull: the closed form on all active pairs and on every subset
/// leaving one out, scored on all active pairs by the truncated sum of whitened squared
/// misclosures (each capped at c^2), the best kept; returned in the coordinates of `full`. One
/// wrong correspondence among n >= 4 is thus left out of the start that wins.
Estimate robust_start(const std::vector<TargetPair>& pairs, const std::vector<std::size_t>& active, const Reduced& full,
                      bool with_scale, double c) {
  Estimate best;
  double best_score = std::numeric_limits<double>::infinity();
  for (std::size_t skip = 0; skip <= active.size(); ++skip) {  // skip == size: none left out
    std::vector<std::size_t> subset;
    for (std::size_t k = 0; k < active.size(); ++k)
      if (k != skip) subset.push_back(active[k]);
    if (subset.size() < 3) continue;
    const Reduced r = reduce(pairs, subset);
    const Estimate e = closed_form(r, with_scale);
    if (!e.usable) continue;
    const Eigen::Vector3d t_abs = e.t + r.b0 - e.s * e.R * r.a0;  // b = s R a + t_abs
    double score = 0.0;
    for (std::size_t i : active) {
      const Eigen::Vector3d v = pairs[i].target.centre - (e.s * e.R * pairs[i].source.centre + t_abs);
      score += std::min((sqrt_information(misclosure_covariance(pairs[i], e.R, e.s)) * v).squaredNorm(), c * c);
    }
    if (score < best_score) {
      best_score = score;
      best = e;
      best.t = t_abs - full.b0 + e.s * e.R * full.a0;
    }
  }
  return best;
}

/// Weighted least squares on the reduced pairs with Ceres, re-propagating Sigma_f at each round's
/// estimate until the increment vanishes.
Estimate adjust(const std::vector<TargetPair>& pairs, const Reduced& r, Estimate e, const TargetAlignmentOptions& o,
               double cauchy_scale = 0.0) {
  for (int round = 0; round < o.max_reweightings; ++round) {
    double dtheta[3] = {0.0, 0.0, 0.0};
    double t[3] = {e.t.x(), e.t.y(), e.t.z()};
    double s[1] = {e.s};
    ceres::Problem::Options problem_options;
    ceres::Problem problem(problem_options);
    for (std::size_t k = 0; k < r.a.size(); ++k) {
      const Eigen::Matrix3d S = sqrt_information(misclosure_covariance(pairs[r.index[k]], e.R, e.s));
      // Cauchy loss (scale in whitened units) for the robust first round; owned by the problem.
      ceres::LossFunction* loss = cauchy_scale > 0.0 ? new ceres::CauchyLoss(cauchy_scale) : nullptr;
      problem.AddResidualBlock(TargetCost::create(e.R * r.a[k], r.b[k], S), loss, dtheta, t, s);
    }
    if (!o.estimate_scale) problem.SetParameterBlockConstant(s);
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = o.max_solver_iterations;
    options.function_tolerance = 1e-15;
    options.gradient_tolerance = 1e-15;
    options.parameter_tolerance = 1e-14;
    options.num_threads = 1;
    options.logging_type = ceres::SILENT;
    options.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    e.iterations += static_cast<int>(summary.iterations.size());
    if (!summary.IsSolutionUsable()) {
      e.usable = false;
      e.message = "solver failed: " + summary.message;
      return e;
    }
    const Eigen::Vector3d d(dtheta[0], dtheta[1], dtheta[2]);
    const Eigen::Vector3d t_new(t[0], t[1], t[2]);
    const double step = std::max({d.norm(), (t_new - e.t).norm() / r.spread, std::abs(s[0] - e.s)});
    e.R = so3_exp(d).toRotationMatrix() * e.R;
    e.t = t_new;
    e.s = s[0];
    e.usable = true;
    // The weights change only through R and s in Sigma_f: once the estimate stops moving (relative
    // 1e-12 of the spread), another round would reproduce it.
    if (round > 0 && step < 1e-12) break;
  }
  e.message = "converged";
  return e;
}

}  // namespace

std::vector<TargetPair> pair_by_id(const std::vector<TargetObservation>& source,
                                   const std::vector<TargetObservation>& target) {
  auto unique = [](const std::vector<TargetObservation>& list, const char* side) {
    std::set<int> ids;
    for (const auto& o : list) {
      if (!ids.insert(o.id).second) {
        throw std::invalid_argument(std::string(side) + " targets: id " + std::to_string(o.id) + " repeated");
      }
    }
  };
  unique(source, "source");
  unique(target, "target");
  std::vector<TargetPair> pairs;
  for (const auto& t : target) {
    for (const auto& s : source) {
      if (s.id == t.id) pairs.push_back({s, t});
    }
  }
  return pairs;
}

void TargetAlignmentOptions::validate() const {
  if (!(alpha_w >= 0.0 && alpha_w < 1.0)) throw std::invalid_argument("alpha_w must be in [0, 1)");
  if (!(alpha_global > 0.0 && alpha_global < 1.0)) throw std::invalid_argument("alpha_global must be in (0, 1)");
  if (min_targets < 3) throw std::invalid_argument("min_targets must be >= 3");
  if (max_excluded < -1) throw std::invalid_argument("max_excluded must be >= -1");
  if (max_reweightings < 1) throw std::invalid_argument("max_reweightings must be >= 1");
  if (max_solver_iterations < 1) throw std::invalid_argument("max_solver_iterations must be >= 1");
}

Eigen::Vector3d target_misclosure(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double s,
                                  const Eigen::Vector3d& a, const Eigen::Vector3d& b, bool with_scale,
                                  Eigen::MatrixXd* jacobian) {
  const Eigen::Vector3d Ra = R * a;
  if (jacobian) {
    jacobian->setZero(3, with_scale ? 7 : 6);
    // d(Exp(dtheta) R a)/d dtheta at 0 = -[R a]_x (left perturbation).
    jacobian->leftCols<3>() = -s * skew(Ra);
    jacobian->middleCols<3>(3).setIdentity();
    if (with_scale) jacobian->col(6) = Ra;
  }
  return s * Ra + t - b;
}

double check_target_cost_jacobian(const TargetPair& pair, const Eigen::Vector3d& a0, const Eigen::Vector3d& b0,
                                  const Eigen::Matrix3d& R_hat, const Eigen::Vector3d& dtheta,
                                  const Eigen::Vector3d& t, double s) {
  const Eigen::Matrix3d S = sqrt_information(misclosure_covariance(pair, R_hat, s));
  std::unique_ptr<ceres::CostFunction> cost(
      TargetCost::create(R_hat * (pair.source.centre - a0), pair.target.centre - b0, S));
  ceres::NumericDiffOptions numeric;
  const std::vector<const ceres::Manifold*>* no_manifolds = nullptr;  // plain Euclidean blocks
  ceres::GradientChecker checker(cost.get(), no_manifolds, numeric);
  const double s_arr[1] = {s};
  const double* parameters[3] = {dtheta.data(), t.data(), s_arr};
  ceres::GradientChecker::ProbeResults results;
  checker.Probe(parameters, 1.0, &results);  // tolerance 1: we read the error, not the verdict
  return results.maximum_relative_error;
}

namespace {

/// Throws on the first pair whose centres or covariances cannot be used.
void check_pairs(const std::vector<TargetPair>& pairs) {
  for (const auto& p : pairs) {
    check_observation(p.source, "source");
    check_observation(p.target, "target");
  }
}

/// The result before the first round: a residual entry per pair (ids only), zero covariances of
/// the u unknowns and the critical |w|.
TargetAlignmentResult initial_result(const std::vector<TargetPair>& pairs, const TargetAlignmentOptions& options,
                                     int u) {
  TargetAlignmentResult res;
  res.residuals.resize(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    res.residuals[i].source_id = pairs[i].source.id;
    res.residuals[i].target_id = pairs[i].target.id;
  }
  res.covariance = Eigen::MatrixXd::Zero(u, u);
  res.covariance_a_posteriori = Eigen::MatrixXd::Zero(u, u);
  res.w_critical = options.alpha_w > 0.0 ? normal_quantile(1.0 - options.alpha_w / 2.0) : 0.0;
  return res;
}

/// One round's estimate: the start (closed form, or while `robust` the best leave-one-out one),
/// adjusted by weighted least squares (with a Cauchy loss while `robust`). False, with the
/// result's message set, when either fails.
bool estimate_round(const std::vector<TargetPair>& pairs, const std::vector<std::size_t>& active, const Reduced& r,
                    const TargetAlignmentOptions& options, bool robust, TargetAlignmentResult& res, Estimate& e) {
  e = robust ? robust_start(pairs, active, r, options.estimate_scale, res.w_critical)
             : closed_form(r, options.estimate_scale);
  if (!e.usable) {
    res.valid = false;
    res.message = "closed-form fit failed (no positive weight)";
    return false;
  }
  e = adjust(pairs, r, e, options, robust ? res.w_critical : 0.0);
  res.solver_iterations += e.iterations;
  if (!e.usable) {
    res.valid = false;
    res.message = e.message;
    return false;
  }
  return true;
}

/// The adjustment linearised at the solution, for every pair: weight P_i = Sigma_f,i^-1, design
/// matrix A_i and misclosure v_i; the normal matrix N sums the active pairs only.
struct Linearisation {
  std::vector<Eigen::Matrix3d> P;
  std::vector<Eigen::MatrixXd> A;
  std::vector<Eigen::Vector3d> v;
  Eigen::MatrixXd N;
};

Linearisation linearise(const std::vector<TargetPair>& pairs, const std::vector<std::size_t>& active,
                        const Reduced& r, const Estimate& e, bool with_scale, int u) {
  Linearisation L;
  L.P.resize(pairs.size());
  L.A.resize(pairs.size());
  L.v.resize(pairs.size());
  L.N = Eigen::MatrixXd::Zero(u, u);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    L.P[i] = misclosure_covariance(pairs[i], e.R, e.s).inverse();
    L.v[i] = target_misclosure(e.R, e.t, e.s, pairs[i].source.centre - r.a0, pairs[i].target.centre - r.b0,
                               with_scale, &L.A[i]);
  }
  for (std::size_t i : active) L.N += L.A[i].transpose() * L.P[i] * L.A[i];
  return L;
}

/// Smallest over largest eigenvalue of N made unit-free: rotation and scale columns act through
/// lever arms of the target spread, so they are scaled by it before comparing eigenvalues.
double unit_free_eigenvalue_ratio(const Eigen::MatrixXd& N, double spread, bool with_scale, int u) {
  Eigen::VectorXd D = Eigen::VectorXd::Ones(u);
  D.head<3>().setConstant(1.0 / spread);
  if (with_scale) D(6) = 1.0 / spread;
  const Eigen::MatrixXd Ns = D.asDiagonal() * N * D.asDiagonal();
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ns).eigenvalues();
  return ev.maxCoeff() > 0.0 ? ev.minCoeff() / ev.maxCoeff() : 0.0;
}

/// Every pair's residual, its standard deviations, w-tests and redundancy numbers, and v^T P v
/// over the active (used) pairs.
void test_residuals(const Linearisation& L, const Eigen::MatrixXd& Qxx, const std::vector<std::size_t>& active,
                    TargetAlignmentResult& res) {
  std::vector<char> used(L.v.size(), 0);
  for (std::size_t i : active) used[i] = 1;
  res.vtpv = 0.0;
  for (std::size_t i = 0; i < L.v.size(); ++i) {
    TargetResidual& tr = res.residuals[i];
    const Eigen::Matrix3d& P = L.P[i];
    const Eigen::Vector3d& v = L.v[i];
    tr.used = used[i];
    tr.residual = v;
    const Eigen::Matrix3d AQA = L.A[i] * Qxx * L.A[i].transpose();
    const Eigen::Matrix3d Qll = P.inverse();
    // Used: Q_vv = Q_ll - A Q_xx A^T. Excluded: v is a prediction error, Q = Q_ll + A Q_xx A^T.
    const Eigen::Matrix3d Q = used[i] ? Eigen::Matrix3d(Qll - AQA) : Eigen::Matrix3d(Qll + AQA);
    const Eigen::Matrix3d QP = Q * P;
    for (int k = 0; k < 3; ++k) {
      const double q = std::max(Q(k, k), 0.0);
      tr.sigma[k] = std::sqrt(q);
      // A residual with (almost) no redundancy cannot be tested: sigma_v -> 0, w undefined.
      tr.w[k] = q > 1e-12 * Qll(k, k) ? v[k] / tr.sigma[k] : 0.0;
      tr.redundancy[k] = used[i] ? QP(k, k) : 0.0;
    }
    if (used[i]) res.vtpv += v.dot(P * v);
  }
}

/// sigma0, the a priori and a posteriori covariances, and the two-sided chi-square test of v^T P v.
void global_test(const Eigen::MatrixXd& Qxx, double alpha_global, TargetAlignmentResult& res) {
  res.sigma0 = res.redundancy > 0 ? std::sqrt(res.vtpv / res.redundancy) : 0.0;
  res.covariance = Qxx;
  res.covariance_a_posteriori = res.sigma0 * res.sigma0 * Qxx;
  if (res.redundancy > 0) {
    res.global_lower = chi_square_quantile(alpha_global / 2.0, res.redundancy);
    res.global_upper = chi_square_quantile(1.0 - alpha_global / 2.0, res.redundancy);
    res.global_test_passed = res.vtpv >= res.global_lower && res.vtpv <= res.global_upper;
  } else {
    res.global_lower = res.global_upper = 0.0;
    res.global_test_passed = false;
  }
}

/// The estimate in the input coordinates: b = s R a + t + b0 - s R a0.
void set_transformation(const Estimate& e, const Reduced& r, TargetAlignmentResult& res) {
  res.origin = r.b0;
  res.scale = e.s;
  res.T_target_source.setIdentity();
  res.T_target_source.linear() = e.R;
  res.T_target_source.translation() = e.t + r.b0 - e.s * e.R * r.a0;
}

/// The largest |w| among the used targets, with its pair and axis.
struct LargestW {
  std::size_t pair;
  int axis;
  double abs_w;
};

LargestW largest_w(const TargetAlignmentResult& res, const std::vector<std::size_t>& active) {
  std::size_t worst = active.front();
  int axis = 0;
  double wmax = -1.0;
  for (std::size_t i : active) {
    for (int k = 0; k < 3; ++k) {
      if (std::abs(res.residuals[i].w[k]) > wmax) {
        wmax = std::abs(res.residuals[i].w[k]);
        worst = i;
        axis = k;
      }
    }
  }
  return {worst, axis, wmax};
}

/// The record of excluding the target of the largest |w| in `round`, with the reason in words.
ExcludedTarget exclusion(const std::vector<TargetPair>& pairs, const TargetAlignmentResult& res,
                         const LargestW& largest, int round, double alpha_w) {
  const std::size_t worst = largest.pair;
  const int axis = largest.axis;
  ExcludedTarget x;
  x.source_id = pairs[worst].source.id;
  x.target_id = pairs[worst].target.id;
  x.round = round;
  x.axis = axis;
  x.w = res.residuals[worst].w[axis];
  x.critical = res.w_critical;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "target %d (source id %d): largest standardised residual |w| = %.2f (%s, v = %.4f m, sigma_v = %.4f m) "
                "> %.2f (alpha %g) in round %d",
                x.target_id, x.source_id, std::abs(x.w), kAxis[axis], res.residuals[worst].residual[axis],
                res.residuals[worst].sigma[axis], x.critical, alpha_w, round);
  x.reason = buf;
  return x;
}

/// The closing message: targets used and excluded, sigma0 and the global test.
std::string summary_message(const TargetAlignmentResult& res, std::size_t num_pairs) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%zu of %zu targets used, %zu excluded; sigma0 %.3f (redundancy %d), global test %s%s",
                res.num_used, num_pairs, res.excluded.size(), res.sigma0, res.redundancy,
                res.redundancy > 0 ? (res.global_test_passed ? "passed" : "failed") : "not testable",
                res.outliers_remaining ? "; outliers remain (too few targets to exclude more)" : "");
  return buf;
}

}  // namespace

TargetAlignmentResult align_targets(const std::vector<TargetPair>& pairs, const TargetAlignmentOptions& options) {
  validate_as("TargetAlignmentOptions", options);
  check_pairs(pairs);
  const int u = options.estimate_scale ? 7 : 6;
  TargetAlignmentResult res = initial_result(pairs, options, u);
  if (pairs.size() < 3) {
    res.message = std::to_string(pairs.size()) + " target pairs, at least 3 needed";
    return res;
  }

  std::vector<std::size_t> active(pairs.size());
  for (std::size_t i = 0; i < pairs.size(); ++i) active[i] = i;

  // Robust rounds first: least squares is pulled by a gross outlier (a wrong correspondence
  // metres off) until the largest standardised residual lands on a good target (swamping), more so
  // with the unequal covariances real detections have. While `robust`, the estimate starts from
  // the best leave-one-out closed form and uses a Cauchy loss, so the w-tests computed at it point
  // at the outlier; once a robust round finds no outlier, plain least squares takes over and the
  // final estimate, covariance and tests are the ordinary adjustment's.
  bool robust = options.alpha_w > 0.0 && active.size() >= 4;
  for (int round = 0;; ++round) {
    res.rounds = round + 1;
    const Reduced r = reduce(pairs, active);
    Estimate e;
    if (!estimate_round(pairs, active, r, options, robust, res, e)) return res;

    // Normal matrix N = sum A_i^T P_i A_i at the solution, P_i = Sigma_f,i^-1.
    const Linearisation L = linearise(pairs, active, r, e, options.estimate_scale, u);
    res.min_eigenvalue_ratio = unit_free_eigenvalue_ratio(L.N, r.spread, options.estimate_scale, u);
    if (!(res.min_eigenvalue_ratio > 1e-9)) {
      res.valid = false;
      res.message = "degenerate target geometry (collinear or coincident targets): eigenvalue ratio " +
                    std::to_string(res.min_eigenvalue_ratio);
      return res;
    }
    const Eigen::MatrixXd Qxx = L.N.inverse();

    res.num_used = active.size();
    res.redundancy = 3 * static_cast<int>(active.size()) - u;
    test_residuals(L, Qxx, active, res);
    global_test(Qxx, options.alpha_global, res);
    set_transformation(e, r, res);
    res.valid = true;

    // Iterated data snooping (Baarda 1968): the largest |w| among the used targets.
    res.outliers_remaining = false;
    if (options.alpha_w <= 0.0 || res.redundancy <= 0) break;
    const LargestW worst = largest_w(res, active);
    const bool may_exclude =
        static_cast<int>(active.size()) - 1 >= options.min_targets &&
        (options.max_excluded < 0 || static_cast<int>(res.excluded.size()) < options.max_excluded);
    if (worst.abs_w <= res.w_critical || !may_exclude) {
      if (robust) {  // the same active set once more, by plain least squares
        robust = false;
        continue;
      }
      res.outliers_remaining = worst.abs_w > res.w_critical;
      break;
    }
    res.excluded.push_back(exclusion(pairs, res, worst, round, options.alpha_w));
    active.erase(std::find(active.begin(), active.end(), worst.pair));
  }

  res.message = summary_message(res, pairs.size());
  return res;
}

std::string TargetAlignmentResult::brief_report() const {
  if (!valid) return "invalid: " + message;
  char buf[160];
  std::snprintf(buf, sizeof buf, "rotation %.5f deg, translation %.4f m%s; ",
                Eigen::AngleAxisd(T_target_source.linear()).angle() * 180.0 / kPi, T_target_source.translation().norm(),
                scale != 1.0 ? (", scale " + std::to_string(scale)).c_str() : "");
  return buf + message;
}

}  // namespace georeg::registration
