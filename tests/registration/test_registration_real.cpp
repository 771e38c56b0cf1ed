// Fine registration on real recorded data against its reference poses (see each data folder's
// README): the HDL-32E pair, the Stanford bunny and the 3DMatch pair, plus UTM-scale coordinates.

#include "io/matrix_text.hpp"
#include "io/point_cloud_io.hpp"
#include "registration/fine/registration.hpp"
#include "real_pairs.hpp"
#include "support/data.hpp"
#include "support/pose_error.hpp"
#include "support/verdict_tally.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

using namespace georeg;
using namespace georeg::registration;

namespace {

using Pair = test::ScanPair;
const Pair& hdl32() { return test::hdl32_pair(); }

io::PointCloud translated(const io::PointCloud& c, const Eigen::Vector3d& t) {
  io::PointCloud out = c;
  for (auto& p : out.points) p += t;
  return out;
}

std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2e", v);
  return buf;
}

RegistrationOptions lidar_options(Method m) {
  RegistrationOptions opt;  // defaults are tuned for vehicle LiDAR: 0.25 m voxels, 1 m gate
  opt.method = m;
  return opt;
}

/// Registers from `starts` references perturbed by exactly deg / m, expects every run within the
/// tolerances and records the worst error as test properties.
void expect_all_starts_within(const io::PointCloud& source, const io::PointCloud& target,
                              const Eigen::Isometry3d& T_ref, const RegistrationOptions& opt, unsigned seed,
                              double deg, double m, double rot_tol_deg, double trans_tol_m) {
  std::mt19937 rng(seed);
  test::PoseError worst{0.0, 0.0};
  for (int k = 0; k < 5; ++k) {
    const Eigen::Isometry3d init = T_ref * test::fixed_perturbation(rng, deg, m);
    const RegistrationResult r = register_clouds(source, target, init, opt);
    const test::PoseError e = test::pose_error(r.T_target_source, T_ref);
    EXPECT_TRUE(r.converged) << r.message;
    EXPECT_TRUE(r.valid) << "start " << k << ": " << (r.reasons.empty() ? "" : r.reasons.front());
    EXPECT_LT(e.rotation_deg, rot_tol_deg) << "start " << k;
    EXPECT_LT(e.translation_m, trans_tol_m) << "start " << k;
    worst = {std::max(worst.rotation_deg, e.rotation_deg), std::max(worst.translation_m, e.translation_m)};
  }
  ::testing::Test::RecordProperty("worst_rotation_error_deg", std::to_string(worst.rotation_deg));
  ::testing::Test::RecordProperty("worst_translation_error_m", std::to_string(worst.translation_m));
}

}  // namespace

class Hdl32FromIdentity : public ::testing::TestWithParam<Method> {};

