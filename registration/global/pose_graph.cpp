#include "registration/global/pose_graph.hpp"

#include "core/options.hpp"
#include "core/se3.hpp"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <cmath>
#include <stdexcept>

namespace georeg::registration {

void PoseGraphOptions::validate() const {
  if (max_iterations < 1) throw std::invalid_argument("max_iterations must be >= 1");
  if (!(step_eps > 0.0) || !std::isfinite(step_eps)) throw std::invalid_argument("step_eps must be > 0");
}

void pose_graph_edge_residual(const Eigen::Isometry3d& T_i, const Eigen::Isometry3d& T_j,
                              const Eigen::Isometry3d& T_i_j, Vector6d& e, Matrix6d& J_i, Matrix6d& J_j) {
  e = se3_log(T_i_j.inverse() * T_i.inverse() * T_j);
  const Matrix6d Jr_inv = se3_right_jacobian_inverse(e);
  J_j = Jr_inv;
  J_i = -Jr_inv * se3_adjoint(T_j.inverse() * T_i);
}

void pose_graph_prior_residual(const Eigen::Isometry3d& T_i, const Eigen::Isometry3d& P_i, Vector6d& e,
                               Matrix6d& J_i) {
  e = se3_log(P_i.inverse() * T_i);
  J_i = se3_right_jacobian_inverse(e);
}

namespace {

using Triplets = std::vector<Eigen::Triplet<double>>;

void add_block(Triplets& t, std::size_t r, std::size_t c, const Matrix6d& B) {
  for (int a = 0; a < 6; ++a) {
    for (int b = 0; b < 6; ++b) {
      if (B(a, b) != 0.0) t.emplace_back(static_cast<int>(6 * r + a), static_cast<int>(6 * c + b), B(a, b));
    }
  }
}

/// Cost and (when `t`/`g` are given) the normal equations at `poses`.
double build(const std::vector<Eigen::Isometry3d>& poses, const std::vector<PoseGraphEdge>& edges,
             const std::vector<PoseGraphPrior>& priors, Triplets* t, Eigen::VectorXd* g) {
  double cost = 0.0;
  Vector6d e;
  Matrix6d Ji, Jj;
  for (const auto& ed : edges) {
    pose_graph_edge_residual(poses[ed.i], poses[ed.j], ed.T_i_j, e, Ji, Jj);
    cost += 0.5 * e.dot(ed.information * e);
    if (!t) continue;
    const Matrix6d WJi = ed.information * Ji, WJj = ed.information * Jj;
    add_block(*t, ed.i, ed.i, Ji.transpose() * WJi);
    add_block(*t, ed.j, ed.j, Jj.transpose() * WJj);
    add_block(*t, ed.i, ed.j, Ji.transpose() * WJj);
    add_block(*t, ed.j, ed.i, Jj.transpose() * WJi);
    g->segment<6>(6 * ed.i) += WJi.transpose() * e;
    g->segment<6>(6 * ed.j) += WJj.transpose() * e;
  }
  for (const auto& p : priors) {
    pose_graph_prior_residual(poses[p.i], p.T_world_i, e, Ji);
    cost += 0.5 * e.dot(p.information * e);
    if (!t) continue;
    const Matrix6d WJ = p.information * Ji;
    add_block(*t, p.i, p.i, Ji.transpose() * WJ);
    g->segment<6>(6 * p.i) += WJ.transpose() * e;
  }
  return cost;
}

}  // namespace

PoseGraphResult optimise_pose_graph(const std::vector<Eigen::Isometry3d>& initial,
                                    const std::vector<PoseGraphEdge>& edges,
                                    const std::vector<PoseGraphPrior>& priors, const PoseGraphOptions& options) {
  validate_as("PoseGraphOptions", options);
  if (initial.empty()) throw std::invalid_argument("pose graph: no poses");
  const std::size_t n = initial.size();
  for (const auto& e : edges) {
    if (e.i >= n || e.j >= n || e.i == e.j) {
      throw std::invalid_argument("pose graph: edge " + std::to_string(e.i) + "-" + std::to_string(e.j) +
                                  " does not join two of the " + std::to_string(n) + " poses");
    }
  }
  for (const auto& p : priors) {
    if (p.i >= n) throw std::invalid_argument("pose graph: prior on pose " + std::to_string(p.i) + " of " + std::to_string(n));
  }
  // Gauge: without priors the graph floats; hold pose 0 with a stiff prior at its start value.
  std::vector<PoseGraphPrior> all_priors = priors;
  if (priors.empty()) all_priors.push_back({0, initial[0], Matrix6d::Identity() * 1e12});

  PoseGraphResult r;
  r.poses = initial;
  r.initial_cost = r.final_cost = build(r.poses, edges, all_priors, nullptr, nullptr);
  const int dim = static_cast<int>(6 * n);
  for (int it = 0; it < options.max_iterations; ++it) {
    Triplets trip;
    Eigen::VectorXd g = Eigen::VectorXd::Zero(dim);
    build(r.poses, edges, all_priors, &trip, &g);
    Eigen::SparseMatrix<double> H(dim, dim);
    H.setFromTriplets(trip.begin(), trip.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(H);
    const Eigen::VectorXd dx = solver.info() == Eigen::Success ? Eigen::VectorXd(solver.solve(-g)) : Eigen::VectorXd();
    if (solver.info() != Eigen::Success || !dx.allFinite() || (solver.vectorD().array() <= 0.0).any()) {
      r.termination = PoseGraphResult::Termination::Singular;
      r.message = "normal equations singular: some pose is not constrained in every direction";
      return r;
    }
    for (std::size_t k = 0; k < n; ++k) r.poses[k] = r.poses[k] * se3_exp(dx.segment<6>(6 * k));
    r.iterations = it + 1;
    r.final_cost = build(r.poses, edges, all_priors, nullptr, nullptr);
    if (dx.lpNorm<Eigen::Infinity>() < options.step_eps) {
      r.termination = PoseGraphResult::Termination::Converged;
      r.converged = true;
      r.message = "increment below step_eps";
      return r;
    }
  }
  r.message = "stopped after max_iterations";
  return r;
}

}  // namespace georeg::registration
