// The voxel map (registration/search/voxel_map.hpp): nearest within one cell against brute force,
// with and without a hint.

#include "registration/search/voxel_map.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <vector>

using namespace georeg;
using namespace georeg::registration;

TEST(VoxelMap, NearestAgreesWithBruteForceWithinOneCell) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-10, 10);
  std::vector<Eigen::Vector3d> pts(3000);
  for (auto& p : pts) p = {u(rng), u(rng), 0.2 * u(rng)};
  const double cell = 0.8;
  const VoxelMap map(pts, cell);
  int found_count = 0;
  for (int q = 0; q < 500; ++q) {
    const Eigen::Vector3d query(u(rng), u(rng), 0.2 * u(rng));
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t best_i = 0;
    for (std::uint32_t i = 0; i < pts.size(); ++i) {
      const double d = (pts[i] - query).squaredNorm();
      if (d < best) best = d, best_i = i;
    }
    std::uint32_t j = VoxelMap::kNoHint;
    double d2 = 0.0;
    const bool found = map.nearest(query, j, d2, cell * cell);
    EXPECT_EQ(found, best < cell * cell);
    if (found) {
      ++found_count;
      EXPECT_EQ(j, best_i);
      EXPECT_DOUBLE_EQ(d2, best);
      // A hint (any point) never makes the answer worse, and the right hint returns itself.
      std::uint32_t hint = best_i;
      ASSERT_TRUE(map.nearest_hinted(query, hint, d2, cell * cell));
      EXPECT_EQ(hint, best_i);
    }
  }
  EXPECT_GT(found_count, 100);
}