TEST_P(Hdl32FromIdentity, EndsWithin1DegAnd5cmOfReference) {
  const Pair& p = hdl32();
  const RegistrationResult r =
      register_clouds(p.source, p.target, Eigen::Isometry3d::Identity(), lidar_options(GetParam()));
  const test::PoseError e = test::pose_error(r.T_target_source, p.T_target_source);
  RecordProperty("rotation_error_deg", std::to_string(e.rotation_deg));
  RecordProperty("translation_error_m", std::to_string(e.translation_m));
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_TRUE(r.valid) << (r.reasons.empty() ? "" : r.reasons.front());
  EXPECT_FALSE(r.degenerate);
  EXPECT_LT(e.rotation_deg, 1.0) << to_string(GetParam());
  EXPECT_LT(e.translation_m, 0.05) << to_string(GetParam());
  EXPECT_GT(r.fitness, 0.9);
  // The a posteriori covariance is positive and small for this well-constrained scene.
  for (int k = 0; k < 6; ++k) {
    EXPECT_GT(r.covariance(k, k), 0.0);
    EXPECT_LT(std::sqrt(r.covariance(k, k)), k < 3 ? 0.01 : 0.05) << "parameter " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Methods, Hdl32FromIdentity,
                         ::testing::Values(Method::PointToPoint, Method::PointToPlane, Method::GICP, Method::NDT),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(Hdl32, GicpFromHundredSeededStartsWithin1mAnd15Deg) {
  const Pair& p = hdl32();
  std::mt19937 rng(20261214);
  int ok = 0;
  const int runs = 100;
  test::VerdictTally verdicts;
  for (int k = 0; k < runs; ++k) {
    const Eigen::Isometry3d init = p.T_target_source * test::random_perturbation(rng, 15.0, 1.0);
    const RegistrationResult r = register_clouds(p.source, p.target, init, lidar_options(Method::GICP));
    const test::PoseError e = test::pose_error(r.T_target_source, p.T_target_source);
    const bool within = e.rotation_deg < 1.0 && e.translation_m < 0.05;
    ok += within;
    verdicts.add(within, r.valid);
  }
  RecordProperty("success_rate", std::to_string(ok) + "/" + std::to_string(runs));
  verdicts.record("gicp");
  EXPECT_GE(ok, 95);
  verdicts.expect_trustworthy();
}

TEST(Hdl32, PyramidConvergesFromFarStartsWhereSingleLevelFails) {
  // PCL and small_gicp GICP succeed in <= 25 % of starts within +-5 m / +-30 deg (bench/).
  const Pair& p = hdl32();
  std::mt19937 rng(7);
  int ok_pyramid = 0, ok_single = 0;
  const int runs = 40;
  test::VerdictTally verdicts;
  for (int k = 0; k < runs; ++k) {
    const Eigen::Isometry3d init = p.T_target_source * test::random_perturbation(rng, 30.0, 5.0);
    RegistrationOptions opt = lidar_options(Method::GICP);
    const RegistrationResult pyramid = register_clouds(p.source, p.target, init, opt);
    opt.pyramid_levels = 1;
    const RegistrationResult single = register_clouds(p.source, p.target, init, opt);
    const test::PoseError ep = test::pose_error(pyramid.T_target_source, p.T_target_source);
    const test::PoseError es = test::pose_error(single.T_target_source, p.T_target_source);
    const bool pyramid_within = ep.rotation_deg < 1.0 && ep.translation_m < 0.05;
    const bool single_within = es.rotation_deg < 1.0 && es.translation_m < 0.05;
    ok_pyramid += pyramid_within;
    ok_single += single_within;
    verdicts.add(pyramid_within, pyramid.valid);
    verdicts.add(single_within, single.valid);
  }
  RecordProperty("pyramid_success", std::to_string(ok_pyramid) + "/" + std::to_string(runs));
  RecordProperty("single_level_success", std::to_string(ok_single) + "/" + std::to_string(runs));
  verdicts.record("far_starts");
  EXPECT_GE(ok_pyramid, 38);
  EXPECT_GT(ok_pyramid, ok_single);
  verdicts.expect_trustworthy();
}

TEST(Hdl32, UtmScaleCoordinatesGiveTheSameRelativeTransform) {
  const Pair& p = hdl32();
  const Eigen::Vector3d offset(500000.0, 5400000.0, 300.0);
  for (Method m : {Method::GICP, Method::NDT, Method::PointToPlane}) {
    const RegistrationOptions opt = lidar_options(m);
    const RegistrationResult local = register_clouds(p.source, p.target, Eigen::Isometry3d::Identity(), opt);
    const RegistrationResult utm = register_clouds(translated(p.source, offset), translated(p.target, offset),
                                                   Eigen::Isometry3d::Identity(), opt);
    Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
    shift.translation() = offset;
    const Eigen::Isometry3d relative = shift.inverse() * utm.T_target_source * shift;
    const test::PoseError e = test::pose_error(relative, local.T_target_source);
    RecordProperty(std::string(to_string(m)) + "_utm_difference", sci(e.rotation_deg) + " deg / " +
                                                                      sci(e.translation_m) + " m");
    EXPECT_LT(e.rotation_deg, 0.001) << to_string(m);
    EXPECT_LT(e.translation_m, 0.001) << to_string(m);
    EXPECT_TRUE(utm.converged);
  }
}

TEST(Hdl32, ForwardAndInverseRegistrationAgree) {
  const Pair& p = hdl32();
  for (Method m : {Method::GICP, Method::PointToPlane, Method::NDT}) {
    RegistrationOptions opt = lidar_options(m);
    // Point-to-plane on sparse LiDAR rings is biased by wrong in-gate matches: without a kernel
    // the two directions differ by 0.29 deg / 1.0 cm, with Huber at 0.1 m by 0.08 deg / 0.8 cm.
    if (m == Method::PointToPlane) opt.kernel = {RobustKernel::Huber, 0.1};
    const RegistrationResult ab = register_clouds(p.source, p.target, Eigen::Isometry3d::Identity(), opt);
    const RegistrationResult ba = register_clouds(p.target, p.source, Eigen::Isometry3d::Identity(), opt);
    const test::PoseError e = test::pose_error(ab.T_target_source * ba.T_target_source, Eigen::Isometry3d::Identity());
    RecordProperty(std::string(to_string(m)) + "_loop_error", std::to_string(e.rotation_deg) + " deg / " +
                                                                  std::to_string(e.translation_m) + " m");
    EXPECT_LT(e.rotation_deg, 0.2) << to_string(m);
    EXPECT_LT(e.translation_m, 0.01) << to_string(m);
  }
}

TEST(Hdl32, TwoThreadsGiveTheSameResultAsOne) {
  const Pair& p = hdl32();
  RegistrationOptions opt = lidar_options(Method::GICP);
  const RegistrationResult r1 = register_clouds(p.source, p.target, Eigen::Isometry3d::Identity(), opt);
  opt.threads = 2;
  const RegistrationResult r2 = register_clouds(p.source, p.target, Eigen::Isometry3d::Identity(), opt);
  EXPECT_EQ(r1.T_target_source.matrix(), r2.T_target_source.matrix());
}

TEST(Hdl32, VoxelMapSearchGivesTheKdTreeResult) {
  // At the final gate the voxel map (cell = gate) is exact, so both searches find the same optimum.
  const Pair& p = hdl32();
  for (Method m : {Method::GICP, Method::PointToPlane, Method::PointToPoint}) {
    RegistrationOptions opt = lidar_options(m);
    const RegistrationResult kd = register_clouds(p.source, p.target, Eigen::Isometry3d::Identity(), opt);
    opt.neighbor_search = NeighborSearch::VoxelMap;
    const RegistrationResult vm = register_clouds(p.source, p.target, Eigen::Isometry3d::Identity(), opt);
    const test::PoseError e = test::pose_error(vm.T_target_source, kd.T_target_source);
    EXPECT_TRUE(vm.converged) << to_string(m);
    EXPECT_LT(e.rotation_deg, 0.01) << to_string(m);
    EXPECT_LT(e.translation_m, 0.001) << to_string(m);
  }
}

TEST(StanfordBunny, Bun045OntoBun000FromPerturbedReference) {
  const std::string dir = test::data_path("pointclouds/stanford_bunny_scans/");
  const io::PointCloud bun000 = io::read_point_cloud(dir + "bun000.ply");
  const io::PointCloud bun045 = io::read_point_cloud(dir + "bun045.ply");
  // bun.conf: p_world = T_world_scan p_scan with bun000 = identity (derived_T_world_from_scan.txt).
  Eigen::Matrix4d M;
  M << 0.826350704, -0.010600369, 0.563055871, -0.052021100,
       0.004136678, 0.999910111, 0.012753734, -0.000383981,
      -0.563140453, -0.008209873, 0.826320274, -0.010922300,
       0, 0, 0, 1;
  Eigen::Isometry3d T_ref(M);
  RegistrationOptions opt;
  opt.method = Method::GICP;
  opt.voxel_size = 0.001;
  opt.max_correspondence_distance = 0.004;
  opt.num_neighbors = 20;
  expect_all_starts_within(bun045, bun000, T_ref, opt, 45, 5.0, 0.005, 0.3, 0.001);
}

TEST(ThreeDMatch, GicpFromPerturbedGroundTruth) {
  const std::string dir = test::data_path("pointclouds/3dmatch_pair_geotransformer_demo/");
  const io::PointCloud src = io::read_point_cloud(dir + "src.ply");
  const io::PointCloud ref = io::read_point_cloud(dir + "ref.ply");
  const Eigen::Isometry3d T_gt = io::read_transform_text(dir + "T_ref_src.txt");
  // The fragments are already at 1.2 cm spacing. Every ICP variant's optimum lies 9-13 cm from
  // this ground truth (folder README); the 3-level pyramid makes all starts reach the same one.
  RegistrationOptions opt;
  opt.method = Method::GICP;
  opt.voxel_size = 0.0125;
  opt.max_correspondence_distance = 0.03;
  opt.pyramid_levels = 3;
  expect_all_starts_within(src, ref, T_gt, opt, 3, 5.0, 0.10, 2.0, 0.10);
}
