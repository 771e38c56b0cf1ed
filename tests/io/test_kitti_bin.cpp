// KITTI velodyne .bin: the six real HDL-64E frames and the format's size rule.

#include "io/kitti_bin.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>

namespace georeg::io {
namespace {

TEST(KittiBin, ReadsPatchworkFramesWithReadmeCounts) {
  const std::size_t counts[] = {124668, 124605, 124478, 124167, 123969, 123924};
  for (int f = 0; f < 6; ++f) {
    const std::string path =
        test::data_path("pointclouds/hdl64_kitti_format_sequence_patchworkpp/velodyne/00000" + std::to_string(f) + ".bin");
    const PointCloud c = read_kitti_bin(path);
    EXPECT_EQ(c.size(), counts[f]) << path;
    ASSERT_TRUE(c.has_intensity());
    if (f == 0) {  // checked with Python struct.unpack('<4f')
      EXPECT_EQ(c.points[0], Eigen::Vector3d(52.89794158935547, 0.02298973873257637, 1.9979945421218872));
      EXPECT_EQ(c.intensity[0], 0.07999999821186066f);
    }
  }
}

TEST(KittiBin, WritesZeroReflectanceWhenCloudHasNone) {
  test::ScratchDir dir;
  PointCloud c = test::synthetic_cloud(5, /*all_attributes=*/false);
  write_kitti_bin(dir.file("a.bin"), c);
  const PointCloud back = read_kitti_bin(dir.file("a.bin"));
  ASSERT_EQ(back.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(back.intensity[i], 0.0f);
    EXPECT_EQ(back.points[i].x(), test::as_float(c.points[i].x()));
  }
}

TEST(KittiBin, RefusesCoordinatesFloat32WouldDamage) {
  test::ScratchDir dir;
  const PointCloud utm = test::synthetic_cloud(3, false, 500000.1234, 5400000.5678);
  test::expect_input_error([&] { write_kitti_bin(dir.file("utm.bin"), utm); }, {"utm.bin", "point 0", "0.1 mm"});
  EXPECT_EQ(dir.entries(), 0u) << "a refused write must leave no file";
}

}  // namespace
}  // namespace georeg::io
