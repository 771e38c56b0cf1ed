#pragma once
// The local map of LiDAR odometry (KISS-ICP, Vizzo et al. 2023, RA-L, sec. III-E): registered
// scan points in world coordinates, bucketed in voxels of edge `voxel`, at most
// `max_points_per_voxel` per voxel (later points into a full voxel are dropped, so the map keeps
// the first, already-registered geometry and its density stays bounded), and cropped to the
// voxels within `max_range` of the sensor after each update, so memory and registration time stay
// constant along a drive however long it is.
//
// Unlike VoxelMap (a read-only query structure), this map changes every frame: it is what the
// frame is registered against, handed to register_clouds as a point cloud.

#include "io/point_cloud.hpp"
#include "registration/search/voxel_hash.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace georeg::registration {

struct LocalMapOptions {
  double voxel = 0.5;              ///< [m] map voxel edge
  int max_points_per_voxel = 20;   ///< KISS-ICP default
  double max_range = 100.0;        ///< [m] voxels farther than this from the sensor are removed

  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

class LocalMap {
 public:
  explicit LocalMap(const LocalMapOptions& options = {});

  /// Adds `points_world` (non-finite skipped) and then removes the voxels whose first point lies
  /// farther than max_range from `sensor_position`.
  void update(const std::vector<Eigen::Vector3d>& points_world, const Eigen::Vector3d& sensor_position);

  std::size_t size() const;          ///< number of points
  std::size_t voxels() const { return voxels_.size(); }
  bool empty() const { return voxels_.empty(); }
  /// All points, voxel by voxel (deterministic order: voxels in insertion order).
  io::PointCloud cloud() const;

 private:
  void add(const std::vector<Eigen::Vector3d>& points);
  void remove_far(const Eigen::Vector3d& position);

  LocalMapOptions options_;
  double inv_voxel_;
  VoxelHash hash_;                          // key -> index into voxels_
  std::vector<VoxelKey> keys_;
  std::vector<std::vector<Eigen::Vector3d>> voxels_;
};

}  // namespace georeg::registration
