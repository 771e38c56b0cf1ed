// 3DTK uos .3d scans and poses: the left-handed cm frame converted to georeg's right-handed metres.

#include "io/uos_3d.hpp"
#include "io_test_util.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace georeg::io {
namespace {

// The row-major 4x4 blocks of derived_T_scan000_from_scanNNN.txt, keyed "scan001 pose" etc.
std::map<std::string, Eigen::Matrix4d> derived_poses() {
  std::ifstream in(test::data_path("pointclouds/3dtk_uos_scans/derived_T_scan000_from_scanNNN.txt"));
  std::map<std::string, Eigen::Matrix4d> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
      std::string row;
      std::getline(in, row);
      std::istringstream s(row);
      for (int c = 0; c < 4; ++c) s >> m(r, c);
    }
    out[line] = m;
  }
  return out;
}

TEST(Uos3d, ReadsScan000InGeoregFrame) {
  const PointCloud c = read_uos_3d(test::data_path("pointclouds/3dtk_uos_scans/scan000.3d"));
  ASSERT_EQ(c.size(), 81360u);
  EXPECT_FALSE(c.has_intensity());
  // Line 1 "10.1 0 0" (cm, x right): 10.1 cm to the right = y_georeg -0.101 m.
  EXPECT_EQ(c.points[0], Eigen::Vector3d(0.0, -10.1 / 100.0, 0.0));
  // Line 5000 "-44.6793 -11.1734 12.4181".
  EXPECT_NEAR((c.points[4999] - Eigen::Vector3d(0.124181, 0.446793, -0.111734)).norm(), 0.0, 1e-15);
}

TEST(Uos3d, ToleratesGridLineAndReadsReflectance) {
  test::ScratchDir dir;
  const std::string path = dir.write("scan.3d", "360 x 225\n100 200 300 0.5\n-1 -2 -3 7\n");
  const PointCloud c = read_uos_3d(path);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.points[0], Eigen::Vector3d(3.0, -1.0, 2.0));
  ASSERT_TRUE(c.has_intensity());
  EXPECT_EQ(c.intensity[1], 7.0f);
  test::expect_input_error([&] { read_uos_3d(dir.write("short.3d", "1 2 3 4\n1 2 3\n")); },
                           {"short.3d", "line 2", "expected 4"});
}

TEST(Uos3d, AxisMapFlipsHandednessOnlyForPoints) {
  const Eigen::Matrix3d c = uos_axes_to_georeg();
  EXPECT_DOUBLE_EQ(c.determinant(), -1.0);
  // uos forward (z), up (y), right (x) are georeg +x, +z, -y.
  EXPECT_EQ(uos_point_to_georeg({0, 0, 100}), Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(uos_point_to_georeg({0, 100, 0}), Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(uos_point_to_georeg({100, 0, 0}), Eigen::Vector3d(0, -1, 0));
  const Eigen::Vector3d p(1.25, -3.5, 7.0);
  EXPECT_EQ(uos_point_to_georeg(georeg_point_to_uos(p)), p);
}

TEST(Uos3d, DerivedPosesBecomeProperRotationsInGeoregFrame) {
  const auto poses = derived_poses();
  ASSERT_EQ(poses.size(), 6u);
  for (const auto& [name, T] : poses) {
    const Eigen::Isometry3d g = uos_pose_to_georeg(T);
    EXPECT_NEAR(g.linear().determinant(), 1.0, 1e-12) << name;
    EXPECT_LT((g.linear().transpose() * g.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12) << name;
    // The rotation angle is frame-independent.
    const double angle_uos = Eigen::AngleAxisd(Eigen::Matrix3d(T.topLeftCorner<3, 3>())).angle();
    EXPECT_NEAR(Eigen::AngleAxisd(g.linear()).angle(), angle_uos, 1e-5) << name;
    // Transforming a converted point equals converting the transformed point.
    const Eigen::Vector3d p_cm(123.0, -45.0, 678.0);
    const Eigen::Vector3d moved_cm = (T * p_cm.homogeneous()).head<3>();
    EXPECT_LT((g * uos_point_to_georeg(p_cm) - uos_point_to_georeg(moved_cm)).norm(), 1e-4) << name;
  }
  // README: scan001 is 1.57 m from scan000 along uos +z (forward) = georeg +x.
  const Eigen::Isometry3d t1 = uos_pose_to_georeg(poses.at("scan001 pose"));
  EXPECT_NEAR(t1.translation().x(), 1.56917, 1e-12);
  EXPECT_NEAR(t1.translation().y(), 0.0310605, 1e-12);
  EXPECT_NEAR(t1.translation().z(), -0.0750803, 1e-12);
}

TEST(Uos3d, RejectsImproperPose) {
  Eigen::Matrix4d mirror = Eigen::Matrix4d::Identity();
  mirror(0, 0) = -1.0;
  EXPECT_THROW(uos_pose_to_georeg(mirror), std::invalid_argument);
}

}  // namespace
}  // namespace georeg::io
