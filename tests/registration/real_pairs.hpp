#pragma once
// The real scan pairs of the registration tests, read once per test binary from GEOREG_DATA:
// the HDL-32E pair (reference from small_gicp, see its README) and the 3DMatch pair.

#include "io/matrix_text.hpp"
#include "io/point_cloud_io.hpp"
#include "support/data.hpp"

#include <Eigen/Geometry>

#include <string>

namespace georeg::test {

struct ScanPair {
  io::PointCloud source, target;
  Eigen::Isometry3d T_target_source;  ///< reference
};

inline const ScanPair& hdl32_pair() {
  static const ScanPair p = [] {
    const std::string dir = data_path("pointclouds/hdl32_lidar_pair_koide/small_gicp/");
    return ScanPair{io::read_point_cloud(dir + "source.ply"), io::read_point_cloud(dir + "target.ply"),
                    io::read_transform_text(dir + "T_target_source.txt")};
  }();
  return p;
}

inline const ScanPair& three_d_match_pair() {
  static const ScanPair p = [] {
    const std::string dir = data_path("pointclouds/3dmatch_pair_geotransformer_demo/");
    return ScanPair{io::read_point_cloud(dir + "src.ply"), io::read_point_cloud(dir + "ref.ply"),
                    io::read_transform_text(dir + "T_ref_src.txt")};
  }();
  return p;
}

}  // namespace georeg::test
