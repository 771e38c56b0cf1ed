// Files that parse but are suspect are read and their fault named (PointCloud::warnings), never
// accepted silently: a LAS scale factor that is negative or denormal, a KITTI frame of NaN points,
// a binary PLY whose header leaves bytes unaccounted for.

#include "io/kitti_bin.hpp"
#include "io/las.hpp"
#include "io/ply.hpp"
#include "io/point_cloud_io.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <string>

using namespace georeg;

namespace {

bool has_warning(const io::PointCloud& c, const std::string& phrase) {
  for (const std::string& w : c.warnings) {
    if (w.find(phrase) != std::string::npos) return true;
  }
  return false;
}

/// A small LAS file whose x scale factor (header byte 131, a double) is replaced by `scale`.
std::string las_with_x_scale(const test::ScratchDir& dir, const std::string& name, double scale) {
  const std::string path = dir.file(name);
  io::write_las(path, test::synthetic_cloud(10, false));
  std::string bytes = test::read_text(path);
  std::memcpy(&bytes[131], &scale, sizeof scale);
  return dir.write(name, bytes);
}

}  // namespace

TEST(SuspectInput, NegativeLasScaleIsReadAndNamed) {
  const test::ScratchDir dir;
  const io::PointCloud c = io::read_point_cloud(las_with_x_scale(dir, "negative.las", -0.001));
  EXPECT_EQ(c.size(), 10u);
  EXPECT_TRUE(has_warning(c, "x scale factor")) << (c.warnings.empty() ? "no warning" : c.warnings.front());
  EXPECT_TRUE(has_warning(c, "negative"));
}

TEST(SuspectInput, DenormalLasScaleIsReadAndNamed) {
  const test::ScratchDir dir;
  const io::PointCloud c = io::read_point_cloud(las_with_x_scale(dir, "denormal.las", 1e-310));
  EXPECT_TRUE(has_warning(c, "denormal")) << (c.warnings.empty() ? "no warning" : c.warnings.front());
}

TEST(SuspectInput, KittiFrameOfNanPointsIsNamed) {
  const test::ScratchDir dir;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::string bytes;
  for (int k = 0; k < 3; ++k) {
    const float record[4] = {nan, nan, nan, 0.5f};
    bytes.append(reinterpret_cast<const char*>(record), sizeof record);
  }
  const io::PointCloud c = io::read_point_cloud(dir.write("nan.bin", bytes));
  EXPECT_EQ(c.size(), 3u);
  EXPECT_TRUE(has_warning(c, "all 3 points")) << (c.warnings.empty() ? "no warning" : c.warnings.front());
}

TEST(SuspectInput, PlyBytesBeyondTheHeadersTypesAreNamed) {
  const test::ScratchDir dir;
  const std::string path = dir.file("trailing.ply");
  io::write_point_cloud(path, test::synthetic_cloud(20, false));
  const io::PointCloud clean = io::read_point_cloud(path);
  EXPECT_TRUE(clean.warnings.empty()) << clean.warnings.front();
  const io::PointCloud c = io::read_point_cloud(dir.write("trailing.ply", test::read_text(path) + "12345"));
  EXPECT_EQ(c.size(), 20u);
  EXPECT_TRUE(has_warning(c, "5 bytes after the last element")) << (c.warnings.empty() ? "no warning" : c.warnings.front());
}

TEST(SuspectInput, WritingLazSaysWhatToDoInstead) {
  const test::ScratchDir dir;
  test::expect_input_error([&] { io::write_point_cloud(dir.file("out.laz"), test::synthetic_cloud(5, false)); },
                           {"out.laz", "writing LAZ is not supported yet", ".las"});
  EXPECT_EQ(dir.entries(), 0u);
}
