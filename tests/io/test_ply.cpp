// PLY reader on the real files (ascii with range_grid, binary float, binary double), element
// skipping with list properties, big-endian data, and cross-format identity with the PCD copy.

#include "io/pcd.hpp"
#include "io/ply.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <utility>

namespace georeg::io {
namespace {

using test::data_path;

TEST(Ply, ReadsStanfordBunnyScansSkippingRangeGrid) {
  // ascii, CRLF line ends, obj_info lines, element range_grid (list uchar int) after the vertices.
  const std::pair<const char*, std::size_t> scans[] = {
      {"bun000", 40256}, {"bun045", 40097}, {"bun090", 30379}, {"bun180", 40251}, {"bun270", 31701},
      {"bun315", 35336}, {"chin", 37738},   {"ear_back", 32193}, {"top2", 38298}, {"top3", 36023},
  };
  for (const auto& [name, count] : scans) {
    const PointCloud c = read_ply(data_path(std::string("pointclouds/stanford_bunny_scans/") + name + ".ply"));
    EXPECT_EQ(c.size(), count) << name;
    EXPECT_FALSE(c.has_intensity() || c.has_normals() || c.has_rgb()) << name;
    if (std::string(name) == "bun000") {
      ASSERT_EQ(c.size(), 40256u);
      const auto f = [](double v) { return test::as_float(v); };  // "property float": float32 values
      EXPECT_EQ(c.points.front(), Eigen::Vector3d(f(-0.06325), f(0.0359793), f(0.0420873)));
      EXPECT_EQ(c.points.back(), Eigen::Vector3d(f(-0.018), f(0.18794), f(-0.0197253)));
    }
  }
}

TEST(Ply, BinaryFloatHdl32IsBitIdenticalToPcdCopy) {
  // README: the small_gicp PLYs (x y z scalar_intensity, CloudCompare) hold the fast_gicp PCD points.
  const std::pair<const char*, const char*> pairs[] = {{"small_gicp/target.ply", "fast_gicp/251370668.pcd"},
                                                       {"small_gicp/source.ply", "fast_gicp/251371071.pcd"}};
  for (const auto& [ply, pcd] : pairs) {
    const PointCloud a = read_ply(data_path(std::string("pointclouds/hdl32_lidar_pair_koide/") + ply));
    const PointCloud b = read_pcd(data_path(std::string("pointclouds/hdl32_lidar_pair_koide/") + pcd));
    ASSERT_EQ(a.size(), b.size()) << ply;
    ASSERT_TRUE(a.has_intensity()) << "scalar_intensity should map to intensity";
    std::size_t differing = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      differing += (a.points[i] != b.points[i] || a.intensity[i] != b.intensity[i]) ? 1 : 0;
    }
    EXPECT_EQ(differing, 0u) << ply;
  }
  const PointCloud target = read_ply(data_path("pointclouds/hdl32_lidar_pair_koide/small_gicp/target.ply"));
  EXPECT_EQ(target.size(), 69088u);
  EXPECT_EQ(target.points.back(), Eigen::Vector3d(-0.004370204173028469, 1.9261064529418945, 0.3628981113433838));
  EXPECT_EQ(target.intensity.back(), 36.0f);
}

TEST(Ply, ReadsBinaryDouble3dMatchFragments) {
  const PointCloud ref = read_ply(data_path("pointclouds/3dmatch_pair_geotransformer_demo/ref.ply"));
  ASSERT_EQ(ref.size(), 18977u);
  EXPECT_EQ(ref.points[0], Eigen::Vector3d(0.04799997806549072, 0.21599996089935303, 0.800000011920929));
  EXPECT_EQ(read_ply(data_path("pointclouds/3dmatch_pair_geotransformer_demo/src.ply")).size(), 15953u);
}

// A file with a face element (list property) BEFORE the vertices, vertex properties in an unusual
// order with an unknown one and a vertex list, in each of the three encodings.
std::string skip_test_header(const char* format) {
  return std::string("ply\nformat ") + format +
         " 1.0\ncomment faces first\nelement face 2\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
         "element vertex 2\nproperty double z\nproperty float confidence\nproperty uchar red\nproperty uchar green\n"
         "property uchar blue\nproperty list uint8 float32 extra\nproperty float64 y\nproperty ushort ring\n"
         "property float x\nproperty float reflectance\nproperty double gps_time\nproperty float nx\nproperty float ny\n"
         "property float nz\nelement edge 1\nproperty int vertex1\nend_header\n";
}

template <typename T>
void put(std::string& out, T v, bool big) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  out.append(b, sizeof(T));
}

