#include "registration/preprocess/preprocess.hpp"

#include "registration/search/kdtree.hpp"
#include "registration/search/voxel_hash.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

namespace georeg::registration {

namespace {

/// floor(k / 2) for negative k too (right shift of a negative int is implementation-defined in C++17).
std::int32_t halve_floor(std::int32_t k) { return k >= 0 ? k / 2 : -((-k + 1) / 2); }

struct VoxelSums {
  std::vector<VoxelKey> keys;
  std::vector<Eigen::Vector3d> sums;
  std::vector<std::uint32_t> counts;

  std::vector<Eigen::Vector3d> centroids() const {
    std::vector<Eigen::Vector3d> c(sums.size());
    for (std::size_t v = 0; v < sums.size(); ++v) c[v] = sums[v] / counts[v];
    return c;
  }
};

/// Adds (key, sum, count) into `out`, merging equal keys; `hash` maps keys to out's entries.
/// Returns the voxel's index in `out`.
std::uint32_t add_to_voxel(VoxelSums& out, VoxelHash& hash, const VoxelKey& key, const Eigen::Vector3d& sum,
                           std::uint32_t count) {
  bool inserted = false;
  const std::uint32_t v = hash.insert(key, inserted);
  if (inserted) {
    out.keys.push_back(key);
    out.sums.push_back(sum);
    out.counts.push_back(count);
  } else {
    out.sums[v] += sum;
    out.counts[v] += count;
  }
  return v;
}

}  // namespace

io::PointCloud voxel_downsample(const io::PointCloud& cloud, double voxel) {
  if (!(voxel > 0.0) || !std::isfinite(voxel)) {
    throw std::invalid_argument("voxel_downsample: voxel size must be positive and finite, got " +
                                std::to_string(voxel));
  }
  const double inv = 1.0 / voxel;
  const bool with_intensity = cloud.has_intensity();
  const bool with_time = cloud.has_time();

  // Scanner data typically has several points per voxel; the table grows (rarely) if not. The
  // accumulators are reserved once for the worst case so they never reallocate.
  VoxelHash hash(cloud.size() / 8 + 16);
  VoxelSums sums;
  std::vector<double> intensity_sum, time_sum;
  sums.keys.reserve(cloud.size());
  sums.sums.reserve(cloud.size());
  sums.counts.reserve(cloud.size());
  if (with_intensity) intensity_sum.reserve(cloud.size());
  if (with_time) time_sum.reserve(cloud.size());

  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    if (!p.allFinite()) continue;
    const std::uint32_t v = add_to_voxel(sums, hash, voxel_key(p, inv), p, 1);
    if (with_intensity) {
      if (v == intensity_sum.size()) intensity_sum.push_back(0.0);
      intensity_sum[v] += cloud.intensity[i];
    }
    if (with_time) {
      if (v == time_sum.size()) time_sum.push_back(0.0);
      time_sum[v] += cloud.time[i];
    }
  }

  io::PointCloud out;
  out.points = sums.centroids();
  for (std::size_t v = 0; v < intensity_sum.size(); ++v)
    out.intensity.push_back(static_cast<float>(intensity_sum[v] / sums.counts[v]));
  for (std::size_t v = 0; v < time_sum.size(); ++v) out.time.push_back(time_sum[v] / sums.counts[v]);
  return out;
}

std::vector<std::vector<Eigen::Vector3d>> voxel_pyramid(const std::vector<Eigen::Vector3d>& points,
                                                        double voxel, int levels, const Eigen::Vector3d& origin) {
  if (!(voxel > 0.0) || !std::isfinite(voxel)) {
    throw std::invalid_argument("voxel_pyramid: voxel size must be positive and finite, got " +
                                std::to_string(voxel));
  }
  if (levels < 1) throw std::invalid_argument("voxel_pyramid: levels must be >= 1");
  const double inv = 1.0 / voxel;
  std::vector<std::vector<Eigen::Vector3d>> out;
  VoxelSums fine;
  VoxelHash hash(points.size() / 8 + 16);
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d local = p - origin;
    add_to_voxel(fine, hash, voxel_key(local, inv), local, 1);
  }
  out.push_back(fine.centroids());
  for (int l = 1; l < levels; ++l) {
    VoxelSums coarse;
    hash.reset(fine.keys.size() / 4 + 16);
    for (std::size_t v = 0; v < fine.keys.size(); ++v) {
      const VoxelKey& k = fine.keys[v];
      add_to_voxel(coarse, hash, {halve_floor(k.x), halve_floor(k.y), halve_floor(k.z)}, fine.sums[v], fine.counts[v]);
    }
    out.push_back(coarse.centroids());
    fine = std::move(coarse);
  }
  return out;
}

io::PointCloud range_crop(const io::PointCloud& cloud, double min_range, double max_range,
                          const Eigen::Vector3d& origin) {
  if (!(min_range >= 0.0) || !(max_range > min_range)) {
    throw std::invalid_argument("range_crop: need 0 <= min_range < max_range");
  }
  const double lo = min_range * min_range, hi = max_range * max_range;
  std::vector<std::size_t> keep;
  keep.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const double d2 = (cloud.points[i] - origin).squaredNorm();
    if (d2 >= lo && d2 <= hi) keep.push_back(i);
  }
  return cloud.select(keep);
}

io::PointCloud remove_statistical_outliers(const io::PointCloud& cloud, int k, double std_ratio,
                                           int threads) {
  if (k < 1) throw std::invalid_argument("remove_statistical_outliers: k must be >= 1");
  const std::size_t n = cloud.size();
  if (n <= static_cast<std::size_t>(k)) return cloud;
  KdTree tree(cloud.points);
  std::vector<double> mean_dist(n);
#pragma omp parallel num_threads(threads)
  {
    std::vector<std::uint32_t> idx(k + 1);
    std::vector<double> d2(k + 1);
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t found = tree.knn(cloud.points[i], k + 1, idx.data(), d2.data());
      double s = 0.0;
      for (std::size_t j = 1; j < found; ++j) s += std::sqrt(d2[j]);  // j = 0 is the point itself
      mean_dist[i] = found > 1 ? s / static_cast<double>(found - 1) : 0.0;
    }
  }
  double mean = 0.0;
  for (double d : mean_dist) mean += d;
  mean /= static_cast<double>(n);
  double var = 0.0;
  for (double d : mean_dist) var += (d - mean) * (d - mean);
  const double stddev = std::sqrt(var / static_cast<double>(n - 1));
  const double limit = mean + std_ratio * stddev;
  std::vector<std::size_t> keep;
  keep.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (mean_dist[i] <= limit) keep.push_back(i);
  }
  return cloud.select(keep);
}

}  // namespace georeg::registration
