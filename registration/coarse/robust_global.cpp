#include "registration/coarse/robust_global.hpp"

#include "core/enum_names.hpp"
#include "core/options.hpp"
#include "registration/coarse/gnc_tls.hpp"
#include "registration/coarse/max_clique.hpp"
#include "registration/coarse/ransac.hpp"
#include "registration/coarse/rigid_fit.hpp"

#include <Eigen/Eigenvalues>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace georeg::registration {

namespace {
constexpr EnumName<CoarseSolver> kCoarseSolverNames[] = {{CoarseSolver::MaxCliqueTls, "clique"},
                                                         {CoarseSolver::Ransac, "ransac"}};
}  // namespace

const char* to_string(CoarseSolver s) { return enum_name(kCoarseSolverNames, s); }
CoarseSolver parse_coarse_solver(std::string_view name) {
  return parse_enum(kCoarseSolverNames, name, "coarse solver");
}

void RobustSolverOptions::validate() const {
  if (!(noise_bound > 0.0) || !std::isfinite(noise_bound)) throw std::invalid_argument("noise_bound must be finite and > 0 [m]");
  if (min_inliers < 3) throw std::invalid_argument("min_inliers must be >= 3");
  if (!(min_inlier_ratio >= 0.0 && min_inlier_ratio <= 1.0)) throw std::invalid_argument("min_inlier_ratio must lie in [0, 1]");
  if (clique_max_branch_nodes < 1) throw std::invalid_argument("clique_max_branch_nodes must be >= 1");
  if (clique_max_correspondences < 3) throw std::invalid_argument("clique_max_correspondences must be >= 3");
  if (!(gnc_factor > 1.0)) throw std::invalid_argument("gnc_factor must be > 1");
  if (gnc_max_iterations < 1) throw std::invalid_argument("gnc_max_iterations must be >= 1");
  if (max_rotation_measurements < 3) throw std::invalid_argument("max_rotation_measurements must be >= 3");
  if (ransac_max_iterations < 1) throw std::invalid_argument("ransac_max_iterations must be >= 1");
  if (!(ransac_confidence > 0.0 && ransac_confidence < 1.0)) throw std::invalid_argument("ransac_confidence must lie in (0, 1)");
  if (!(ransac_edge_similarity >= 0.0 && ransac_edge_similarity < 1.0)) throw std::invalid_argument("ransac_edge_similarity must lie in [0, 1)");
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
}

std::string CoarseResult::brief_report() const {
  char buf[320];
  std::snprintf(buf, sizeof buf, "%s (%s/%s): %zu of %zu correspondences inliers (%.1f %%), %d iterations, %.1f ms",
                valid ? "valid" : "INVALID", method.c_str(), to_string(solver), inliers.size(),
                num_correspondences, 100.0 * inlier_ratio(), iterations, time_ms);
  return std::string(buf) + (message.empty() ? "" : ": " + message);
}

