#pragma once
// Preprocessing of point clouds before registration: voxel-grid downsampling, range crop and
// statistical outlier removal. Every function returns a new cloud; the input is not modified.

#include "io/point_cloud.hpp"

#include <vector>

namespace georeg::registration {

/// Hash-based voxel grid (O(n)): one point per occupied voxel of edge `voxel` [m], the centroid of
/// the points inside; intensity and time are averaged, ring / rgb / normals are dropped.
/// Output order is the order in which voxels are first met, so the result is deterministic.
/// Throws std::invalid_argument if voxel <= 0 or not finite. Non-finite points are skipped.
io::PointCloud voxel_downsample(const io::PointCloud& cloud, double voxel);

/// Voxel-grid centroids for edges voxel * 2^l, l = 0..levels-1, in one pass over `points`:
/// the level-l voxel of a point is its level-0 voxel index shifted right by l (floor division),
/// so each coarse centroid is computed exactly from the sums of the finer voxels it holds.
/// Result[l] equals voxel_downsample at edge voxel * 2^l up to summation order. Centroids are
/// returned relative to `origin` (points - origin, without copying the input). Non-finite points
/// are skipped.
std::vector<std::vector<Eigen::Vector3d>> voxel_pyramid(const std::vector<Eigen::Vector3d>& points,
                                                        double voxel, int levels,
                                                        const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

/// Keeps points whose distance from `origin` lies in [min_range, max_range] [m].
io::PointCloud range_crop(const io::PointCloud& cloud, double min_range, double max_range,
                          const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

/// Statistical outlier removal (Rusu et al. 2008): a point is removed if its mean distance to its
/// k nearest neighbours exceeds mean + std_ratio * stddev of that figure over the cloud.
io::PointCloud remove_statistical_outliers(const io::PointCloud& cloud, int k = 20,
                                           double std_ratio = 2.0, int threads = 1);

}  // namespace georeg::registration
