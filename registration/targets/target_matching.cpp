#include "registration/targets/target_matching.hpp"

#include "core/options.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace georeg::registration {

void TargetMatchingOptions::validate() const {
  if (!(sigma_factor > 0.0)) throw std::invalid_argument("sigma_factor must be > 0");
  if (!(min_tolerance_m >= 0.0)) throw std::invalid_argument("min_tolerance_m must be >= 0");
  if (!(scale_tolerance >= 0.0)) throw std::invalid_argument("scale_tolerance must be >= 0");
  if (max_candidates < 1) throw std::invalid_argument("max_candidates must be >= 1");
}

namespace {

/// Distance between two centres and its variance along their direction.
struct Edge {
  double d = 0.0, var = 0.0;
};

std::vector<Edge> distance_table(const std::vector<TargetObservation>& list) {
  const std::size_t n = list.size();
  std::vector<Edge> table(n * n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      const Eigen::Vector3d diff = list[j].centre - list[i].centre;
      Edge e;
      e.d = diff.norm();
      const Eigen::Vector3d u = e.d > 0.0 ? Eigen::Vector3d(diff / e.d) : Eigen::Vector3d::UnitX();
      e.var = u.dot((list[i].covariance + list[j].covariance) * u);
      table[i * n + j] = table[j * n + i] = e;
    }
  }
  return table;
}

}  // namespace

TargetMatchingResult match_targets(const std::vector<TargetObservation>& source,
                                   const std::vector<TargetObservation>& target,
                                   const TargetMatchingOptions& options) {
  validate_as("TargetMatchingOptions", options);
  TargetMatchingResult res;
  const std::size_t ns = source.size(), nt = target.size();
  res.candidates = ns * nt;
  if (ns < 3 || nt < 3) {
    res.message = "too few targets to match (" + std::to_string(ns) + " source, " + std::to_string(nt) +
                  " target; at least 3 each)";
    return res;
  }
  if (res.candidates > options.max_candidates) {
    res.message = std::to_string(res.candidates) + " candidate pairs exceed max_candidates " +
                  std::to_string(options.max_candidates);
    return res;
  }
  const std::vector<Edge> ds = distance_table(source), dt = distance_table(target);
  // Vertex c = i * nt + k: source i <-> target k.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (std::size_t c1 = 0; c1 < res.candidates; ++c1) {
    const std::size_t i = c1 / nt, k = c1 % nt;
    for (std::size_t c2 = c1 + 1; c2 < res.candidates; ++c2) {
      const std::size_t j = c2 / nt, l = c2 % nt;
      if (i == j || k == l) continue;  // one-to-one: a target matches at most one target
      const Edge& a = ds[i * ns + j];
      const Edge& b = dt[k * nt + l];
      const double tol = options.sigma_factor * std::sqrt(a.var + b.var) + options.min_tolerance_m +
                         options.scale_tolerance * std::max(a.d, b.d);
      if (std::abs(a.d - b.d) <= tol) edges.emplace_back(static_cast<std::uint32_t>(c1), static_cast<std::uint32_t>(c2));
    }
  }
  res.edges = edges.size();
  const Graph g = Graph::from_edges(res.candidates, edges);
  const MaxCliqueResult clique = maximum_clique(g, options.clique);
  res.clique_exact = clique.exact;
  for (std::uint32_t c : clique.clique) {
    const std::size_t i = c / nt, k = c % nt;
    res.matches.emplace_back(i, k);
    res.pairs.push_back({source[i], target[k]});
  }
  if (res.pairs.size() < 3) {
    res.message = "only " + std::to_string(res.pairs.size()) + " mutually consistent matches (at least 3 needed)";
    return res;
  }
  // Collinear matches leave the rotation about their line free.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : res.pairs) mean += p.source.centre;
  mean /= static_cast<double>(res.pairs.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : res.pairs) scatter += (p.source.centre - mean) * (p.source.centre - mean).transpose();
  const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();
  const double sigma_max = std::max(source[0].covariance.trace(), 1e-12);
  if (ev(1) <= 100.0 * sigma_max * static_cast<double>(res.pairs.size())) {
    res.message = std::to_string(res.pairs.size()) + " matches, but they lie on a line";
    return res;
  }
  res.valid = true;
  res.message = std::to_string(res.pairs.size()) + " matches of " + std::to_string(ns) + " source and " +
                std::to_string(nt) + " target targets (" + std::to_string(res.edges) + " consistent edges" +
                (clique.exact ? ", clique exact)" : ", clique not proven maximum)");
  return res;
}

}  // namespace georeg::registration
