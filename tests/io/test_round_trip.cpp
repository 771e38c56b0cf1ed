// write -> read through the public dispatch API for every format and encoding, the float32/float64
// choice (Auto at scanner and UTM scale, refused Float32), NaN points, and failure leaving no file.

#include "io/point_cloud_io.hpp"
#include "core/constants.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace georeg::io {
namespace {

using test::as_float;

struct RoundTripCase {
  const char* name;
  const char* ext;
  WriteOptions options;
  bool float32;         // coordinates stored as float32
  bool all_attributes;  // else only intensity survives (KITTI, uos)
};

void PrintTo(const RoundTripCase& c, std::ostream* os) { *os << c.name; }

class RoundTrip : public ::testing::TestWithParam<RoundTripCase> {};

TEST_P(RoundTrip, PreservesCoordinatesAndAttributes) {
  const RoundTripCase& tc = GetParam();
  test::ScratchDir dir;
  const PointCloud cloud = test::synthetic_cloud(300);
  const std::string path = dir.file(std::string("cloud") + tc.ext);
  write_point_cloud(path, cloud, tc.options);
  const PointCloud back = read_point_cloud(path);
  ASSERT_EQ(back.size(), cloud.size());
  ASSERT_EQ(back.has_intensity(), true);
  const bool uos = std::string(tc.ext) == ".3d";  // cm <-> m scaling: not bit-exact by nature
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double want = tc.float32 ? as_float(cloud.points[i][k]) : cloud.points[i][k];
      if (uos) {
        ASSERT_NEAR(back.points[i][k], want, 1e-12) << "point " << i;
      } else {
        ASSERT_EQ(back.points[i][k], want) << "point " << i << " axis " << k;
      }
    }
    ASSERT_EQ(back.intensity[i], cloud.intensity[i]) << i;
  }
  ASSERT_EQ(back.has_time() && back.has_ring() && back.has_rgb() && back.has_normals(), tc.all_attributes);
  if (!tc.all_attributes) return;
  EXPECT_EQ(back.time, cloud.time);  // float64 in every format
  EXPECT_EQ(back.ring, cloud.ring);
  EXPECT_EQ(back.rgb, cloud.rgb);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double want = tc.float32 ? as_float(cloud.normals[i][k]) : cloud.normals[i][k];
      ASSERT_EQ(back.normals[i][k], want) << "normal " << i;
    }
  }
}

constexpr WriteOptions kAsciiF32{false, CoordinatePrecision::Float32};
constexpr WriteOptions kAsciiF64{false, CoordinatePrecision::Float64};
constexpr WriteOptions kBinaryF32{true, CoordinatePrecision::Float32};
constexpr WriteOptions kBinaryF64{true, CoordinatePrecision::Float64};

INSTANTIATE_TEST_SUITE_P(
    AllFormats, RoundTrip,
    ::testing::Values(RoundTripCase{"pcd_ascii_f32", ".pcd", kAsciiF32, true, true},
                      RoundTripCase{"pcd_ascii_f64", ".pcd", kAsciiF64, false, true},
                      RoundTripCase{"pcd_binary_f32", ".pcd", kBinaryF32, true, true},
                      RoundTripCase{"pcd_binary_f64", ".pcd", kBinaryF64, false, true},
                      RoundTripCase{"ply_ascii_f32", ".ply", kAsciiF32, true, true},
                      RoundTripCase{"ply_ascii_f64", ".ply", kAsciiF64, false, true},
                      RoundTripCase{"ply_binary_f32", ".ply", kBinaryF32, true, true},
                      RoundTripCase{"ply_binary_f64", ".PLY", kBinaryF64, false, true},
                      RoundTripCase{"xyz", ".xyz", {}, false, true},
                      RoundTripCase{"csv", ".csv", {}, false, true},
                      RoundTripCase{"kitti_bin", ".bin", {}, true, false},
                      RoundTripCase{"uos_3d", ".3d", {}, false, false}),
    [](const ::testing::TestParamInfo<RoundTripCase>& info) { return std::string(info.param.name); });

