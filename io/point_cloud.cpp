#include "io/point_cloud.hpp"

#include <stdexcept>

namespace georeg::io {

namespace {
template <typename V>
void check_attribute(const V& v, std::size_t n, const char* name, const std::string& what) {
  if (!v.empty() && v.size() != n) {
    throw std::invalid_argument(what + ": attribute '" + name + "' has " + std::to_string(v.size()) +
                                " entries, expected 0 or " + std::to_string(n));
  }
}

template <typename V>
void select_attribute(const V& in, V& out, const std::vector<std::size_t>& indices) {
  if (in.empty()) return;
  out.reserve(indices.size());
  for (std::size_t i : indices) out.push_back(in[i]);
}
}  // namespace

void PointCloud::check_consistent(const std::string& what) const {
  const std::size_t n = points.size();
  check_attribute(intensity, n, "intensity", what);
  check_attribute(time, n, "time", what);
  check_attribute(ring, n, "ring", what);
  check_attribute(rgb, n, "rgb", what);
  check_attribute(normals, n, "normals", what);
}

PointCloud PointCloud::transformed(const Eigen::Isometry3d& T_to_from) const {
  PointCloud out = *this;
  for (auto& p : out.points) p = T_to_from * p;
  const Eigen::Matrix3d R = T_to_from.linear();
  for (auto& n : out.normals) n = R * n;
  if (out.sensor_pose) out.sensor_pose = T_to_from * *out.sensor_pose;
  return out;
}

PointCloud PointCloud::select(const std::vector<std::size_t>& indices) const {
  PointCloud out;
  select_attribute(points, out.points, indices);
  select_attribute(intensity, out.intensity, indices);
  select_attribute(time, out.time, indices);
  select_attribute(ring, out.ring, indices);
  select_attribute(rgb, out.rgb, indices);
  select_attribute(normals, out.normals, indices);
  out.sensor_pose = sensor_pose;
  out.warnings = warnings;
  return out;
}

std::size_t PointCloud::remove_non_finite() {
  std::vector<std::size_t> keep;
  keep.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].allFinite()) keep.push_back(i);
  }
  const std::size_t removed = points.size() - keep.size();
  if (removed > 0) *this = select(keep);
  return removed;
}

}  // namespace georeg::io
