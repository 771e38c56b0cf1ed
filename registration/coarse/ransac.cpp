#include "registration/coarse/ransac.hpp"

#include "registration/coarse/rigid_fit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

namespace georeg::registration {

namespace {

constexpr int kBatch = 512;

struct Score {
  std::uint32_t count = 0;
  double cost = std::numeric_limits<double>::infinity();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  bool better_than(const Score& o) const { return count > o.count || (count == o.count && cost < o.cost); }
};

// Buch 2013 pre-rejection: edge lengths of the sample agree in source and target.
bool edges_consistent(const Eigen::Vector3d* a, const Eigen::Vector3d* b, const std::array<std::uint32_t, 3>& s,
                      double similarity, double abs_bound) {
  for (int e = 0; e < 3; ++e) {
    const std::uint32_t i = s[e], j = s[(e + 1) % 3];
    const double la = (a[i] - a[j]).norm(), lb = (b[i] - b[j]).norm();
    if (std::abs(la - lb) > abs_bound) return false;
    const double lo = std::min(la, lb), hi = std::max(la, lb);
    if (!(lo >= similarity * hi)) return false;
    // Near-coincident sample points fix no rotation.
    if (lo < abs_bound) return false;
  }
  return true;
}

}  // namespace

CoarseResult solve_ransac(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                          const RobustSolverOptions& o) {
  CoarseResult res;
  res.solver = CoarseSolver::Ransac;
  res.num_correspondences = source.size();
  const std::size_t n = source.size();
  if (n < 3) return res;
  const Eigen::Vector3d* a = source.data();
  const Eigen::Vector3d* b = target.data();
  const double th2 = o.noise_bound * o.noise_bound;

  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(n - 1));
  std::vector<std::array<std::uint32_t, 3>> samples(kBatch);
  std::vector<Score> scores(kBatch);
  Score best;
  long needed = o.ransac_max_iterations;
  const double log1mp = std::log(1.0 - o.ransac_confidence);
  int drawn = 0;
  while (drawn < needed) {
    const int batch = static_cast<int>(std::min<long>(kBatch, needed - drawn));
    for (int k = 0; k < batch; ++k) {
      auto& s = samples[k];
      s[0] = pick(rng);
      do s[1] = pick(rng); while (s[1] == s[0]);
      do s[2] = pick(rng); while (s[2] == s[0] || s[2] == s[1]);
    }
#pragma omp parallel for schedule(dynamic, 16) num_threads(o.threads)
    for (int k = 0; k < batch; ++k) {
      Score& sc = scores[k];
      sc = Score{};
      if (!edges_consistent(a, b, samples[k], o.ransac_edge_similarity, 2.0 * o.noise_bound)) continue;
      if (!fit_rigid_indexed(a, b, samples[k].data(), 3, sc.T)) continue;
      const Eigen::Matrix3d R = sc.T.linear();
      const Eigen::Vector3d t = sc.T.translation();
      std::uint32_t count = 0;
      double cost = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const double r2 = (b[i] - R * a[i] - t).squaredNorm();
        if (r2 <= th2) {
          ++count;
          cost += r2;
        }
      }
      sc.count = count;
      sc.cost = cost;
    }
    for (int k = 0; k < batch; ++k)
      if (scores[k].better_than(best)) best = scores[k];
    drawn += batch;
    if (best.count >= 3) {
      const double w = static_cast<double>(best.count) / static_cast<double>(n);
      const double p_all_in = w * w * w;
      if (p_all_in >= 1.0 - 1e-12) {
        needed = drawn;
      } else {
        const double k_needed = log1mp / std::log(1.0 - p_all_in);
        needed = std::min<long>(o.ransac_max_iterations, static_cast<long>(std::ceil(k_needed)));
      }
    }
  }
  res.iterations = drawn;
  res.T_target_source = best.T;
  return res;
}

}  // namespace georeg::registration
