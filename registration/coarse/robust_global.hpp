#pragma once
// Robust global registration from putative point correspondences (a_i in the source, b_i in the
// target, i < n, most of them wrong): the coarse stage that needs no initial guess.
//
// Two solvers behind one call, both returning a CoarseResult with a `valid` flag (after TEASER++):
//  - MaxCliqueTls (default; Yang, Shi & Carlone 2020, "TEASER: Fast and Certifiable Point Cloud
//    Registration", T-RO): a pairwise-consistency graph (an edge when the two correspondences
//    preserve their distance within 2 * noise_bound, sec. V), its maximum clique as the inlier set
//    (max_clique.hpp), then graduated non-convexity with a truncated-least-squares cost for the
//    rotation on translation-invariant measurements and for the translation (gnc_tls.hpp).
//  - Ransac (Fischler & Bolles 1981) over 3-point samples with edge-length pre-rejection (Buch et
//    al. 2013, PCL's SampleConsensusPrerejective) and confidence-based early stop (ransac.hpp).
//
// Both finish alike: the transform is refitted in closed form (rigid_fit.hpp) on the
// correspondences within noise_bound, those are the inliers, and the result is valid only with
// enough of them (count and ratio) spread in more than a line. An invalid result keeps its best
// transform for diagnosis, but callers must not use it as a pose.
//
// Deterministic: MaxCliqueTls has no randomness beyond a seeded subsample of measurements; Ransac
// draws its samples serially from std::mt19937_64(seed) and scores them in parallel, so both give
// the same result for every thread count.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace georeg::registration {

enum class CoarseSolver { MaxCliqueTls, Ransac };

const char* to_string(CoarseSolver s);                   ///< "clique", "ransac"
CoarseSolver parse_coarse_solver(std::string_view name);  ///< throws std::invalid_argument naming the choices

struct RobustSolverOptions {
  CoarseSolver solver = CoarseSolver::MaxCliqueTls;
  /// beta [m]: an inlier satisfies |b_i - (R a_i + t)| <= noise_bound (about one voxel edge of the
  /// keypoint grid). Also the RANSAC inlier threshold.
  double noise_bound = 0.5;

  // Validity.
  std::size_t min_inliers = 12;    ///< fewer inliers -> valid = false
  double min_inlier_ratio = 0.0;   ///< inliers / correspondences below this -> valid = false

  // MaxCliqueTls.
  std::uint64_t clique_max_branch_nodes = 2'000'000;  ///< exact search budget, then the heuristic clique
  /// More correspondences than this are refused by the clique solver (valid = false, message):
  /// its graph costs O(n^2) time and n^2 / 8 bytes. coarse_register caps them by descriptor distance.
  std::size_t clique_max_correspondences = 20000;
  double gnc_factor = 1.4;          ///< GNC: mu <- factor * mu per step (Yang 2020, 1.4)
  int gnc_max_iterations = 100;
  std::size_t max_rotation_measurements = 5000;   ///< pairs of clique members used for the rotation

  // Ransac.
  int ransac_max_iterations = 100000;  ///< hypotheses drawn at most
  double ransac_confidence = 0.999;    ///< early stop once this probability of an all-inlier sample
  double ransac_edge_similarity = 0.9; ///< pre-rejection: every edge-length ratio of a sample >= this

  std::uint64_t seed = 1;
  int threads = 1;

  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

struct CoarseResult {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();  ///< p_target = T * p_source
  bool valid = false;
  std::vector<std::uint32_t> inliers;  ///< indices into the correspondences passed to solve()
  std::size_t num_correspondences = 0;
  int iterations = 0;        ///< RANSAC hypotheses drawn, or GNC steps (rotation + translation)
  double time_ms = 0.0;      ///< wall time of the whole call (coarse_register: the whole stage)
  std::string method = "correspondences";  ///< "fpfh" from coarse_register
  CoarseSolver solver = CoarseSolver::MaxCliqueTls;
  std::string message;       ///< one line a person can read: why valid or not
  std::size_t clique_size = 0;  ///< MaxCliqueTls: size of the clique found
  bool clique_exact = false;    ///< MaxCliqueTls: the clique is proven maximum
  std::vector<std::pair<std::string, double>> timing_ms;  ///< per stage, in run order

  double inlier_ratio() const {
    return num_correspondences ? static_cast<double>(inliers.size()) / num_correspondences : 0.0;
  }
  std::string brief_report() const;
};

/// Estimates T_target_source with target[i] ~ T * source[i] from the putative pairs.
/// Throws std::invalid_argument for invalid options or unequal sizes; too few or inconsistent
/// correspondences are a result (valid = false).
CoarseResult solve(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                   const RobustSolverOptions& options);

/// The common final step of every solver: refits `T` on the pairs within noise_bound (twice),
/// sets inliers, valid and message. `result.T_target_source` holds the solver's estimate on entry.
void finalize_coarse_result(const std::vector<Eigen::Vector3d>& source, const std::vector<Eigen::Vector3d>& target,
                            const RobustSolverOptions& options, CoarseResult& result);

}  // namespace georeg::registration
