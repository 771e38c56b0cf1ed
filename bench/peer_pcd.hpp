#pragma once
// PCL's binary PCD as the reference figure of bench_las (memory and speed). PCL headers
// stay in peer_pcl_pcd.cpp; this header is all bench_las.cpp sees. Built only when PCL 1.13 is
// found (bench/las.cmake defines GEOREG_BENCH_HAVE_PCL=1 then).

#include <cstddef>
#include <string>
#include <vector>

namespace georeg::bench {

/// One PCL PCD round: the write, then `runs` timed reads of the same file.
struct PclPcdTiming {
  std::size_t points = 0;
  double write_s = 0.0;              ///< pcl::io::savePCDFileBinary, including the cloud fill
  std::vector<double> read_s;        ///< pcl::io::loadPCDFile<pcl::PointXYZI>, one per run
  double checksum = 0.0;             ///< sum of x + y + z + intensity over the last read (float)
  std::string version;               ///< "PCL 1.13.0"
};

/// Writes `xyzi` (interleaved x, y, z, intensity floats, 4 per point) as a binary PCD of
/// pcl::PointXYZI at `path` (the file is left for the caller to read with its own reader and to
/// remove), then times `runs` loads of it. Throws std::runtime_error if PCL fails.
PclPcdTiming pcl_pcd_write_and_read(const std::string& path, const std::vector<float>& xyzi, int runs);

}  // namespace georeg::bench
