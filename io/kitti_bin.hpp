#pragma once
// KITTI velodyne scans (.bin): a headerless array of little-endian float32 records
// (x, y, z [m], reflectance 0..1), 16 bytes per point.

#include "io/point_cloud.hpp"

#include <string>
#include <string_view>

namespace georeg::io {

/// Throws InputError naming the file if it is empty or its size is not a multiple of 16 bytes.
PointCloud read_kitti_bin(const std::string& path);

/// read_kitti_bin on a scan already in memory (read_kitti_bin reads the file, then calls this).
/// `name` stands for the file in error messages.
PointCloud read_kitti_bin_bytes(std::string_view bytes, const std::string& name);

/// Writes x y z and intensity (0 where the cloud has none). The format is float32 only, so a cloud
/// whose coordinates would move by more than 0.1 mm is refused with InputError (no file written).
void write_kitti_bin(const std::string& path, const PointCloud& cloud);

}  // namespace georeg::io
