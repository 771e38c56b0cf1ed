// FPFH descriptors (registration/coarse/fpfh.hpp): invariance under rigid motion, agreement with
// Rusu 2009's definition evaluated in double precision in each convention, and determinism.

#include "core/constants.hpp"
#include "pipeline/simulation/random_pose.hpp"
#include "registration/coarse/fpfh.hpp"
#include "registration/search/kdtree.hpp"
#include "coarse_test_support.hpp"
#include "real_pairs.hpp"
#include "support/median.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

using namespace georeg;
using namespace georeg::registration;
using namespace georeg::simulation;

namespace {

using test::downsampled;

const test::ScanPair& hdl32() { return test::hdl32_pair(); }
const test::ScanPair& three_d_match() { return test::three_d_match_pair(); }

}  // namespace

TEST(Fpfh, InvariantUnderRigidMotion) {
  const std::vector<Eigen::Vector3d> pts = downsampled(three_d_match().source, 0.05);
  std::mt19937 rng(11);
  const Eigen::Isometry3d P = random_rigid_so3(rng, 3.0);
  std::vector<Eigen::Vector3d> moved(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) moved[i] = P * pts[i];

  NormalOptions no;
  no.radius = 0.1;
  FpfhOptions fo;
  fo.radius = 0.25;
  const KdTree t0(pts), t1(moved);
  const auto f0 = compute_fpfh(t0, estimate_normals(t0, no), fo);
  no.viewpoint = P * no.viewpoint;
  const auto f1 = compute_fpfh(t1, estimate_normals(t1, no), fo);
  ASSERT_EQ(f0.size(), f1.size());
  std::size_t close = 0, nonempty = 0;
  std::vector<double> diffs;
  for (std::size_t i = 0; i < f0.size(); ++i) {
    nonempty += !is_empty_descriptor(f0[i]);
    double d = 0.0, nrm = 0.0;
    for (int b = 0; b < kFpfhDim; ++b) {
      d += (f0[i][b] - f1[i][b]) * (f0[i][b] - f1[i][b]);
      nrm += f0[i][b] * f0[i][b];
    }
    const double rel = std::sqrt(d) / std::max(std::sqrt(nrm), 1e-12);
    diffs.push_back(rel);
    close += rel <= 1e-2;
  }
  RecordProperty("points", std::to_string(f0.size()));
  RecordProperty("median_relative_difference", std::to_string(test::median(diffs)));
  RecordProperty("fraction_within_1_percent", std::to_string(double(close) / f0.size()));
  // Not bit-identical: rounding moves the odd pair feature (of the ~6000 behind each FPFH) across
  // a bin edge, or flips a normal seen edge-on; each such flip changes a descriptor by ~1e-4
  // relative. Descriptors of different points differ by ~0.3 relative.
  EXPECT_GT(nonempty, f0.size() * 95 / 100);
  EXPECT_GT(close, f0.size() * 97 / 100);
  EXPECT_LT(test::median(diffs), 1e-3);
  // Each 11-bin block sums to 200 (own SPFH 100 + weighted neighbours 100).
  for (std::size_t i = 0; i < f0.size(); i += 97) {
    if (is_empty_descriptor(f0[i])) continue;
    for (int blk = 0; blk < 3; ++blk) {
      double s = 0.0;
      for (int b = 0; b < kFpfhBins; ++b) s += f0[i][blk * kFpfhBins + b];
      EXPECT_NEAR(s, 200.0, 1e-3);
    }
  }
}