TEST(Precision, AutoChoosesFloat32AtScannerScale) {
  test::ScratchDir dir;
  const PointCloud cloud = test::synthetic_cloud(50, false);
  write_point_cloud(dir.file("a.pcd"), cloud, {true, CoordinatePrecision::Auto});
  EXPECT_NE(test::read_text(dir.file("a.pcd")).find("SIZE 4 4 4\nTYPE F F F\n"), std::string::npos);
  write_point_cloud(dir.file("a.ply"), cloud, {true, CoordinatePrecision::Auto});
  EXPECT_NE(test::read_text(dir.file("a.ply")).find("property float x\n"), std::string::npos);
}

TEST(Precision, AutoChoosesFloat64AtUtmScaleAndRoundTrips) {
  test::ScratchDir dir;
  PointCloud cloud = test::synthetic_cloud(50, true, 500000.1234, 5400000.5678);
  cloud.points[0] = {500000.1234, 5400000.5678, 312.5};
  for (const char* ext : {".pcd", ".ply"}) {
    for (bool binary : {true, false}) {
      const std::string path = dir.file(std::string(binary ? "bin" : "txt") + ext);
      write_point_cloud(path, cloud, {binary, CoordinatePrecision::Auto});
      const std::string text = test::read_text(path);
      EXPECT_TRUE(text.find("SIZE 8 8 8") != std::string::npos || text.find("property double x") != std::string::npos)
          << path;
      const PointCloud back = read_point_cloud(path);
      ASSERT_EQ(back.size(), cloud.size());
      double worst = 0.0;
      for (std::size_t i = 0; i < cloud.size(); ++i) worst = std::max(worst, (back.points[i] - cloud.points[i]).norm());
      EXPECT_LE(worst, 1e-4) << path;
      EXPECT_EQ(back.points[0], cloud.points[0]) << path << ": float64 must be bit-exact";
    }
  }
}

TEST(Precision, Float32AtUtmScaleIsRefusedAndLeavesNoFile) {
  test::ScratchDir dir;
  const PointCloud cloud = test::synthetic_cloud(5, false, 500000.1234, 5400000.5678);
  for (const char* name : {"utm.pcd", "utm.ply"}) {
    test::expect_input_error([&] { write_point_cloud(dir.file(name), cloud, {true, CoordinatePrecision::Float32}); },
                             {name, "point 0", "float32", "0.1 mm"});
  }
  EXPECT_EQ(dir.entries(), 0u);
}

TEST(RoundTrip, NaNPointsOfOrganisedCloudsSurvive) {
  test::ScratchDir dir;
  PointCloud cloud = test::synthetic_cloud(4, false);
  cloud.points[1].setConstant(std::numeric_limits<double>::quiet_NaN());
  for (const char* name : {"n.pcd", "n.ply", "n.xyz", "n.bin"}) {
    for (bool binary : {true, false}) {
      write_point_cloud(dir.file(name), cloud, {binary, CoordinatePrecision::Auto});
      const PointCloud back = read_point_cloud(dir.file(name));
      ASSERT_EQ(back.size(), 4u) << name;
      EXPECT_TRUE(back.points[1].array().isNaN().all()) << name;
      EXPECT_TRUE(back.points[2].allFinite()) << name;
    }
  }
}

TEST(RoundTrip, AttributesSurvivePcdToPlyToPcd) {
  test::ScratchDir dir;
  const PointCloud cloud = test::synthetic_cloud(20);
  write_point_cloud(dir.file("a.pcd"), cloud, {true, CoordinatePrecision::Float64});
  write_point_cloud(dir.file("b.ply"), read_point_cloud(dir.file("a.pcd")), {false, CoordinatePrecision::Float64});
  write_point_cloud(dir.file("c.pcd"), read_point_cloud(dir.file("b.ply")), {false, CoordinatePrecision::Float64});
  const PointCloud back = read_point_cloud(dir.file("c.pcd"));
  EXPECT_EQ(back.points, cloud.points);
  EXPECT_EQ(back.intensity, cloud.intensity);
  EXPECT_EQ(back.time, cloud.time);
  EXPECT_EQ(back.ring, cloud.ring);
  EXPECT_EQ(back.rgb, cloud.rgb);
  EXPECT_EQ(back.normals, cloud.normals);
}

