#include "registration/coarse/gnc_tls.hpp"

#include "registration/coarse/rigid_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace georeg::registration {

namespace {

// The GNC-TLS loop over any model: fit(weights, model) solves the weighted least squares,
// residual_sq(i, model) is r_i^2.
template <typename Model, typename Fit, typename ResidualSq>
GncResult gnc_tls(std::size_t n, const GncOptions& o, Model& model, const Fit& fit, const ResidualSq& residual_sq) {
  if (!(o.noise_bound > 0.0) || !(o.factor > 1.0) || o.max_iterations < 1) {
    throw std::invalid_argument("GncOptions: need noise_bound > 0, factor > 1, max_iterations >= 1");
  }
  GncResult res;
  res.weights.assign(n, 1.0);
  if (n == 0) return res;
  const double c2 = o.noise_bound * o.noise_bound;
  std::vector<double> r2(n);
  fit(res.weights, model);
  double max_r2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) max_r2 = std::max(max_r2, r2[i] = residual_sq(i, model));
  if (max_r2 <= c2) {  // every residual already inside the bound: plain least squares is the TLS optimum
    res.converged = true;
    return res;
  }
  double mu = c2 / std::max(2.0 * max_r2 - c2, 1e-300);
  double prev_cost = std::numeric_limits<double>::infinity();
  for (int it = 0; it < o.max_iterations; ++it) {
    res.iterations = it + 1;
    const double lo = mu / (mu + 1.0) * c2, hi = (mu + 1.0) / mu * c2;
    bool binary = true;
    for (std::size_t i = 0; i < n; ++i) {
      double& w = res.weights[i];
      if (r2[i] <= lo) w = 1.0;
      else if (r2[i] >= hi) w = 0.0;
      else {
        w = o.noise_bound * std::sqrt(mu * (mu + 1.0) / r2[i]) - mu;
        binary = false;
      }
    }
    fit(res.weights, model);
    double cost = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      r2[i] = residual_sq(i, model);
      cost += res.weights[i] * r2[i];
    }
    if (binary || (it > 0 && std::abs(cost - prev_cost) <= o.cost_tolerance * std::max(prev_cost, c2))) {
      res.converged = true;
      break;
    }
    prev_cost = cost;
    mu *= o.factor;
  }
  // The TLS decision itself at the final estimate.
  for (std::size_t i = 0; i < n; ++i) res.weights[i] = r2[i] <= c2 ? 1.0 : 0.0;
  return res;
}

void check_sizes(std::size_t na, std::size_t nb) {
  if (na != nb) throw std::invalid_argument("gnc_tls: " + std::to_string(na) + " vs " + std::to_string(nb) + " points");
}

}  // namespace

GncResult gnc_tls_rotation(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                           const GncOptions& options, Eigen::Matrix3d& R) {
  check_sizes(a.size(), b.size());
  R.setIdentity();
  return gnc_tls(
      a.size(), options, R,
      [&](const std::vector<double>& w, Eigen::Matrix3d& m) {
        Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
        for (std::size_t i = 0; i < a.size(); ++i)
          if (w[i] > 0.0) H.noalias() += w[i] * b[i] * a[i].transpose();
        m = rotation_from_cross_covariance(H);
      },
      [&](std::size_t i, const Eigen::Matrix3d& m) { return (b[i] - m * a[i]).squaredNorm(); });
}

GncResult gnc_tls_translation(const std::vector<Eigen::Vector3d>& t_i, const GncOptions& options, Eigen::Vector3d& t) {
  t.setZero();
  return gnc_tls(
      t_i.size(), options, t,
      [&](const std::vector<double>& w, Eigen::Vector3d& m) {
        Eigen::Vector3d s = Eigen::Vector3d::Zero();
        double ws = 0.0;
        for (std::size_t i = 0; i < t_i.size(); ++i) {
          s += w[i] * t_i[i];
          ws += w[i];
        }
        if (ws > 0.0) m = s / ws;
      },
      [&](std::size_t i, const Eigen::Vector3d& m) { return (t_i[i] - m).squaredNorm(); });
}

GncResult gnc_tls_rigid(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                        const GncOptions& options, Eigen::Isometry3d& T_b_a) {
  check_sizes(a.size(), b.size());
  T_b_a.setIdentity();
  return gnc_tls(
      a.size(), options, T_b_a,
      [&](const std::vector<double>& w, Eigen::Isometry3d& m) { fit_rigid(a.data(), b.data(), w.data(), a.size(), m); },
      [&](std::size_t i, const Eigen::Isometry3d& m) { return (b[i] - m * a[i]).squaredNorm(); });
}

}  // namespace georeg::registration
