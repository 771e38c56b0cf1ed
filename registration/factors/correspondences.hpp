#pragma once
// Nearest-neighbour correspondences of source points in the target, shared by the ICP, plane and
// GICP factors, over either neighbour structure (KdTree: exact; VoxelMap: exact within one cell).
// Each source point keeps its last nearest target point as the seed of its next search
// (nearest_hinted: the same answer, with most of the structure pruned) and its last inlier match,
// which cost() holds fixed when Levenberg-Marquardt tries a step.

#include "registration/search/kdtree.hpp"
#include "registration/search/voxel_map.hpp"

#include <cstdint>

namespace georeg::registration {

inline constexpr std::uint32_t kNoMatch = 0xffffffffu;
static_assert(KdTree::kNoHint == kNoMatch && VoxelMap::kNoHint == kNoMatch);

template <typename Search>
struct Correspondences {
  const Search& tree;
  std::uint32_t* hints;    ///< per source point: last nearest target point, kNoMatch at first
  std::uint32_t* matches;  ///< per source point: inlier match of the last find(), or kNoMatch

  /// Nearest target point j of source point i (transformed to `tp`) within sqrt(max_sq).
  bool find(std::size_t i, const Eigen::Vector3d& tp, double max_sq, std::uint32_t& j, double& sq_dist) const {
    if (!tree.nearest_hinted(tp, hints[i], sq_dist, max_sq)) {
      matches[i] = kNoMatch;
      return false;
    }
    j = matches[i] = hints[i];
    return true;
  }

  /// The match of the last find() for source point i, if it had one.
  bool matched(std::size_t i, std::uint32_t& j) const {
    j = matches[i];
    return j != kNoMatch;
  }

  const Eigen::Vector3d& target(std::uint32_t j) const { return tree.points()[j]; }
};

}  // namespace georeg::registration
