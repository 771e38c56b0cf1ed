#include "registration/odometry/local_map.hpp"

#include "core/options.hpp"

#include <cmath>
#include <stdexcept>

namespace georeg::registration {

void LocalMapOptions::validate() const {
  if (!(voxel > 0.0) || !std::isfinite(voxel)) throw std::invalid_argument("voxel must be > 0 [m]");
  if (max_points_per_voxel < 1) throw std::invalid_argument("max_points_per_voxel must be >= 1");
  if (!(max_range > 0.0) || !std::isfinite(max_range)) throw std::invalid_argument("max_range must be > 0 [m]");
}

LocalMap::LocalMap(const LocalMapOptions& options) : options_(options) {
  validate_as("LocalMapOptions", options_);
  inv_voxel_ = 1.0 / options_.voxel;
}

void LocalMap::update(const std::vector<Eigen::Vector3d>& points_world, const Eigen::Vector3d& sensor_position) {
  add(points_world);
  remove_far(sensor_position);
}

void LocalMap::add(const std::vector<Eigen::Vector3d>& points) {
  const std::size_t cap = static_cast<std::size_t>(options_.max_points_per_voxel);
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const VoxelKey key = voxel_key(p, inv_voxel_);
    bool inserted = false;
    const std::uint32_t v = hash_.insert(key, inserted);
    if (inserted) {
      keys_.push_back(key);
      voxels_.emplace_back().reserve(cap);
    }
    if (voxels_[v].size() < cap) voxels_[v].push_back(p);
  }
}

void LocalMap::remove_far(const Eigen::Vector3d& position) {
  const double max_sq = options_.max_range * options_.max_range;
  std::size_t kept = 0;
  for (std::size_t v = 0; v < voxels_.size(); ++v) {
    if ((voxels_[v].front() - position).squaredNorm() > max_sq) continue;
    if (kept != v) {
      voxels_[kept] = std::move(voxels_[v]);
      keys_[kept] = keys_[v];
    }
    ++kept;
  }
  if (kept == voxels_.size()) return;
  voxels_.resize(kept);
  keys_.resize(kept);
  // VoxelHash has no erase: re-index the survivors (O(voxels), once per frame at most).
  hash_.reset(kept);
  bool inserted = false;
  for (const auto& key : keys_) hash_.insert(key, inserted);
}

std::size_t LocalMap::size() const {
  std::size_t n = 0;
  for (const auto& v : voxels_) n += v.size();
  return n;
}

io::PointCloud LocalMap::cloud() const {
  io::PointCloud out;
  out.points.reserve(size());
  for (const auto& v : voxels_) out.points.insert(out.points.end(), v.begin(), v.end());
  return out;
}

}  // namespace georeg::registration
