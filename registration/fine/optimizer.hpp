#pragma once
// The iteration loop shared by every fine method: Gauss-Newton or Levenberg-Marquardt over one
// factor type on SE(3), with the coarse-to-fine gate, acceptance on fixed correspondences, cycle
// detection and the termination rules of docs/registration.md (items 9-11). A factor provides
// add(T, p, i, max_sq, kernel, sys) (linearise with a fresh correspondence) and
// cost(T, p, i, kernel) (cost with that correspondence held).

#include "core/se3.hpp"
#include "registration/factors/linear_system.hpp"
#include "registration/fine/reduction.hpp"
#include "registration/fine/registration.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace georeg::registration {

namespace detail {

/// Poses of the recent iterations at the final gate, with the cost at each.
using RecentPoses = std::vector<std::pair<Eigen::Isometry3d, double>>;

/// Solves the (damped) normal equations of `current` for `delta`, raising lambda until the step
/// lowers the cost of the same correspondences (at most 12 trials; undamped, the first finite step
/// is taken). False when no step is accepted.
template <typename CostAt>
inline bool damped_step(const LinearSystem& current, const Eigen::Isometry3d& T, bool damped, const CostAt& cost_at,
                        double& lambda, Vector6d& delta) {
  for (int trial = 0; trial < 12; ++trial) {
    Matrix6d A = current.H;
    A.diagonal() += (damped ? lambda : 1e-12) * current.H.diagonal().cwiseMax(1e-12);
    delta = -A.ldlt().solve(current.b);
    if (!delta.allFinite()) break;
    if (!damped || cost_at(T * se3_exp(delta)) <= current.cost) {
      lambda = std::max(lambda * 0.1, 1e-12);
      return true;
    }
    lambda *= 10.0;
  }
  return false;
}

/// Index of the first recent pose equal to T within rotation_eps and translation_eps (the start
/// of a cycle), or recent.size() when T is new.
inline std::size_t recurrence(const RecentPoses& recent, const Eigen::Isometry3d& T, const RegistrationOptions& opt) {
  for (std::size_t m = 0; m < recent.size(); ++m) {
    const Eigen::Isometry3d d = recent[m].first.inverse() * T;
    if (Eigen::AngleAxisd(d.linear()).angle() < opt.rotation_eps && d.translation().norm() < opt.translation_eps) {
      return m;
    }
  }
  return recent.size();
}

/// Index of the lowest-cost recent pose from `start` on (the first of equal costs).
inline std::size_t lowest_cost(const RecentPoses& recent, std::size_t start) {
  std::size_t best = start;
  for (std::size_t m = start; m < recent.size(); ++m) {
    if (recent[m].second < recent[best].second) best = m;
  }
  return best;
}

}  // namespace detail

/// Gauss-Newton / Levenberg-Marquardt over one factor type. Each iteration linearises with fresh
/// correspondences at the current gate; a damped step is accepted if it lowers the cost of those
/// same correspondences (the objective the step was computed for), so acceptance stays meaningful
/// while correspondences and the gate change between iterations.
template <typename Factor>
inline Eigen::Isometry3d optimise(const Factor& factor, const std::vector<Eigen::Vector3d>& source,
                           Eigen::Isometry3d T, const RegistrationOptions& opt, bool use_gate_schedule,
                           RegistrationResult& result, LinearSystem& final_system,
                           const IterationCallback& on_iteration) {
  BlockReducer reducer(source.size(), opt.threads);
  const double final_gate = opt.max_correspondence_distance;
  double gate = use_gate_schedule ? final_gate * opt.initial_gate_factor : final_gate;
  auto linearize = [&](const Eigen::Isometry3d& pose, double g) {
    const double max_sq = g * g;
    LinearSystem sys = reducer.reduce([&](std::size_t i, LinearSystem& s) {
      factor.add(pose, source[i], i, max_sq, opt.kernel, s);
    });
    sys.to_right_perturbation(pose.linear());
    return sys;
  };
  auto cost_at = [&](const Eigen::Isometry3d& pose) {
    return reducer.sum([&](std::size_t i) { return factor.cost(pose, source[i], i, opt.kernel); });
  };

  LinearSystem current = linearize(T, gate);
  const bool damped = opt.optimizer == Optimizer::LevenbergMarquardt;
  // Re-association can make plane and GICP iterations cycle between correspondence sets (the
  // nearest point is not the one of least plane or Mahalanobis distance), so a pose recurs. Recent
  // poses at the final gate are kept; when the new pose equals one of them to the eps, the cycle's
  // lowest-cost pose ends the level.
  constexpr std::size_t kCycleMemory = 8;
  detail::RecentPoses recent;
  double lambda = 1e-6;
  result.termination = Termination::MaxIterations;
  int it = 0;
  for (; it < opt.max_iterations; ++it) {
    if (current.inliers < 6) {
      result.termination = Termination::TooFewCorrespondences;
      break;
    }
    if (on_iteration) on_iteration(it, gate, current.cost, current.inliers);

    Vector6d delta = Vector6d::Zero();
    if (!detail::damped_step(current, T, damped, cost_at, lambda, delta)) {
      // No damped step lowers the cost of the current correspondences: T is stationary for them.
      result.termination = gate <= final_gate ? Termination::Converged : Termination::MaxIterations;
      if (gate <= final_gate) {
        ++it;
        break;
      }
      delta.setZero();
    }
    T = T * se3_exp(delta);
    const bool at_final_gate = gate <= final_gate;
    gate = std::max(final_gate, gate * opt.gate_decay);
    current = linearize(T, gate);
    if (at_final_gate && delta.head<3>().norm() < opt.rotation_eps && delta.tail<3>().norm() < opt.translation_eps) {
      result.termination = Termination::Converged;
      ++it;
      break;
    }
    if (gate <= final_gate && current.inliers >= 6) {
      const std::size_t cycle_start = detail::recurrence(recent, T, opt);
      if (cycle_start < recent.size()) {
        const std::size_t best = detail::lowest_cost(recent, cycle_start);
        if (recent[best].second < current.cost) {
          T = recent[best].first;
          current = linearize(T, gate);
        }
        result.termination = Termination::Converged;
        ++it;
        break;
      }
      if (recent.size() == kCycleMemory) recent.erase(recent.begin());
      recent.emplace_back(T, current.cost);
    }
  }
  result.iterations = it;
  result.final_cost = current.cost;
  final_system = current;
  return T;
}

}  // namespace georeg::registration
