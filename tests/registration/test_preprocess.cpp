// Preprocessing (registration/preprocess/preprocess.hpp): voxel downsampling to centroids, its
// precision at UTM scale, the voxel pyramid against direct downsampling, range crop and
// statistical outlier removal.

#include "registration/preprocess/preprocess.hpp"
#include "simulated_scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

using namespace georeg;
using namespace georeg::registration;

namespace {

using test::simulated_scene;

}  // namespace

TEST(Preprocess, VoxelDownsampleGivesCentroidsPerVoxel) {
  io::PointCloud c;
  c.points = {{0.1, 0.1, 0.1}, {0.3, 0.3, 0.3}, {1.5, 0.5, 0.5}, {-0.5, 0.5, 0.5},
              {std::numeric_limits<double>::quiet_NaN(), 0, 0}};
  c.intensity = {1.0f, 3.0f, 5.0f, 7.0f, 9.0f};
  const io::PointCloud d = voxel_downsample(c, 1.0);
  ASSERT_EQ(d.size(), 3u);  // NaN skipped; first two share voxel (0,0,0)
  EXPECT_LT((d.points[0] - Eigen::Vector3d(0.2, 0.2, 0.2)).norm(), 1e-15);
  EXPECT_FLOAT_EQ(d.intensity[0], 2.0f);
  EXPECT_LT((d.points[2] - Eigen::Vector3d(-0.5, 0.5, 0.5)).norm(), 1e-15);
  EXPECT_THROW(voxel_downsample(c, 0.0), std::invalid_argument);
}

TEST(Preprocess, VoxelDownsampleKeepsPrecisionAtUtmScale) {
  io::PointCloud c;
  for (int i = 0; i < 1000; ++i) c.points.emplace_back(500000.0 + 0.01 * i, 5400000.0 + 0.013 * i, 300.0);
  const io::PointCloud d = voxel_downsample(c, 0.25);
  double sum = 0.0;
  for (const auto& p : d.points) sum += p.x();
  EXPECT_GT(d.size(), 40u);
  EXPECT_NEAR(sum / d.size(), 500000.0 + 0.01 * 499.5, 0.2);
}

TEST(Preprocess, VoxelPyramidLevelsEqualDirectDownsampling) {
  io::PointCloud c = simulated_scene(2000, 4, 0.01);
  for (auto& p : c.points) p -= Eigen::Vector3d(0.37, 0.11, 0.05);  // negative voxel indices too
  const Eigen::Vector3d origin(500000.0, 5400000.0, 300.0);
  io::PointCloud shifted = c;
  for (auto& p : shifted.points) p += origin;
  const auto pyramid = voxel_pyramid(shifted.points, 0.1, 3, origin);
  ASSERT_EQ(pyramid.size(), 3u);
  for (int l = 0; l < 3; ++l) {
    auto direct = voxel_downsample(c, 0.1 * (1 << l)).points;
    auto level = pyramid[static_cast<std::size_t>(l)];
    ASSERT_EQ(level.size(), direct.size()) << "level " << l;
    auto less = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    };
    std::sort(level.begin(), level.end(), less);
    std::sort(direct.begin(), direct.end(), less);
    for (std::size_t i = 0; i < level.size(); ++i) EXPECT_LT((level[i] - direct[i]).norm(), 1e-9) << "level " << l;
  }
}

TEST(Preprocess, RangeCropAndStatisticalOutlierRemovalDropTheFarPoints) {
  io::PointCloud c = simulated_scene(500, 3);
  const std::size_t n = c.size();
  c.points.emplace_back(40, 40, 40);
  c.points.emplace_back(-30, 20, 10);
  const io::PointCloud cropped = range_crop(c, 0.0, 20.0);
  EXPECT_EQ(cropped.size(), n);
  const io::PointCloud clean = remove_statistical_outliers(c, 10, 3.0, 2);
  ASSERT_GE(clean.size(), n - n / 50);
  for (const auto& p : clean.points) EXPECT_LT(p.norm(), 20.0);
}
