// Descriptor matching (registration/coarse/feature_matching.hpp): mutual nearest neighbours with
// the optional ratio test, against a plain double-precision scan, for any thread count.

#include "registration/coarse/feature_matching.hpp"
#include "registration/coarse/fpfh.hpp"
#include "registration/search/kdtree.hpp"
#include "coarse_test_support.hpp"
#include "real_pairs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

using namespace georeg;
using namespace georeg::registration;

namespace {

using test::downsampled;

const test::ScanPair& hdl32() { return test::hdl32_pair(); }

}  // namespace

TEST(FeatureMatching, PermutedDescriptorsMatchTheirTwinsAsMutualNearestNeighbours) {
  // Target = source descriptors in shuffled order: every non-empty descriptor matches its twin.
  const std::vector<Eigen::Vector3d> pts = downsampled(hdl32().target, 0.5);
  const KdTree tree(pts);
  const auto src = compute_fpfh(tree, estimate_normals(tree, {}), {});
  std::vector<std::uint32_t> perm(src.size());
  std::iota(perm.begin(), perm.end(), 0u);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(3));
  std::vector<FpfhDescriptor> tgt(src.size());
  for (std::size_t i = 0; i < src.size(); ++i) tgt[perm[i]] = src[i];
  const auto m = match_features(src, tgt);
  std::size_t twin = 0, exact = 0;
  for (const auto& c : m) {
    twin += perm[c.source] == c.target;
    exact += c.distance == 0.0f;  // the twin, or another point with the identical descriptor
  }
  EXPECT_GT(m.size(), src.size() * 9 / 10);  // identical descriptors make a few pairs non-mutual
  EXPECT_EQ(exact, m.size());
  EXPECT_GE(twin + 5, m.size());
}

// The matcher against the definition: nearest neighbours by a plain double-precision scan.
TEST(FeatureMatching, AgreesWithAPlainScanForAnyThreadCount) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(0.0f, 40.0f);
  // Sizes off the kernel's multiples of 4 rows and 16 lanes, with a few empty descriptors.
  std::vector<FpfhDescriptor> src(1001), tgt(837);
  for (auto* set : {&src, &tgt})
    for (std::size_t i = 0; i < set->size(); ++i)
      for (auto& v : (*set)[i]) v = i % 97 == 5 ? 0.0f : u(rng);
  const auto sq = [](const FpfhDescriptor& a, const FpfhDescriptor& b) {
    double s = 0.0;
    for (int d = 0; d < kFpfhDim; ++d) s += (double(a[d]) - b[d]) * (double(a[d]) - b[d]);
    return s;
  };
  const auto nearest = [&](const FpfhDescriptor& q, const std::vector<FpfhDescriptor>& set, double* second) {
    std::uint32_t best = 0;
    double b1 = INFINITY, b2 = INFINITY;
    for (std::uint32_t j = 0; j < set.size(); ++j) {
      if (is_empty_descriptor(set[j])) continue;
      const double d = sq(q, set[j]);
      if (d < b1) b2 = b1, b1 = d, best = j;
      else if (d < b2) b2 = d;
    }
    if (second) *second = b2;
    return best;
  };
  for (const double ratio : {1.0, 0.9}) {
    std::vector<FeatureCorrespondence> expected;
    for (std::uint32_t i = 0; i < src.size(); ++i) {
      if (is_empty_descriptor(src[i])) continue;
      double second;
      const std::uint32_t j = nearest(src[i], tgt, &second);
      if (nearest(tgt[j], src, nullptr) != i) continue;
      const double d1 = sq(src[i], tgt[j]);
      if (ratio < 1.0 && !(d1 < ratio * ratio * second)) continue;
      expected.push_back({i, j, static_cast<float>(std::sqrt(d1))});
    }
    ASSERT_GT(expected.size(), 20u);
    for (const int threads : {1, 3}) {
      MatchingOptions o;
      o.ratio = ratio;
      o.threads = threads;
      const auto m = match_features(src, tgt, o);
      ASSERT_EQ(m.size(), expected.size()) << "ratio " << ratio << ", threads " << threads;
      for (std::size_t k = 0; k < m.size(); ++k) {
        EXPECT_EQ(m[k].source, expected[k].source);
        EXPECT_EQ(m[k].target, expected[k].target);
        EXPECT_NEAR(m[k].distance, expected[k].distance, 1e-5 * expected[k].distance);
      }
    }
  }
  EXPECT_TRUE(match_features(src, std::vector<FpfhDescriptor>(3, FpfhDescriptor{})).empty());
}
