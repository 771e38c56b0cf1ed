#pragma once
// Correspondences between two clouds from their descriptors: nearest neighbours in descriptor
// space (33-D for FPFH), kept when mutual (the source's nearest target also has that source as
// its nearest, as TEASER++ and Open3D's mutual filter do) and optionally when Lowe's ratio test
// passes (Lowe 2004, IJCV, sec. 7.1: nearest / second-nearest distance below `ratio`).
//
// The search is exact and brute force: one pass over all source x target pairs finds each
// source's nearest and second-nearest target and each target's nearest source together, in a
// register-tiled, vectorised kernel (AVX-512, AVX2 or baseline x86-64, chosen at load time; all
// give the same float distances). In 33 dimensions a KD-tree prunes little, so brute force wins
// (docs/registration.md, coarse registration). Ties go to the lower index; the output is identical for any thread count and ordered by source index.

#include "registration/coarse/fpfh.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace georeg::registration {

struct FeatureCorrespondence {
  std::uint32_t source;  ///< index into the source descriptors / keypoints
  std::uint32_t target;  ///< index into the target descriptors / keypoints
  float distance;        ///< Euclidean descriptor distance
};

struct MatchingOptions {
  bool mutual = true;   ///< keep only mutual nearest neighbours
  double ratio = 1.0;   ///< Lowe ratio on distances (nearest / second), in (0, 1]; 1 = off
  int threads = 1;
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// Matches source descriptors to target descriptors. All-zero descriptors (no neighbourhood, see
/// compute_fpfh) never match.
std::vector<FeatureCorrespondence> match_features(const std::vector<FpfhDescriptor>& source,
                                                  const std::vector<FpfhDescriptor>& target,
                                                  const MatchingOptions& options = {});

}  // namespace georeg::registration
