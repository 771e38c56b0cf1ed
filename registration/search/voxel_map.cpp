#include "registration/search/voxel_map.hpp"

#include <stdexcept>

namespace georeg::registration {

VoxelMap::VoxelMap(const std::vector<Eigen::Vector3d>& points, double cell)
    : cell_(cell), inv_cell_(1.0 / cell), points_(points), hash_(points.size() / 4 + 16) {
  if (!(cell > 0.0)) throw std::invalid_argument("VoxelMap: cell must be positive");
  // Counting sort by voxel: count, prefix sums, scatter.
  std::vector<std::uint32_t> voxel_of(points_.size());
  std::vector<std::uint32_t> count;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    bool inserted = false;
    const std::uint32_t v = hash_.insert(voxel_key(points_[i], inv_cell_), inserted);
    if (inserted) count.push_back(0);
    ++count[v];
    voxel_of[i] = v;
  }
  begin_.assign(count.size() + 1, 0);
  for (std::size_t v = 0; v < count.size(); ++v) begin_[v + 1] = begin_[v] + count[v];
  std::vector<std::uint32_t> fill(begin_.begin(), begin_.end() - 1);
  sorted_.resize(points_.size());
  original_.resize(points_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const std::uint32_t slot = fill[voxel_of[i]]++;
    sorted_[slot] = points_[i];
    original_[slot] = static_cast<std::uint32_t>(i);
  }
}

bool VoxelMap::nearest(const Eigen::Vector3d& query, std::uint32_t& index, double& sq_dist, double max_sq) const {
  const VoxelKey c = voxel_key(query, inv_cell_);
  double best = max_sq;
  std::uint32_t found = kNoHint;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        const std::uint32_t v = hash_.find({c.x + dx, c.y + dy, c.z + dz});
        if (v == VoxelHash::kNone) continue;
        for (std::uint32_t s = begin_[v]; s < begin_[v + 1]; ++s) {
          const double d = (sorted_[s] - query).squaredNorm();
          if (d < best) {
            best = d;
            found = s;
          }
        }
      }
    }
  }
  if (found == kNoHint) return false;
  index = original_[found];
  sq_dist = best;
  return true;
}

bool VoxelMap::nearest_hinted(const Eigen::Vector3d& query, std::uint32_t& hint, double& sq_dist,
                              double max_sq) const {
  if (hint == kNoHint) return nearest(query, hint, sq_dist, max_sq);
  const double h = (points_[hint] - query).squaredNorm();
  if (h > max_sq) return nearest(query, hint, sq_dist, max_sq);
  // The hint may lie beyond the 27 voxels (radius > cell): it stays the answer if none is closer.
  if (!nearest(query, hint, sq_dist, h * (1.0 + 1e-12) + 1e-300)) sq_dist = h;
  return true;
}

}  // namespace georeg::registration
