// The KD-tree (registration/search/kdtree.hpp): nearest, gated nearest, bounded k nearest and
// unordered k nearest against brute force.

#include "registration/search/kdtree.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <utility>
#include <vector>

using namespace georeg;
using namespace georeg::registration;

TEST(KdTree, NearestKnnAndUnorderedKnnAgreeWithBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10, 10);
  std::vector<Eigen::Vector3d> pts(2000);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  const KdTree tree(pts);
  std::uint32_t idx[8];
  double d2[8];
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3d query(u(rng), u(rng), u(rng));
    std::vector<std::pair<double, std::uint32_t>> brute;
    for (std::uint32_t i = 0; i < pts.size(); ++i) brute.emplace_back((pts[i] - query).squaredNorm(), i);
    std::sort(brute.begin(), brute.end());
    std::uint32_t j;
    double dist;
    ASSERT_TRUE(tree.nearest(query, j, dist));
    EXPECT_EQ(j, brute[0].second);
    EXPECT_DOUBLE_EQ(dist, brute[0].first);
    // A gate below the nearest distance finds nothing; above it finds the same point.
    EXPECT_FALSE(tree.nearest(query, j, dist, brute[0].first * 0.999));
    ASSERT_TRUE(tree.nearest(query, j, dist, brute[0].first * 1.001));
    EXPECT_EQ(j, brute[0].second);
    ASSERT_EQ(tree.knn(query, 8, idx, d2), 8u);
    for (int k = 0; k < 8; ++k) EXPECT_DOUBLE_EQ(d2[k], brute[k].first);
    // A bound between the 6th and 7th distance keeps exactly six.
    ASSERT_EQ(tree.knn(query, 8, idx, d2, 0.5 * (brute[5].first + brute[6].first)), 6u);
    for (int k = 0; k < 6; ++k) EXPECT_EQ(idx[k], brute[k].second);
    // knn_unordered: the same k nearest within the bound, in any order.
    for (const double bound : {std::numeric_limits<double>::infinity(), 4.0}) {
      std::uint32_t ui[40];
      double ud[40];
      std::vector<std::pair<double, std::uint32_t>> got, want;
      for (std::size_t k = 0, n = tree.knn_unordered(query, 40, ui, ud, bound); k < n; ++k) got.emplace_back(ud[k], ui[k]);
      for (const auto& b : brute)
        if (b.first < bound && want.size() < 40) want.push_back(b);
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, want);
    }
  }
}
