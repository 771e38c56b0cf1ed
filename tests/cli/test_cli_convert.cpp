// `georeg convert` on the built binary: PCD -> LAS -> PLY / LAS keeps what the target format holds
// (inputs from GeorefCli, georef_fixture.hpp); a missing input or an unknown extension is one
// `error:` line.

#include "georef_fixture.hpp"
#include "io/las.hpp"
#include "io/point_cloud.hpp"
#include "io/point_cloud_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace fs = std::filesystem;

TEST_F(GeorefCli, ConvertKeepsWhatTheTargetHolds) {
  const std::string pcd = input("scans/frame_1.pcd");
  CliRun r = run("convert " + pcd + " " + path("a.las"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("200 points, dropped: ring\n"), std::string::npos) << r.out;
  const georeg::io::PointCloud las = georeg::io::read_las(path("a.las"));
  ASSERT_EQ(las.size(), 200u);
  ASSERT_TRUE(las.has_time() && las.has_intensity());
  for (int j = 0; j < kPoints; ++j) {
    ASSERT_LE((las.points[j] - scanner_point(j)).cwiseAbs().maxCoeff(), 0.5e-4 + 1e-12);
    ASSERT_EQ(las.time[j], point_time(1, j));
    ASSERT_EQ(las.intensity[j], 10 + j);
  }

  r = run("convert " + path("a.las") + " " + path("b.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("dropped: LAS record fields"), std::string::npos) << r.out;
  const georeg::io::PointCloud ply = georeg::io::read_point_cloud(path("b.ply"));
  ASSERT_EQ(ply.size(), 200u);
  EXPECT_LE((ply.points[17] - las.points[17]).cwiseAbs().maxCoeff(), 1e-4);  // float32 when lossless to 0.1 mm
  EXPECT_EQ(ply.time[17], las.time[17]);

  r = run("convert " + path("a.las") + " " + path("c.las"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("200 points (LAS 1.4, point format 6), dropped: nothing"), std::string::npos) << r.out;
  EXPECT_TRUE(georeg::io::read_las_file(path("c.las")).points.records ==
              georeg::io::read_las_file(path("a.las")).points.records);
  for (const char* f : {"a.las", "b.ply", "c.las"}) fs::remove(path(f));

  r = run("convert " + input("missing.pcd") + " " + path("x.las"));
  EXPECT_EQ(r.exit_code, 1);
  expect_error(r, {"missing.pcd"});
  r = run("convert " + pcd + " " + path("x.foo"));
  EXPECT_EQ(r.exit_code, 1);
  expect_error(r, {"x.foo", "unknown point-cloud file extension"});
}
