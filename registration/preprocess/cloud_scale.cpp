#include "registration/preprocess/cloud_scale.hpp"

#include "registration/search/kdtree.hpp"
#include "registration/search/voxel_hash.hpp"

#include <algorithm>
#include <cmath>

namespace georeg::registration {

namespace {

std::vector<Eigen::Vector3d> finite_points(const std::vector<Eigen::Vector3d>& points) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(points.size());
  for (const Eigen::Vector3d& p : points) {
    if (p.allFinite()) out.push_back(p);
  }
  return out;
}

/// The ladder value at or below `v`: 1, 2, 2.5 or 5 times a power of ten.
double ladder_floor(double v) {
  const double decade = std::pow(10.0, std::floor(std::log10(v)));
  double best = decade;
  for (const double step : {2.0, 2.5, 5.0}) {
    if (step * decade <= v) best = step * decade;
  }
  return best;
}

/// The next ladder value below `v` (a ladder value itself).
double ladder_below(double v) { return ladder_floor(v * 0.999); }

}  // namespace

double median_point_spacing(const std::vector<Eigen::Vector3d>& points, std::size_t sample) {
  const std::vector<Eigen::Vector3d> finite = finite_points(points);
  if (finite.size() < 2) return 0.0;
  const KdTree tree(finite);
  const std::size_t stride = std::max<std::size_t>(1, finite.size() / std::max<std::size_t>(sample, 1));
  std::vector<double> spacing;
  std::uint32_t idx[2];
  double d2[2];
  for (std::size_t i = 0; i < finite.size(); i += stride) {
    if (tree.knn(finite[i], 2, idx, d2) == 2) spacing.push_back(std::sqrt(d2[1]));
  }
  if (spacing.empty()) return 0.0;
  const auto mid = spacing.begin() + static_cast<std::ptrdiff_t>(spacing.size() / 2);
  std::nth_element(spacing.begin(), mid, spacing.end());
  return *mid;
}

std::size_t occupied_voxels(const std::vector<Eigen::Vector3d>& points, double voxel) {
  const double inv = 1.0 / voxel;
  VoxelHash hash(points.size() / 4 + 16);
  bool inserted = false;
  const Eigen::Vector3d* origin = nullptr;  // keys relative to a point of the cloud: no int32 overflow at UTM scale
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) continue;
    if (!origin) origin = &p;
    hash.insert(voxel_key(p - *origin, inv), inserted);
  }
  return hash.size();
}

double voxel_keeping(const std::vector<Eigen::Vector3d>& points, std::size_t min_points) {
  const std::vector<Eigen::Vector3d> finite = finite_points(points);
  if (finite.size() <= min_points) return 0.0;
  // Start from a voxel that splits the cloud's extent into a few cells and walk down the ladder.
  Eigen::Vector3d lo = finite.front(), hi = finite.front();
  for (const Eigen::Vector3d& p : finite) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double extent = (hi - lo).maxCoeff();
  if (!(extent > 0.0)) return 0.0;
  for (double v = ladder_floor(extent / 4.0); v > extent * 1e-7; v = ladder_below(v)) {
    if (occupied_voxels(finite, v) >= min_points) return v;
  }
  return 0.0;
}

}  // namespace georeg::registration
