// PCL side of bench_las: binary PCD write and read of pcl::PointXYZI (see peer_pcd.hpp).

#include "bench/peer_pcd.hpp"

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/pcl_config.h>

#include <chrono>
#include <stdexcept>

namespace georeg::bench {

namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

PclPcdTiming pcl_pcd_write_and_read(const std::string& path, const std::vector<float>& xyzi, int runs) {
  PclPcdTiming r;
  r.points = xyzi.size() / 4;
  r.version = "PCL " PCL_VERSION_PRETTY;
  {
    const auto t0 = std::chrono::steady_clock::now();
    pcl::PointCloud<pcl::PointXYZI> cloud;
    cloud.resize(r.points);
    for (std::size_t i = 0; i < r.points; ++i) {
      pcl::PointXYZI& p = cloud[i];
      p.x = xyzi[4 * i];
      p.y = xyzi[4 * i + 1];
      p.z = xyzi[4 * i + 2];
      p.intensity = xyzi[4 * i + 3];
    }
    if (pcl::io::savePCDFileBinary(path, cloud) != 0) throw std::runtime_error("PCL could not write " + path);
    r.write_s = seconds_since(t0);
  }
  for (int run = 0; run < runs; ++run) {
    pcl::PointCloud<pcl::PointXYZI> cloud;
    const auto t0 = std::chrono::steady_clock::now();
    if (pcl::io::loadPCDFile<pcl::PointXYZI>(path, cloud) != 0) throw std::runtime_error("PCL could not read " + path);
    r.read_s.push_back(seconds_since(t0));
    if (cloud.size() != r.points) throw std::runtime_error("PCL read " + std::to_string(cloud.size()) + " points from " + path);
    if (run + 1 == runs) {
      double sum = 0.0;
      for (const auto& p : cloud) sum += static_cast<double>(p.x) + p.y + p.z + p.intensity;
      r.checksum = sum;
    }
  }
  return r;
}

}  // namespace georeg::bench
