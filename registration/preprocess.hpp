#pragma once
// Preprocessing of point clouds before registration: voxel-grid downsampling, range crop and
// statistical outlier removal. Every function returns a new cloud; the input is not modified.

#include "io/point_cloud.hpp"

namespace georeg::registration {

/// Hash-based voxel grid (O(n)): one point per occupied voxel of edge `voxel` [m], the centroid of
/// the points inside; intensity and time are averaged, ring / rgb / normals are dropped.
/// Output order is the order in which voxels are first met, so the result is deterministic.
/// Throws std::invalid_argument if voxel <= 0 or not finite. Non-finite points are skipped.
io::PointCloud voxel_downsample(const io::PointCloud& cloud, double voxel);

/// Keeps points whose distance from `origin` lies in [min_range, max_range] [m].
io::PointCloud range_crop(const io::PointCloud& cloud, double min_range, double max_range,
                          const Eigen::Vector3d& origin = Eigen::Vector3d::Zero());

/// Statistical outlier removal (Rusu et al. 2008): a point is removed if its mean distance to its
/// k nearest neighbours exceeds mean + std_ratio * stddev of that figure over the cloud.
io::PointCloud remove_statistical_outliers(const io::PointCloud& cloud, int k = 20,
                                           double std_ratio = 2.0, int threads = 1);

}  // namespace georeg::registration