// The float, vectorised kernel against Rusu 2009 eq. 3 evaluated directly in double with
// std::atan2, over the same neighbourhoods (k nearest within the radius) and the same tie rule,
// in each convention (the paper's, Open3D's and PCL's readings; fpfh.hpp).
TEST(Fpfh, AgreesWithTheDefinitionInDoublePrecision) {
  const std::vector<Eigen::Vector3d> pts = downsampled(hdl32().target, 0.5);
  const KdTree tree(pts);
  const auto normals = estimate_normals(tree, {});
  const auto neighbours = [&](std::size_t i, std::size_t k, double radius) {
    std::vector<std::uint32_t> idx(k);
    std::vector<double> d2(k);
    idx.resize(tree.knn(pts[i], idx.size(), idx.data(), d2.data(), radius * radius));
    return idx;
  };
  const auto bin = [](double v, double lo, double hi) {
    return std::clamp(static_cast<int>(std::floor(kFpfhBins * (v - lo) / (hi - lo))), 0, kFpfhBins - 1);
  };
  for (const FpfhConvention convention : {FpfhConvention::Paper, FpfhConvention::Open3D, FpfhConvention::Pcl}) {
    FpfhOptions fo;
    fo.convention = convention;
    const auto fpfh = compute_fpfh(tree, normals, fo);
    const auto spfh = [&](std::size_t i) {
      std::array<double, kFpfhDim> h{};
      int defined = 0, undefined = 0;
      for (const std::uint32_t q : neighbours(i, fo.max_neighbors, fo.radius)) {
        if (q == i) continue;
        Eigen::Vector3d d = (pts[q] - pts[i]).normalized(), u = normals[i], t = normals[q];
        double phi = u.dot(d);
        if (std::abs(t.dot(d)) - std::abs(u.dot(d)) > 1e-6) std::swap(u, t), d = -d, phi = u.dot(d);  // fpfh.cpp's tie rule
        const Eigen::Vector3d v = d.cross(u);
        if (t.squaredNorm() == 0.0 || v.norm() <= 1e-6) {  // no normal, or the line along the normal
          ++undefined;
          continue;
        }
        const Eigen::Vector3d vn = v.normalized(), w = u.cross(vn);
        ++h[bin(std::atan2(w.dot(t), u.dot(t)), -kPi, kPi)];
        ++h[kFpfhBins + bin(vn.dot(t), -1.0, 1.0)];
        ++h[2 * kFpfhBins + bin(phi, -1.0, 1.0)];
        ++defined;
      }
      int count = defined;
      if (convention != FpfhConvention::Paper && defined > 0) {
        count += undefined;
        if (convention == FpfhConvention::Open3D)
          for (int blk = 0; blk < 3; ++blk) h[blk * kFpfhBins + 5] += undefined;  // zero features: bin 5
      }
      for (double& x : h) x *= count > 0 ? 100.0 / count : 0.0;
      return h;
    };
    std::vector<double> rel;
    for (std::size_t i = 0; i < pts.size(); i += 13) {
      if (normals[i].squaredNorm() == 0.0 || is_empty_descriptor(fpfh[i])) continue;
      const auto own = spfh(i);
      std::array<double, kFpfhDim> acc{};
      for (const std::uint32_t q : neighbours(i, fo.max_neighbors, fo.radius)) {
        if (q == i || normals[q].squaredNorm() == 0.0) continue;
        const auto sq = spfh(q);
        const double dist = (pts[q] - pts[i]).norm();
        const double w = convention == FpfhConvention::Paper ? 1.0 / dist : 1.0 / (dist * dist);
        for (int b = 0; b < kFpfhDim; ++b) acc[b] += w * sq[b];
      }
      double num = 0.0, den = 0.0;
      for (int blk = 0; blk < 3; ++blk) {
        double sum = 0.0;
        for (int b = 0; b < kFpfhBins; ++b) sum += acc[blk * kFpfhBins + b];
        for (int b = 0; b < kFpfhBins; ++b) {
          const int m = blk * kFpfhBins + b;
          const double ref = (convention == FpfhConvention::Pcl ? 0.0 : own[m]) + (sum > 0.0 ? 100.0 * acc[m] / sum : 0.0);
          num += (fpfh[i][m] - ref) * (fpfh[i][m] - ref);
          den += ref * ref;
        }
      }
      rel.push_back(std::sqrt(num / den));
    }
    ASSERT_GT(rel.size(), 150u);
    // Float rounding only (measured 3e-8 median, 6e-8 at the 95th percentile) except where a pair
    // sits within 1e-7 of a bin edge (2 of 158k pairs here, both at the theta = +-pi seam): its bin
    // changes, which moves its point's and its neighbours' descriptors by up to ~1e-2 relative.
    std::sort(rel.begin(), rel.end());
    EXPECT_LT(rel[rel.size() * 95 / 100], 1e-6) << static_cast<int>(convention);
    EXPECT_LT(rel[rel.size() * 99 / 100], 2e-2) << static_cast<int>(convention);
  }
}

TEST(Fpfh, SameForAnyThreadCount) {
  const std::vector<Eigen::Vector3d> pts = downsampled(hdl32().target, 0.5);
  const KdTree tree(pts);
  NormalOptions no;
  FpfhOptions fo;
  const auto n1 = estimate_normals(tree, no);
  const auto f1 = compute_fpfh(tree, n1, fo);
  no.threads = fo.threads = 2;
  const auto n2 = estimate_normals(tree, no);
  const auto f2 = compute_fpfh(tree, n2, fo);
  EXPECT_TRUE(n1 == n2);
  EXPECT_TRUE(f1 == f2);
}
