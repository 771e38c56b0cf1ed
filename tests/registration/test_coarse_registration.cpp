// Coarse registration: FPFH, descriptor matching, maximum clique, GNC-TLS, RANSAC, and
// coarse-to-fine from arbitrary starts on the real 3DMatch and HDL-32E pairs (issue 4).
//
// The real-data runs default to 20 seeded starts each; GEOREG_LONG_TESTS=1 runs the 100.

#include "io/matrix_text.hpp"
#include "core/constants.hpp"
#include "io/point_cloud_io.hpp"
#include "registration/coarse/coarse_registration.hpp"
#include "pipeline/simulation/random_pose.hpp"
#include "registration/coarse/gnc_tls.hpp"
#include "registration/search/kdtree.hpp"
#include "registration/coarse/max_clique.hpp"
#include "registration/preprocess/preprocess.hpp"
#include "registration/fine/registration.hpp"
#include "registration/coarse/robust_global.hpp"
#include "real_pairs.hpp"
#include "support/data.hpp"
#include "support/long_tests.hpp"
#include "support/median.hpp"
#include "support/pose_error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <random>

using namespace georeg;
using namespace georeg::registration;
using namespace georeg::simulation;

namespace {

using test::long_tests;

using Pair = test::ScanPair;
const Pair& hdl32() { return test::hdl32_pair(); }
const Pair& three_d_match() { return test::three_d_match_pair(); }

CoarseOptions hdl_coarse_options() { return CoarseOptions::for_voxel(0.5); }

RegistrationOptions hdl_fine_options() {
  RegistrationOptions o;  // defaults: GICP, 0.25 m voxels, 1 m gate, 3-level pyramid
  o.method = Method::GICP;
  return o;
}

CoarseOptions tdm_coarse_options() { return CoarseOptions::for_voxel(0.05); }

RegistrationOptions tdm_fine_options() {
  RegistrationOptions o;  // as ThreeDMatch.GicpFromPerturbedGroundTruth in test_registration_real
  o.method = Method::GICP;
  o.voxel_size = 0.0125;
  o.max_correspondence_distance = 0.03;
  o.pyramid_levels = 3;
  return o;
}

struct Trials {
  int runs = 0, coarse_valid = 0, coarse_ok = 0, ok = 0;
  std::vector<double> coarse_ms, fine_ms;
};

/// Moves the source by P (and its viewpoint with it), runs coarse then fine, and counts the runs
/// that end within the tolerances of the reference. Errors are measured in the frames the
/// reference was given in (estimate * P against T_ref): measured in the moved frame, whose origin
/// lies up to 10 m from the data, a rotation error would count again as translation via the lever
/// arm (0.68 deg, the GICP optimum's offset from this pair's reference, is 12 cm at 10 m).
template <typename Perturb>
Trials run_trials(const Pair& p, int runs, unsigned seed, const Perturb& perturb, CoarseOptions co,
                  const RegistrationOptions& fo, double coarse_deg, double coarse_m, double deg, double m) {
  std::mt19937 rng(seed);
  Trials t;
  t.runs = runs;
  const Eigen::Vector3d viewpoint = co.source_viewpoint;
  for (int k = 0; k < runs; ++k) {
    const Eigen::Isometry3d P = perturb(rng);
    const io::PointCloud moved = p.source.transformed(P);
    co.source_viewpoint = P * viewpoint;
    const auto t0 = std::chrono::steady_clock::now();
    const CoarseToFineResult res = coarse_to_fine(moved, p.target, co, fo);
    const double total_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const CoarseResult& c = res.coarse;
    const RegistrationResult& r = res.fine;
    t.coarse_ms.push_back(c.time_ms);
    const test::PoseError ec = test::pose_error(c.T_target_source * P, p.T_target_source);
    t.coarse_valid += c.valid;
    t.coarse_ok += c.valid && ec.rotation_deg < coarse_deg && ec.translation_m < coarse_m;
    if (!c.valid) continue;  // a failed coarse stage is a failed run, never an identity start
    t.fine_ms.push_back(total_ms - c.time_ms);
    const test::PoseError e = test::pose_error(r.T_target_source * P, p.T_target_source);
    const bool ok = e.rotation_deg < deg && e.translation_m < m;
    t.ok += ok;
    if (!ok) {
      std::printf("  run %d: coarse %.2f deg / %.3f m (%zu inliers), fine %.2f deg / %.3f m (%s)\n", k,
                  ec.rotation_deg, ec.translation_m, c.inliers.size(), e.rotation_deg, e.translation_m, r.message.c_str());
    }
  }
  return t;
}

void record(const std::string& prefix, const Trials& t) {
  ::testing::Test::RecordProperty(prefix + "_success", std::to_string(t.ok) + "/" + std::to_string(t.runs));
  ::testing::Test::RecordProperty(prefix + "_coarse_valid", std::to_string(t.coarse_valid) + "/" + std::to_string(t.runs));
  ::testing::Test::RecordProperty(prefix + "_coarse_within_basin", std::to_string(t.coarse_ok) + "/" + std::to_string(t.runs));
  ::testing::Test::RecordProperty(prefix + "_median_coarse_ms", std::to_string(test::median(t.coarse_ms)));
  ::testing::Test::RecordProperty(prefix + "_median_fine_ms", std::to_string(test::median(t.fine_ms)));
  std::printf("%s: %d/%d within tolerance, coarse valid %d, coarse in basin %d, median coarse %.1f ms, fine %.1f ms\n",
              prefix.c_str(), t.ok, t.runs, t.coarse_valid, t.coarse_ok, test::median(t.coarse_ms), test::median(t.fine_ms));
}

std::vector<Eigen::Vector3d> downsampled(const io::PointCloud& c, double voxel) {
  return voxel_downsample(c, voxel).points;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Units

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

TEST(FeatureMatching, MutualNearestNeighboursOfPermutedDescriptors) {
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

TEST(MaxClique, CoreNumbersOfASmallGraph) {
  // A 4-clique {0,1,2,3}, a triangle {3,4,5} sharing vertex 3, and a pendant vertex 6 on 5.
  const Graph g = Graph::from_edges(7, {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}, {3, 4}, {4, 5}, {5, 3}, {5, 6}, {6, 5}});
  std::vector<std::uint32_t> core, order;
  core_decomposition(g, core, order);
  EXPECT_EQ(core, (std::vector<std::uint32_t>{3, 3, 3, 3, 2, 2, 1}));
  const MaxCliqueResult r = maximum_clique(g);
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.clique, (std::vector<std::uint32_t>{0, 1, 2, 3}));
}

TEST(MaxClique, MatchesBruteForceOnRandomGraphs) {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 30; ++trial) {
    const std::uint32_t n = 16;
    const double density = 0.2 + 0.05 * (trial % 12);
    std::bernoulli_distribution edge(density);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
    std::vector<std::uint32_t> adj(n, 0);  // bit masks
    for (std::uint32_t u = 0; u < n; ++u)
      for (std::uint32_t v = u + 1; v < n; ++v)
        if (edge(rng)) {
          edges.emplace_back(u, v);
          adj[u] |= 1u << v;
          adj[v] |= 1u << u;
        }
    std::size_t best = 0;
    for (std::uint32_t s = 1; s < (1u << n); ++s) {
      bool clique = true;
      for (std::uint32_t v = 0; v < n && clique; ++v)
        if (s >> v & 1u) clique = ((s & ~(1u << v)) & ~adj[v]) == 0;
      if (clique) best = std::max<std::size_t>(best, __builtin_popcount(s));
    }
    const Graph g = Graph::from_edges(n, edges);
    const MaxCliqueResult r = maximum_clique(g);
    ASSERT_TRUE(r.exact);
    EXPECT_EQ(r.clique.size(), best) << "trial " << trial;
    for (std::size_t x = 0; x < r.clique.size(); ++x)
      for (std::size_t y = x + 1; y < r.clique.size(); ++y) EXPECT_TRUE(g.has_edge(r.clique[x], r.clique[y]));
  }
}