std::string skip_test_binary(bool big) {
  std::string d;
  // faces: 3 indices + flags, then 0 indices + flags
  put<std::uint8_t>(d, 3, big);
  for (int k : {0, 1, 2}) put<std::int32_t>(d, k, big);
  put<std::uint8_t>(d, 9, big);
  put<std::uint8_t>(d, 0, big);
  put<std::uint8_t>(d, 9, big);
  for (int i = 0; i < 2; ++i) {
    put<double>(d, 3.25 + i, big);
    put<float>(d, 0.5f, big);
    for (std::uint8_t c : {10, 20, 30}) put<std::uint8_t>(d, static_cast<std::uint8_t>(c + i), big);
    put<std::uint8_t>(d, static_cast<std::uint8_t>(i), big);  // list length 0 or 1
    if (i == 1) put<float>(d, 77.0f, big);
    put<double>(d, -2.125, big);
    put<std::uint16_t>(d, static_cast<std::uint16_t>(5 + i), big);
    put<float>(d, 1.5f + static_cast<float>(i), big);
    put<float>(d, 0.25f, big);
    put<double>(d, 400000.5 + i, big);
    for (float n : {0.0f, 0.5f, -0.75f}) put<float>(d, n, big);
  }
  put<std::int32_t>(d, 1, big);  // edge
  return d;
}

void expect_skip_test_cloud(const PointCloud& c) {
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3d(2.5, -2.125, 4.25));
  EXPECT_EQ(c.rgb[1], (std::array<std::uint8_t, 3>{11, 21, 31}));
  EXPECT_EQ(c.ring[1], 6);
  EXPECT_EQ(c.intensity[0], 0.25f);
  EXPECT_EQ(c.time[1], 400001.5);
  EXPECT_EQ(c.normals[0], Eigen::Vector3d(0.0, 0.5, -0.75));
}

TEST(Ply, SkipsElementsAndListsInAllEncodings) {
  test::ScratchDir dir;
  expect_skip_test_cloud(read_ply(dir.write("le.ply", skip_test_header("binary_little_endian") + skip_test_binary(false))));
  expect_skip_test_cloud(read_ply(dir.write("be.ply", skip_test_header("binary_big_endian") + skip_test_binary(true))));
  const std::string ascii = skip_test_header("ascii") +
                            "3 0 1 2 9\n0 9\n"
                            "3.25 0.5 10 20 30 0 -2.125 5 1.5 0.25 400000.5 0 0.5 -0.75\r\n"
                            "\n"
                            "4.25 0.5 11 21 31 1 77 -2.125 6 2.5 0.25 400001.5 0 0.5 -0.75\n"
                            "1\n";
  expect_skip_test_cloud(read_ply(dir.write("ascii.ply", ascii)));
}

TEST(Ply, WriterUsesFloatOrDoubleProperties) {
  test::ScratchDir dir;
  const PointCloud cloud = test::synthetic_cloud(4);
  write_ply(dir.file("f.ply"), cloud, {true, CoordinatePrecision::Auto});
  const std::string f = test::read_text(dir.file("f.ply"));
  EXPECT_NE(f.find("format binary_little_endian 1.0\n"), std::string::npos);
  EXPECT_NE(f.find("element vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float intensity\n"
                   "property double time\nproperty ushort ring\nproperty uchar red\nproperty uchar green\n"
                   "property uchar blue\nproperty float nx\nproperty float ny\nproperty float nz\nend_header\n"),
            std::string::npos)
      << f;
  write_ply(dir.file("d.ply"), cloud, {false, CoordinatePrecision::Float64});
  const std::string d = test::read_text(dir.file("d.ply"));
  EXPECT_NE(d.find("format ascii 1.0\n"), std::string::npos);
  EXPECT_NE(d.find("property double x\n"), std::string::npos);
  EXPECT_NE(d.find("property double nz\n"), std::string::npos);
}

}  // namespace
}  // namespace georeg::io
