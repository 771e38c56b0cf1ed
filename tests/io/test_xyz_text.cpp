// Text point lists: separators, comments, header-mapped columns, and the writer's exact format.

#include "io/xyz_text.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>

namespace georeg::io {
namespace {

TEST(XyzText, ReadsWhitespaceAndCommaSeparatedWithComments) {
  test::ScratchDir dir;
  const std::string path = dir.write("a.xyz",
                                     "# exported points\n// another comment\n\n"
                                     "1.5 2.5 3.5 10\n"
                                     "  4,5,\t6, 20\r\n"
                                     "+7e-1 -8 9.25 30 extra ignored\n");
  const PointCloud c = read_xyz_text(path);
  ASSERT_EQ(c.size(), 3u);
  ASSERT_TRUE(c.has_intensity());
  EXPECT_EQ(c.points[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(c.points[2], Eigen::Vector3d(0.7, -8, 9.25));
  EXPECT_EQ(c.intensity[2], 30.0f);
}

TEST(XyzText, HeaderMapsColumnsByName) {
  test::ScratchDir dir;
  const std::string path = dir.write("b.csv",
                                     "Time,label,Z,y,x,r,g,b,nx,ny,nz,intensity\n"
                                     "100.5,7,3,2,1,255,128,0,0,0,1,0.5\n");
  const PointCloud c = read_xyz_text(path);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.points[0], Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(c.time[0], 100.5);
  EXPECT_EQ(c.rgb[0], (std::array<std::uint8_t, 3>{255, 128, 0}));
  EXPECT_EQ(c.normals[0], Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(c.intensity[0], 0.5f);
  test::expect_input_error([&] { read_xyz_text(dir.write("noz.csv", "x,y,intensity\n1,2,3\n")); },
                           {"noz.csv", "line 1", "no column 'z'"});
  test::expect_input_error([&] { read_xyz_text(dir.write("short.txt", "1 2 3\n4 5\n")); },
                           {"short.txt", "line 2", "found 2 values, expected at least 3"});
}

TEST(XyzText, WriterHeaderAndShortestExactNumbers) {
  test::ScratchDir dir;
  PointCloud c;
  c.points = {{0.1, 500000.1234, 5400000.5678}};
  c.intensity = {0.1f};
  write_xyz_text(dir.file("w.csv"), c);
  EXPECT_EQ(test::read_text(dir.file("w.csv")), "x,y,z,intensity\n0.1,500000.1234,5400000.5678,0.1\n");
}

}  // namespace
}  // namespace georeg::io