namespace {
// n correspondences of which the first (1 - outlier_fraction) n follow T with noise `sigma`; the
// rest are random points in a 20 m cube.
void synthetic_correspondences(std::mt19937& rng, std::size_t n, double outlier_fraction, double sigma,
                               const Eigen::Isometry3d& T, std::vector<Eigen::Vector3d>& a,
                               std::vector<Eigen::Vector3d>& b) {
  std::uniform_real_distribution<double> u(-10.0, 10.0);
  std::normal_distribution<double> noise(0.0, sigma);
  a.resize(n);
  b.resize(n);
  const std::size_t inliers = static_cast<std::size_t>(std::round(n * (1.0 - outlier_fraction)));
  for (std::size_t i = 0; i < n; ++i) {
    a[i] = Eigen::Vector3d(u(rng), u(rng), u(rng));
    b[i] = i < inliers ? Eigen::Vector3d(T * a[i] + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)))
                       : Eigen::Vector3d(u(rng), u(rng), u(rng));
  }
}
}  // namespace

TEST(GncTls, RecoversTheTransformWithHalfOutliers) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Isometry3d T = random_rigid_so3(rng, 5.0);
    std::vector<Eigen::Vector3d> a, b;
    synthetic_correspondences(rng, 200, 0.5, 0.0, T, a, b);  // noise-free: recovery must be exact
    GncOptions o;
    o.noise_bound = 0.05;
    Eigen::Isometry3d est;
    const GncResult r = gnc_tls_rigid(a, b, o, est);
    const test::PoseError e = test::pose_error(est, T);
    EXPECT_LT(e.rotation_deg, 1e-6) << "trial " << trial;
    EXPECT_LT(e.translation_m, 1e-8) << "trial " << trial;
    std::size_t in = 0;
    for (std::size_t i = 0; i < 100; ++i) in += r.weights[i] == 1.0;
    EXPECT_EQ(in, 100u);
    EXPECT_TRUE(r.converged);
  }
}