namespace {

// TEASER sec. V-A: correspondences i, j are pairwise consistent when the distance between their
// source points and between their target points agree within 2 * beta (each end may move by beta).
// Rows are counted, then filled, each in parallel; the graph does not depend on the thread count.
Graph consistency_graph(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b, double beta,
                        int threads) {
  const long n = static_cast<long>(a.size());
  const double bound = 2.0 * beta;
  Graph g;
  g.offsets.assign(a.size() + 1, 0);
  auto consistent = [&](long i, long j) { return std::abs((a[i] - a[j]).norm() - (b[i] - b[j]).norm()) <= bound; };
#pragma omp parallel for schedule(dynamic, 32) num_threads(threads)
  for (long i = 0; i < n; ++i) {
    std::uint64_t d = 0;
    for (long j = 0; j < n; ++j) d += j != i && consistent(i, j);
    g.offsets[i + 1] = d;
  }
  for (std::size_t i = 0; i < a.size(); ++i) g.offsets[i + 1] += g.offsets[i];
  g.adj.resize(g.offsets.back());
#pragma omp parallel for schedule(dynamic, 32) num_threads(threads)
  for (long i = 0; i < n; ++i) {
    std::uint32_t* out = g.adj.data() + g.offsets[i];
    for (long j = 0; j < n; ++j)
      if (j != i && consistent(i, j)) *out++ = static_cast<std::uint32_t>(j);
  }
  return g;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

CoarseResult solve_max_clique_tls(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                                  const RobustSolverOptions& o) {
  CoarseResult res;
  res.solver = CoarseSolver::MaxCliqueTls;
  res.num_correspondences = a.size();
  if (a.size() < 3) return res;
  if (a.size() > o.clique_max_correspondences) {
    res.message = std::to_string(a.size()) + " correspondences exceed clique_max_correspondences (" +
                  std::to_string(o.clique_max_correspondences) + "); keep the most distinctive, or use ransac";
    return res;
  }

  auto t0 = std::chrono::steady_clock::now();
  const Graph g = consistency_graph(a, b, o.noise_bound, o.threads);
  res.timing_ms.emplace_back("consistency_graph", ms_since(t0));

  t0 = std::chrono::steady_clock::now();
  MaxCliqueOptions mco;
  mco.max_branch_nodes = o.clique_max_branch_nodes;
  const MaxCliqueResult clique = maximum_clique(g, mco);
  res.timing_ms.emplace_back("max_clique", ms_since(t0));
  res.clique_size = clique.clique.size();
  res.clique_exact = clique.exact;
  const std::size_t k = clique.clique.size();
  if (k < 3) return res;

  // Rotation from translation-invariant measurements (TEASER sec. IV): differences of clique
  // members, b_j - b_i = R (a_j - a_i), all pairs, or a seeded subsample when there are too many.
  t0 = std::chrono::steady_clock::now();
  std::vector<Eigen::Vector3d> tim_a, tim_b;
  const std::size_t all_pairs = k * (k - 1) / 2;
  auto add = [&](std::uint32_t i, std::uint32_t j) {
    tim_a.push_back(a[j] - a[i]);
    tim_b.push_back(b[j] - b[i]);
  };
  if (all_pairs <= o.max_rotation_measurements) {
    tim_a.reserve(all_pairs);
    tim_b.reserve(all_pairs);
    for (std::size_t x = 0; x < k; ++x)
      for (std::size_t y = x + 1; y < k; ++y) add(clique.clique[x], clique.clique[y]);
  } else {
    tim_a.reserve(o.max_rotation_measurements);
    tim_b.reserve(o.max_rotation_measurements);
    std::mt19937_64 rng(o.seed);
    std::uniform_int_distribution<std::size_t> pick(0, k - 1);
    while (tim_a.size() < o.max_rotation_measurements) {
      const std::size_t x = pick(rng), y = pick(rng);
      if (x != y) add(clique.clique[x], clique.clique[y]);
    }
  }
  GncOptions gnc;
  gnc.noise_bound = 2.0 * o.noise_bound;  // a difference of two points carries both their errors
  gnc.factor = o.gnc_factor;
  gnc.max_iterations = o.gnc_max_iterations;
  Eigen::Matrix3d R;
  const GncResult rot = gnc_tls_rotation(tim_a, tim_b, gnc, R);

  // Translation from t_i = b_i - R a_i of the clique members.
  std::vector<Eigen::Vector3d> t_i(k);
  for (std::size_t x = 0; x < k; ++x) t_i[x] = b[clique.clique[x]] - R * a[clique.clique[x]];
  gnc.noise_bound = o.noise_bound;
  Eigen::Vector3d t;
  const GncResult tra = gnc_tls_translation(t_i, gnc, t);
  res.timing_ms.emplace_back("gnc_tls", ms_since(t0));

  res.iterations = rot.iterations + tra.iterations;
  res.T_target_source.linear() = R;
  res.T_target_source.translation() = t;
  return res;
}

}  // namespace

void finalize_coarse_result(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                            const RobustSolverOptions& o, CoarseResult& res) {
  const double th2 = o.noise_bound * o.noise_bound;
  const std::size_t n = a.size();
  res.num_correspondences = n;
  auto collect = [&]() {
    res.inliers.clear();
    for (std::size_t i = 0; i < n; ++i)
      if ((b[i] - res.T_target_source * a[i]).squaredNorm() <= th2) res.inliers.push_back(static_cast<std::uint32_t>(i));
  };
  collect();
  // Least squares on the consensus set (the solvers' estimates rest on a sample or on robust
  // weights); twice, as the set may grow.
  for (int round = 0; round < 2 && res.inliers.size() >= 3; ++round) {
    Eigen::Isometry3d T;
    if (!fit_rigid_indexed(a.data(), b.data(), res.inliers.data(), res.inliers.size(), T)) break;
    res.T_target_source = T;
    collect();
  }

  char buf[200];
  if (res.inliers.size() < o.min_inliers) {
    std::snprintf(buf, sizeof buf, "%zu inliers, fewer than the %zu required", res.inliers.size(), o.min_inliers);
    res.valid = false;
    res.message = buf;
    return;
  }
  if (res.inlier_ratio() < o.min_inlier_ratio) {
    std::snprintf(buf, sizeof buf, "inlier ratio %.3f below the %.3f required", res.inlier_ratio(), o.min_inlier_ratio);
    res.valid = false;
    res.message = buf;
    return;
  }
  // Inliers along a line leave the rotation about it free: require a second principal extent
  // larger than the noise.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::uint32_t i : res.inliers) mean += a[i];
  mean /= static_cast<double>(res.inliers.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (std::uint32_t i : res.inliers) C.noalias() += (a[i] - mean) * (a[i] - mean).transpose();
  C /= static_cast<double>(res.inliers.size());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(C);
  const double second_extent = std::sqrt(std::max(eig.eigenvalues()(1), 0.0));
  if (second_extent < o.noise_bound) {
    std::snprintf(buf, sizeof buf, "inliers are nearly collinear (second extent %.3g m < noise bound %.3g m)",
                  second_extent, o.noise_bound);
    res.valid = false;
    res.message = buf;
    return;
  }
  res.valid = true;
  std::snprintf(buf, sizeof buf, "%zu inliers within %.3g m", res.inliers.size(), o.noise_bound);
  res.message = buf;
}

CoarseResult solve(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                   const RobustSolverOptions& options) {
  validate_as("RobustSolverOptions", options);
  if (source.size() != target.size()) {
    throw std::invalid_argument("solve: " + std::to_string(source.size()) + " source vs " +
                                std::to_string(target.size()) + " target points");
  }
  const auto t0 = std::chrono::steady_clock::now();
  CoarseResult res = options.solver == CoarseSolver::Ransac ? solve_ransac(source, target, options)
                                                            : solve_max_clique_tls(source, target, options);
  if (options.solver == CoarseSolver::Ransac) res.timing_ms.emplace_back("ransac", ms_since(t0));
  const auto t1 = std::chrono::steady_clock::now();
  if (res.message.empty()) {  // else the solver declined and says why; nothing to refit
    finalize_coarse_result(source, target, options, res);
    res.timing_ms.emplace_back("refit", ms_since(t1));
  }
  if (source.size() < 3) {
    res.message = "only " + std::to_string(source.size()) +
                  " descriptor correspondence(s), at least 3 are needed: no estimate (is the coarse keypoint grid "
                  "too coarse for the clouds?)";
  }
  res.time_ms = ms_since(t0);
  return res;
}

}  // namespace georeg::registration
