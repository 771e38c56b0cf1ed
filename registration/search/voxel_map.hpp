#pragma once
// A voxel hash map for nearest-neighbour queries (the map of KISS-ICP, Vizzo et al. 2023,
// sec. III-D): points bucketed by voxel of edge `cell`, stored contiguously per voxel; a query
// scans the 27 voxels around it. The answer is exact whenever the search radius is at most `cell`
// (every point that close lies in those voxels); a larger radius is cut to the 27-voxel reach.
// Building is O(n) with one hash pass; queries never allocate. Same interface as KdTree's
// correspondence queries, so the factors take either.

#include "registration/search/voxel_hash.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <vector>

namespace georeg::registration {

class VoxelMap {
 public:
  static constexpr std::uint32_t kNoHint = 0xffffffffu;

  /// Copies `points`; answers refer to their indices.
  VoxelMap(const std::vector<Eigen::Vector3d>& points, double cell);

  double cell() const { return cell_; }
  std::size_t size() const { return points_.size(); }
  const std::vector<Eigen::Vector3d>& points() const { return points_; }

  /// Nearest point closer than sqrt(max_sq) among the 27 voxels around `query`.
  bool nearest(const Eigen::Vector3d& query, std::uint32_t& index, double& sq_dist,
               double max_sq = std::numeric_limits<double>::infinity()) const;

  /// As nearest(); a valid `hint` tightens the bound first and is returned when nothing in the
  /// 27 voxels is closer (same contract as KdTree's).
  bool nearest_hinted(const Eigen::Vector3d& query, std::uint32_t& hint, double& sq_dist, double max_sq) const;

 private:
  double cell_, inv_cell_;
  std::vector<Eigen::Vector3d> points_;
  VoxelHash hash_;                    // voxel -> index v; its points are sorted_[begin_[v], begin_[v+1])
  std::vector<std::uint32_t> begin_;
  std::vector<Eigen::Vector3d> sorted_;
  std::vector<std::uint32_t> original_;
};

}  // namespace georeg::registration