class SolverOnSynthetic : public ::testing::TestWithParam<CoarseSolver> {};

TEST_P(SolverOnSynthetic, RecoversTheTransformWithNinetyPercentOutliers) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Isometry3d T = random_rigid_so3(rng, 5.0);
    std::vector<Eigen::Vector3d> a, b;
    synthetic_correspondences(rng, 500, 0.9, 0.01, T, a, b);
    RobustSolverOptions o;
    o.solver = GetParam();
    o.noise_bound = 0.05;
    o.seed = 100 + trial;
    const CoarseResult r = solve(a, b, o);
    const test::PoseError e = test::pose_error(r.T_target_source, T);
    EXPECT_TRUE(r.valid) << r.brief_report();
    EXPECT_LT(e.rotation_deg, 0.2) << "trial " << trial;
    EXPECT_LT(e.translation_m, 0.02) << "trial " << trial;
    std::size_t true_in = 0;
    for (std::uint32_t i : r.inliers) true_in += i < 50;
    EXPECT_GE(true_in, 48u);
    EXPECT_LE(r.inliers.size(), true_in + 2);
    // Reproducible for a seed, and the same for any thread count.
    o.threads = 2;
    const CoarseResult r2 = solve(a, b, o);
    EXPECT_EQ(r2.T_target_source.matrix(), r.T_target_source.matrix());
    EXPECT_EQ(r2.inliers, r.inliers);
  }
}

TEST_P(SolverOnSynthetic, OnlyOutliersAreReportedInvalid) {
  std::mt19937 rng(29);
  std::vector<Eigen::Vector3d> a, b;
  synthetic_correspondences(rng, 300, 1.0, 0.0, Eigen::Isometry3d::Identity(), a, b);
  RobustSolverOptions o;
  o.solver = GetParam();
  o.noise_bound = 0.05;
  o.ransac_max_iterations = 20000;
  const CoarseResult r = solve(a, b, o);
  EXPECT_FALSE(r.valid) << r.brief_report();
  EXPECT_FALSE(r.message.empty());
}

TEST(MaxCliqueTls, TooManyCorrespondencesAreRefusedWithAReason) {
  std::mt19937 rng(31);
  std::vector<Eigen::Vector3d> a, b;
  synthetic_correspondences(rng, 200, 0.5, 0.0, Eigen::Isometry3d::Identity(), a, b);
  RobustSolverOptions o;
  o.noise_bound = 0.05;
  o.clique_max_correspondences = 100;
  const CoarseResult r = solve(a, b, o);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.message.find("clique_max_correspondences"), std::string::npos) << r.message;
}