TEST(RoundTrip, EmptyCloudInHeaderedFormats) {
  test::ScratchDir dir;
  for (const char* name : {"e.pcd", "e.ply"}) {
    write_point_cloud(dir.file(name), PointCloud{});
    EXPECT_TRUE(read_point_cloud(dir.file(name)).empty()) << name;
  }
  write_point_cloud(dir.file("e.csv"), PointCloud{});
  EXPECT_TRUE(read_point_cloud(dir.file("e.csv")).empty());
}

TEST(Dispatch, FormatFromExtensionIsCaseInsensitive) {
  EXPECT_EQ(format_from_extension("a/b.PCD"), CloudFormat::Pcd);
  EXPECT_EQ(format_from_extension("b.Ply"), CloudFormat::Ply);
  EXPECT_EQ(format_from_extension("000000.bin"), CloudFormat::KittiBin);
  EXPECT_EQ(format_from_extension("scan000.3d"), CloudFormat::Uos3d);
  for (const char* p : {"x.xyz", "x.TXT", "x.csv"}) EXPECT_EQ(format_from_extension(p), CloudFormat::Xyz) << p;
  EXPECT_EQ(format_from_extension("cloud.LAS"), CloudFormat::Las);
  test::expect_input_error([] { format_from_extension("cloud.laz"); }, {"cloud.laz", "LAZ not supported yet"});
  test::expect_input_error([] { format_from_extension("cloud.e57"); }, {"cloud.e57", "unknown point-cloud file extension '.e57'"});
  test::expect_input_error([] { format_from_extension("dir.v2/cloud"); }, {"dir.v2/cloud", "(none)"});
}

TEST(Dispatch, ExplicitFormatOverridesExtension) {
  test::ScratchDir dir;
  const PointCloud cloud = test::synthetic_cloud(3, false);
  write_point_cloud(dir.file("cloud.dat"), cloud, {}, CloudFormat::Ply);
  EXPECT_EQ(read_point_cloud(dir.file("cloud.dat"), CloudFormat::Ply).size(), 3u);
}

TEST(Dispatch, WriteIntoMissingDirectoryFailsCleanly) {
  test::ScratchDir dir;
  const std::string path = dir.file("no/such/dir/a.pcd");
  test::expect_input_error([&] { write_point_cloud(path, test::synthetic_cloud(3)); }, {path, "cannot create"});
  EXPECT_EQ(dir.entries(), 0u);
}

TEST(Dispatch, InconsistentCloudIsRefused) {
  test::ScratchDir dir;
  PointCloud cloud = test::synthetic_cloud(3, false);
  cloud.intensity = {1.0f};
  test::expect_input_error([&] { write_point_cloud(dir.file("bad.ply"), cloud); }, {"bad.ply", "intensity"});
  EXPECT_EQ(dir.entries(), 0u);
}

}  // namespace
}  // namespace georeg::io

TEST(PointCloud, TransformedMovesPointsRotatesNormalsKeepsAttributes) {
  georeg::io::PointCloud c;
  c.points = {{1, 0, 0}, {0, 2, 0}};
  c.normals = {{0, 0, 1}, {1, 0, 0}};
  c.intensity = {5.0f, 7.0f};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(georeg::kPi / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(10, 20, 30);
  const georeg::io::PointCloud m = c.transformed(T);
  EXPECT_LT((m.points[0] - Eigen::Vector3d(11, 20, 30)).norm(), 1e-12);
  EXPECT_LT((m.points[1] - Eigen::Vector3d(10, 20, 32)).norm(), 1e-12);
  EXPECT_LT((m.normals[0] - Eigen::Vector3d(0, -1, 0)).norm(), 1e-12);  // rotated, not translated
  EXPECT_LT((m.normals[1] - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);
  EXPECT_EQ(m.intensity, c.intensity);
}
