#pragma once
// The scan files a command works on: each argument is a point-cloud file, or a folder whose
// point-cloud files (by extension, see point_cloud_io.hpp) are taken in name order. Frame k of a
// georeferencing or odometry run is the k-th file of this list.

#include <string>
#include <vector>

namespace georeg::io {

/// Throws InputError naming the argument for a missing path, a file of an unknown extension (or
/// LAZ), and a folder without point-cloud files. An empty `files_or_folders` gives an empty list.
std::vector<std::string> list_scan_files(const std::vector<std::string>& files_or_folders);

}  // namespace georeg::io