INSTANTIATE_TEST_SUITE_P(Solvers, SolverOnSynthetic, ::testing::Values(CoarseSolver::MaxCliqueTls, CoarseSolver::Ransac),
                         [](const auto& info) { return std::string(to_string(info.param)); });

// ---------------------------------------------------------------------------------------------
// Real data, coarse + fine from arbitrary starts

class CoarseToFine : public ::testing::TestWithParam<CoarseSolver> {};

TEST_P(CoarseToFine, ThreeDMatchFromUniformRotations) {
  const int runs = long_tests() ? 100 : 20;
  CoarseOptions co = tdm_coarse_options();
  co.solver.solver = GetParam();
  const Trials t = run_trials(three_d_match(), runs, 2024, [](std::mt19937& rng) { return random_rigid_so3(rng, 3.0); },
                              co, tdm_fine_options(), 15.0, 0.3, 5.0, 0.15);
  record(std::string("3dmatch_") + to_string(GetParam()), t);
  EXPECT_GE(t.ok, (95 * runs + 99) / 100);
}

TEST_P(CoarseToFine, Hdl32FromAnyYawTiltAndOffset) {
  const int runs = long_tests() ? 100 : 20;
  CoarseOptions co = hdl_coarse_options();
  co.solver.solver = GetParam();
  const Trials t = run_trials(hdl32(), runs, 4242, [](std::mt19937& rng) { return random_vehicle_pose(rng, 10.0, 10.0); },
                              co, hdl_fine_options(), 10.0, 1.0, 1.0, 0.05);
  record(std::string("hdl32_") + to_string(GetParam()), t);
  EXPECT_GE(t.ok, (99 * runs + 99) / 100);
}

INSTANTIATE_TEST_SUITE_P(Solvers, CoarseToFine, ::testing::Values(CoarseSolver::MaxCliqueTls, CoarseSolver::Ransac),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(CoarseRegistration, SameResultForAnyThreadCountAndSeed) {
  const Pair& p = hdl32();
  for (CoarseSolver s : {CoarseSolver::MaxCliqueTls, CoarseSolver::Ransac}) {
    CoarseOptions co = hdl_coarse_options();
    co.solver.solver = s;
    const CoarseResult r1 = coarse_register(p.source, p.target, co);
    co.threads = 2;
    const CoarseResult r2 = coarse_register(p.source, p.target, co);
    EXPECT_EQ(r1.T_target_source.matrix(), r2.T_target_source.matrix()) << to_string(s);
    EXPECT_EQ(r1.inliers, r2.inliers) << to_string(s);
  }
}

TEST(CoarseRegistration, UtmScaleCoordinatesGiveTheSameRelativeTransform) {
  const Pair& p = hdl32();
  const Eigen::Vector3d offset(500000.0, 5400000.0, 300.0);
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = offset;
  CoarseOptions co = hdl_coarse_options();
  const CoarseResult local = coarse_register(p.source, p.target, co);
  co.source_viewpoint = co.target_viewpoint = offset;
  const CoarseResult utm = coarse_register(p.source.transformed(shift), p.target.transformed(shift), co);
  ASSERT_TRUE(local.valid && utm.valid);
  const test::PoseError e = test::pose_error(shift.inverse() * utm.T_target_source * shift, local.T_target_source);
  EXPECT_LT(e.rotation_deg, 0.01);
  EXPECT_LT(e.translation_m, 0.01);
}

TEST(CoarseRegistration, UnrelatedCloudsAreReportedInvalid) {
  // The bunny against a street scan: no rigid motion explains the matches.
  const io::PointCloud bunny = io::read_point_cloud(test::data_path("pointclouds/stanford_bunny_scans/bun000.ply"));
  io::PointCloud big = bunny;
  for (auto& q : big.points) q *= 100.0;  // street-sized bunny, so the voxel grid suits both
  const CoarseResult r = coarse_register(big, hdl32().target, hdl_coarse_options());
  EXPECT_FALSE(r.valid) << r.brief_report();
  EXPECT_FALSE(r.message.empty());
}
