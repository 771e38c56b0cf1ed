#pragma once
// Nearest-neighbour correspondences of source points in the target, shared by the ICP, plane and
// GICP factors. Each source point keeps its last nearest target point as the seed of its next
// search (KdTree::nearest_hinted: exact, but most of the tree is pruned) and its last inlier match,
// which cost() holds fixed when Levenberg-Marquardt tries a step.

#include "registration/kdtree.hpp"

#include <cstdint>

namespace georeg::registration {

struct Correspondences {
  const KdTree& tree;
  std::uint32_t* hints;    ///< per source point: last nearest target point, KdTree::kNoHint at first
  std::uint32_t* matches;  ///< per source point: inlier match of the last find(), or KdTree::kNoHint

  /// Nearest target point j of source point i (transformed to `tp`) within sqrt(max_sq).
  bool find(std::size_t i, const Eigen::Vector3d& tp, double max_sq, std::uint32_t& j, double& sq_dist) const {
    if (!tree.nearest_hinted(tp, hints[i], sq_dist, max_sq)) {
      matches[i] = KdTree::kNoHint;
      return false;
    }
    j = matches[i] = hints[i];
    return true;
  }

  /// The match of the last find() for source point i, if it had one.
  bool matched(std::size_t i, std::uint32_t& j) const {
    j = matches[i];
    return j != KdTree::kNoHint;
  }

  const Eigen::Vector3d& target(std::uint32_t j) const { return tree.points()[j]; }
};

}  // namespace georeg::registration
