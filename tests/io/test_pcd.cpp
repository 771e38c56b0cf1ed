// PCD reader on the real files (one per DATA encoding and header version) and PCD-specific writing.

#include "io/pcd.hpp"
#include "io/text_parse.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

namespace georeg::io {
namespace {

using test::data_path;

TEST(Pcd, ReadsBinaryHdl32Frames) {
  // DATA binary, x y z intensity float32. Values checked with Python struct.
  const PointCloud target = read_pcd(data_path("pointclouds/hdl32_lidar_pair_koide/fast_gicp/251370668.pcd"));
  ASSERT_EQ(target.size(), 69088u);
  ASSERT_TRUE(target.has_intensity());
  EXPECT_FALSE(target.has_rgb() || target.has_normals() || target.has_time() || target.has_ring());
  EXPECT_EQ(target.points[0], Eigen::Vector3d(0.0031398916617035866, 2.570034980773926, -1.5241568088531494));
  EXPECT_EQ(target.intensity[0], 68.0f);
  EXPECT_EQ(read_pcd(data_path("pointclouds/hdl32_lidar_pair_koide/fast_gicp/251371071.pcd")).size(), 69792u);
}

TEST(Pcd, ReadsAsciiV07WithNormalsAndSkipsCurvature) {
  const PointCloud c = read_pcd(data_path("pointclouds/pcl_test_clouds/bun0.pcd"));
  ASSERT_EQ(c.size(), 397u);
  ASSERT_TRUE(c.has_normals());
  EXPECT_FALSE(c.has_intensity());
  // Line 12: 0.0054215998 0.11349 0.040748999 -0.16884723 -0.45159745 -0.87609947 0.0030943851,
  // TYPE F SIZE 4: held as the float32 values the header declares (what DATA binary would give).
  const auto f = [](double v) { return test::as_float(v); };
  EXPECT_EQ(c.points[0], Eigen::Vector3d(f(0.0054215998), f(0.11349), f(0.040748999)));
  EXPECT_EQ(c.normals[0], Eigen::Vector3d(f(-0.16884723), f(-0.45159745), f(-0.87609947)));
}

TEST(Pcd, ReadsVersion05HeadersWithoutViewpoint) {
  const PointCloud bun4 = read_pcd(data_path("pointclouds/pcl_test_clouds/bun4.pcd"));
  ASSERT_EQ(bun4.size(), 361u);
  EXPECT_EQ(bun4.points[1], Eigen::Vector3d(test::as_float(0.051684), test::as_float(0.12201), test::as_float(0.066413)));
  EXPECT_EQ(read_pcd(data_path("pointclouds/pcl_test_clouds/bunny.pcd")).size(), 397u);
}

TEST(Pcd, ReadsBinaryKeypointsWithIntensity) {
  const PointCloud c = read_pcd(data_path("pointclouds/pcl_test_clouds/office1_keypoints.pcd"));
  ASSERT_EQ(c.size(), 1318u);
  EXPECT_EQ(c.points[0].x(), 3.6486306190490723);
  EXPECT_EQ(c.intensity[0], 0.9396741986274719f);
  EXPECT_EQ(read_pcd(data_path("pointclouds/pcl_test_clouds/office2_keypoints.pcd")).size(), 1123u);
}

TEST(Pcd, ReadsCompressedOrganisedCloudKeepingNaNs) {
  // binary_compressed (LZF), 640 x 480 organised, x y z rgb; values from an independent Python LZF decoder.
  const PointCloud c = read_pcd(data_path("pointclouds/pcl_test_clouds/office1.pcd"));
  ASSERT_EQ(c.size(), 307200u);
  ASSERT_TRUE(c.has_rgb());
  std::size_t finite = 0;
  for (const auto& p : c.points) finite += p.allFinite() ? 1 : 0;
  EXPECT_EQ(finite, 254456u);
  EXPECT_TRUE(std::isnan(c.points[0].x()));
  EXPECT_EQ(c.points[8979], Eigen::Vector3d(-2.2400128841400146, -1.6818710565567017, 3.9070000648498535));
  EXPECT_EQ(c.rgb[8979], (std::array<std::uint8_t, 3>{166, 157, 147}));
}

TEST(Pcd, ReadsCompressedRoomScans) {
  const PointCloud scan1 = read_pcd(data_path("pointclouds/pcl_room_scans_ndt/room_scan1.pcd"));
  ASSERT_EQ(scan1.size(), 112586u);
  EXPECT_EQ(scan1.points[0], Eigen::Vector3d(0.10718189924955368, 0.0529458187520504, 1.6857659816741943));
  EXPECT_EQ(read_pcd(data_path("pointclouds/pcl_room_scans_ndt/room_scan2.pcd")).size(), 112624u);
}

TEST(Pcd, SkipsUnknownFieldsWithCountAndPadding) {
  test::ScratchDir dir;
  // Record: x(F4) pad "_"(U1 x3) descriptor(F4 x2) y(F8) z(I2) ring(U2) rgb(U4) timestamp(F8) = 39 bytes.
  std::string body;
  const auto put = [&body](const auto& v) { body.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  for (int i = 0; i < 2; ++i) {
    put(1.5f + static_cast<float>(i));
    body.append(3, '\x7f');
    put(9.0f);
    put(-9.0f);
    put(2.25);
    put(static_cast<std::int16_t>(-3 - i));
    put(static_cast<std::uint16_t>(31));
    put(static_cast<std::uint32_t>(0x00102030u));
    put(1.7e9 + i);
  }
  const std::string path = dir.write("mixed.pcd",
                                     "VERSION 0.7\nFIELDS x _ descriptor y z ring rgb timestamp\nSIZE 4 1 4 8 2 2 4 8\n"
                                     "TYPE F U F F I U U F\nCOUNT 1 3 2 1 1 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA binary\n" +
                                         body);
  const PointCloud c = read_pcd(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3d(2.5, 2.25, -4.0));
  EXPECT_EQ(c.ring[0], 31);
  EXPECT_EQ(c.rgb[0], (std::array<std::uint8_t, 3>{0x10, 0x20, 0x30}));
  EXPECT_EQ(c.time[1], 1.7e9 + 1);
}

TEST(Pcd, AsciiRgbAcceptsIntegerWordAndLegacyFloat) {
  test::ScratchDir dir;
  float legacy = 0.0f;
  const std::uint32_t word = 0x00A0B0C0u;
  std::memcpy(&legacy, &word, 4);
  std::string legacy_text;
  append_number(legacy_text, legacy);
  const std::string path =
      dir.write("rgb.pcd", "VERSION .7\nFIELDS x y z rgb\nSIZE 4 4 4 4\nTYPE F F F F\nWIDTH 2\nPOINTS 2\nDATA ascii\n"
                           "1 2 3 " + std::to_string(word) + "\n4 5 6 " + legacy_text + "\n");
  const PointCloud c = read_pcd(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.rgb[0], (std::array<std::uint8_t, 3>{0xA0, 0xB0, 0xC0}));
  EXPECT_EQ(c.rgb[1], c.rgb[0]);
}

TEST(Pcd, WriterHeaderFollowsPclConventions) {
  test::ScratchDir dir;
  const PointCloud cloud = test::synthetic_cloud(3);
  write_pcd(dir.file("a.pcd"), cloud, {/*binary=*/false, CoordinatePrecision::Float32});
  const std::string text = test::read_text(dir.file("a.pcd"));
  EXPECT_NE(text.find("FIELDS x y z intensity time ring rgb normal_x normal_y normal_z\n"), std::string::npos) << text;
  EXPECT_NE(text.find("SIZE 4 4 4 4 8 2 4 4 4 4\nTYPE F F F F F U F F F F\n"), std::string::npos) << text;
  EXPECT_NE(text.find("WIDTH 3\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n"), std::string::npos);
}

}  // namespace
}  // namespace georeg::io
