#pragma once
// Correspondences between targets detected in two scans when their ids are unknown, from distance
// geometry alone: a rigid (or nearly rigid) motion keeps every distance between two targets, so
// the candidate pairs (source i <-> target k) that belong to one motion are mutually consistent,
// |d_s(i, j) - d_t(k, l)| within tolerance for every two of them. The candidates are the vertices
// of a consistency graph, consistent pairs its edges, and the largest set of mutually consistent
// candidates is its maximum clique (max_clique.hpp; the pairwise-invariant idea of TEASER++,
// Yang et al. 2020, and of target matching in TLS software). Wrong candidates rarely join: each
// must agree with all the others at once.
//
// The tolerance of one edge is propagated from the centre covariances: sigma_d^2 = u^T (Sigma_i +
// Sigma_j) u along the unit direction u of the pair, for each scan, and the edge is kept when the
// difference is within sigma_factor * sqrt(sigma_ds^2 + sigma_dt^2) (+ min_tolerance_m, +
// scale_tolerance * d for a Helmert motion whose scale is not 1).
//
// Limits: a target layout with a symmetry (a square, a regular grid) has several maximum cliques
// and the one returned is arbitrary; fewer than 3 matches, or matches on a line, fix no transform.

#include "registration/coarse/max_clique.hpp"
#include "registration/targets/target_alignment.hpp"

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace georeg::registration {

struct TargetMatchingOptions {
  double sigma_factor = 4.0;      ///< > 0: tolerance in standard deviations of the distance difference
  double min_tolerance_m = 0.0;   ///< >= 0: added to every tolerance [m] (unmodelled errors)
  double scale_tolerance = 0.0;   ///< >= 0: relative, for scans whose scale may differ (1e-4 = 100 ppm)
  std::size_t max_candidates = 20000;  ///< source x target candidates allowed (graph cost O(n^2))
  MaxCliqueOptions clique;

  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

struct TargetMatchingResult {
  bool valid = false;     ///< at least 3 matches, not collinear
  std::string message;    ///< one line a person can read
  std::vector<TargetPair> pairs;  ///< the matched observations (ids as in their own lists)
  std::vector<std::pair<std::size_t, std::size_t>> matches;  ///< (source index, target index), per pair
  std::size_t candidates = 0;     ///< vertices of the consistency graph
  std::size_t edges = 0;
  bool clique_exact = false;      ///< the clique is proven maximum
};

/// Matches `source` against `target` targets by distance geometry. Throws std::invalid_argument for
/// invalid options; too many candidates, too few or collinear matches are a result (valid = false).
TargetMatchingResult match_targets(const std::vector<TargetObservation>& source,
                                   const std::vector<TargetObservation>& target,
                                   const TargetMatchingOptions& options = {});

}  // namespace georeg::registration
