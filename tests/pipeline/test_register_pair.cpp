// `georeg register` as a user runs it (pipeline::register_pair, the call behind the command) on
// the shipped real pairs, with the scale defaults and no scanner positions: a wrong answer must come
// back invalid with its reason, a right one valid. Every run's verdict is tallied against the
// reference (support/verdict_tally.hpp).

#include "core/constants.hpp"
#include "io/matrix_text.hpp"
#include "io/point_cloud_io.hpp"
#include "pipeline/scan_registration/register_pair.hpp"
#include "pipeline/simulation/random_pose.hpp"
#include "support/verdict_tally.hpp"
#include "support/bunny_scans.hpp"
#include "support/data.hpp"
#include "support/long_tests.hpp"
#include "support/pose_error.hpp"
#include "support/scratch_dir.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>

using namespace georeg;

namespace {

struct Pair {
  std::string source, target;  ///< files
  Eigen::Isometry3d T_target_source;
};

Pair hdl32() {
  const std::string dir = test::data_path("pointclouds/hdl32_lidar_pair_koide/small_gicp/");
  return {dir + "source.ply", dir + "target.ply", io::read_transform_text(dir + "T_target_source.txt")};
}

Pair three_d_match() {
  const std::string dir = test::data_path("pointclouds/3dmatch_pair_geotransformer_demo/");
  return {dir + "src.ply", dir + "ref.ply", io::read_transform_text(dir + "T_ref_src.txt")};
}

/// The job of `georeg register --source S --target T --out OUT` with everything else left to the defaults.
pipeline::RegisterPairJob default_job(const std::string& source, const std::string& target, const test::ScratchDir& dir) {
  pipeline::RegisterPairJob job;
  job.source = source;
  job.target = target;
  job.out = dir.file("result.json");
  return job;
}

/// The source moved by P, written as a user's file would be (the reference of the moved pair is T_ref * P^-1).
std::string moved_source(const test::ScratchDir& dir, const std::string& source, const Eigen::Isometry3d& P,
                         const std::string& name) {
  const std::string path = dir.file(name);
  io::write_point_cloud(path, io::read_point_cloud(source).transformed(P));
  return path;
}

/// A rotation uniform on SO(3) about a random point within `radius_m` of the origin, then a
/// translation up to `max_m`: a cloud rotated and moved before it reaches georeg.
Eigen::Isometry3d random_move(std::mt19937& rng, double radius_m, double max_m) {
  const Eigen::Isometry3d R = simulation::random_rigid_so3(rng, 0.0);
  const Eigen::Isometry3d c = simulation::random_rigid_so3(rng, radius_m);
  Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
  P.linear() = R.linear();
  P.translation() = c.translation() - R.linear() * c.translation() + simulation::random_rigid_so3(rng, max_m).translation();
  return P;
}

bool any_reason_has(const pipeline::RegisterPairOutcome& o, const std::string& phrase) {
  for (const std::string& r : o.reasons) {
    if (r.find(phrase) != std::string::npos) return true;
  }
  return false;
}

}  // namespace

TEST(RegisterPair, Hdl32TurnedIntoAWrongBasinIsInvalid) {
  const test::ScratchDir dir;
  const Pair p = hdl32();
  std::mt19937 rng(150);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  test::VerdictTally verdicts;
  for (int k = 0; k < 4; ++k) {
    // A car pair turned by 150 deg +- 10 about the vertical and moved 8 m, registered without a coarse stage.
    Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
    P.linear() = Eigen::AngleAxisd((150.0 + 10.0 * u(rng)) * kPi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    P.translation() = Eigen::Vector3d(u(rng), u(rng), 0.0).normalized() * 8.0;
    const pipeline::RegisterPairOutcome o =
        pipeline::register_pair(default_job(moved_source(dir, p.source, P, "moved.ply"), p.target, dir));
    const test::PoseError e = test::pose_error(o.fine.T_target_source * P, p.T_target_source);
    const bool within = e.rotation_deg < 1.0 && e.translation_m < 0.05;
    verdicts.add(within, o.valid);
    EXPECT_FALSE(within) << "run " << k << " found the right basin from 150 deg";
    EXPECT_FALSE(o.valid) << "run " << k << ": " << e.rotation_deg << " deg / " << e.translation_m << " m off";
    EXPECT_TRUE(any_reason_has(o, "not aligned")) << (o.reasons.empty() ? "no reason" : o.reasons.front());
    EXPECT_FALSE(o.json.at("valid").get<bool>());
  }
  verdicts.record("wrong_basin");
}

TEST(RegisterPair, FiveMetreVoxelUnderAOneMetreGateIsInvalid) {
  const test::ScratchDir dir;
  const Pair p = hdl32();
  pipeline::RegisterPairJob job = default_job(p.source, p.target, dir);
  job.scale.voxel = 5.0;
  job.scale.max_correspondence = 1.0;
  const pipeline::RegisterPairOutcome o = pipeline::register_pair(job);
  EXPECT_FALSE(o.valid);
  EXPECT_TRUE(any_reason_has(o, "below the voxel")) << (o.reasons.empty() ? "no reason" : o.reasons.front());
}

TEST(RegisterPair, FiveMetreVoxelWithItsOwnDefaultsStatesItsCoarseness) {
  const test::ScratchDir dir;
  const Pair p = hdl32();
  pipeline::RegisterPairJob job = default_job(p.source, p.target, dir);
  job.scale.voxel = 5.0;  // the gate and NDT cell follow: 20 m; ~120 points are left
  const pipeline::RegisterPairOutcome o = pipeline::register_pair(job);
  const test::PoseError e = test::pose_error(o.fine.T_target_source, p.T_target_source);
  const Eigen::Matrix<double, 6, 6>& C = o.fine.covariance;
  const double sigma_rotation_deg = std::sqrt(C.topLeftCorner<3, 3>().trace()) * 180.0 / kPi;
  const double sigma_translation_m = std::sqrt(C.bottomRightCorner<3, 3>().trace());
  RecordProperty("error", std::to_string(e.rotation_deg) + " deg / " + std::to_string(e.translation_m) + " m");
  RecordProperty("sigma", std::to_string(sigma_rotation_deg) + " deg / " + std::to_string(sigma_translation_m) + " m");
  // A result this coarse is no wrong answer as long as it says how coarse it is: valid only with an
  // error inside three of its own sigmas, invalid otherwise.
  const bool honest = e.rotation_deg < 3.0 * sigma_rotation_deg && e.translation_m < 3.0 * sigma_translation_m;
  EXPECT_TRUE(!o.valid || honest) << e.rotation_deg << " deg / " << e.translation_m << " m against sigmas "
                                  << sigma_rotation_deg << " deg / " << sigma_translation_m << " m";
  EXPECT_GT(sigma_translation_m, 0.1);  // the covariance does not pretend centimetres from 5 m voxels
}

TEST(RegisterPair, NdtOneMetreCellOnTheBunnyIsInvalid) {
  const test::ScratchDir dir;
  const std::vector<test::BunnyScan> scans = test::load_bunny();
  // bun045 onto bun000 from their bun.conf relative pose: the answer is at the start.
  const std::string dir_in = test::data_path("pointclouds/stanford_bunny_scans/");
  pipeline::RegisterPairJob job = default_job(dir_in + "bun045.ply", dir_in + "bun000.ply", dir);
  const Eigen::Isometry3d T_ref = scans[0].T_world_scan.inverse() * scans[1].T_world_scan;
  io::write_transform_text(dir.file("init.txt"), T_ref);
  job.init = dir.file("init.txt");
  job.fine.method = registration::Method::NDT;
  job.scale.ndt_resolution = 1.0;
  const pipeline::RegisterPairOutcome o = pipeline::register_pair(job);
  EXPECT_FALSE(o.valid);
  EXPECT_TRUE(any_reason_has(o, "NDT cell")) << (o.reasons.empty() ? "no reason" : o.reasons.front());
  // With the cell the defaults give (4 voxels of the 2 mm voxel the bunny gets) NDT is right and valid.
  job.scale.ndt_resolution.reset();
  const pipeline::RegisterPairOutcome d = pipeline::register_pair(job);
  const test::PoseError e = test::pose_error(d.fine.T_target_source, T_ref);
  EXPECT_TRUE(d.valid) << (d.reasons.empty() ? "" : d.reasons.front());
  EXPECT_LT(e.rotation_deg, 2.0);
  EXPECT_LT(e.translation_m, 0.002);
}

TEST(RegisterPair, ThreeDMatchFromItsGroundTruthStaysThereWithTheDefaultPyramid) {
  const test::ScratchDir dir;
  const Pair p = three_d_match();
  pipeline::RegisterPairJob job = default_job(p.source, p.target, dir);
  job.scale.voxel = 0.025;
  job.scale.max_correspondence = 0.1;
  io::write_transform_text(dir.file("init.txt"), p.T_target_source);
  job.init = dir.file("init.txt");
  const pipeline::RegisterPairOutcome o = pipeline::register_pair(job);
  const test::PoseError e = test::pose_error(o.fine.T_target_source, p.T_target_source);
  RecordProperty("rotation_error_deg", std::to_string(e.rotation_deg));
  RecordProperty("translation_error_m", std::to_string(e.translation_m));
  EXPECT_LT(e.rotation_deg, 2.0);
  EXPECT_LT(e.translation_m, 0.15);
  EXPECT_TRUE(o.valid) << (o.reasons.empty() ? "" : o.reasons.front());
}

TEST(RegisterPair, BunnyCoarseFromATwoMillimetreVoxelAlone) {
  const test::ScratchDir dir;
  const std::vector<test::BunnyScan> scans = test::load_bunny();
  const std::vector<test::BunnyPair> pairs = test::overlapping_pairs(scans, 0.30);
  ASSERT_FALSE(pairs.empty());
  const std::string dir_in = test::data_path("pointclouds/stanford_bunny_scans/");
  std::mt19937 rng(2);
  int ok = 0, runs = 0;
  test::VerdictTally verdicts;
  for (const test::BunnyPair& pr : pairs) {
    const test::BunnyScan& src = scans[pr.source];
    const test::BunnyScan& tgt = scans[pr.target];
    const Eigen::Isometry3d T_ref = tgt.T_world_scan.inverse() * src.T_world_scan;
    const Eigen::Isometry3d P = random_move(rng, 0.1, 0.5);
    const std::string moved = dir.file("moved.ply");
    io::write_point_cloud(moved, src.cloud.transformed(P));
    pipeline::RegisterPairJob job = default_job(moved, dir_in + tgt.name + ".ply", dir);
    job.scale.voxel = 0.002;  // georeg register --coarse fpfh --voxel 0.002
    job.coarse = pipeline::CoarseStage::Features;
    const pipeline::RegisterPairOutcome o = pipeline::register_pair(job);
    const test::PoseError e = test::pose_error(o.fine.T_target_source * P, T_ref);
    const bool within = !o.coarse_failed && e.rotation_deg < 2.0 && e.translation_m < 0.002;
    ok += within;
    ++runs;
    verdicts.add(within, o.valid);
    if (!within) std::printf("  %s -> %s: %.2f deg / %.2f mm, %s\n", src.name.c_str(), tgt.name.c_str(), e.rotation_deg,
                             1e3 * e.translation_m, o.valid ? "valid" : "invalid");
  }
  RecordProperty("success", std::to_string(ok) + "/" + std::to_string(runs));
  verdicts.record("bunny_defaults");
  EXPECT_GE(10 * ok, 9 * runs);
  verdicts.expect_trustworthy();
}

TEST(RegisterPair, ThreeDMatchFromRandomMovesWithoutViewpoints) {
  const test::ScratchDir dir;
  const Pair p = three_d_match();
  const io::PointCloud source = io::read_point_cloud(p.source);
  const int runs = test::long_tests() ? 100 : 20;
  std::mt19937 rng(100);
  int ok = 0;
  test::VerdictTally verdicts;
  for (int k = 0; k < runs; ++k) {
    const Eigen::Isometry3d P = random_move(rng, 3.0, 5.0);
    const std::string moved = dir.file("moved.ply");
    io::write_point_cloud(moved, source.transformed(P));
    pipeline::RegisterPairJob job = default_job(moved, p.target, dir);
    job.coarse = pipeline::CoarseStage::Features;
    const pipeline::RegisterPairOutcome o = pipeline::register_pair(job);
    const test::PoseError e = test::pose_error(o.fine.T_target_source * P, p.T_target_source);
    const bool within = !o.coarse_failed && e.rotation_deg < 5.0 && e.translation_m < 0.15;
    ok += within;
    verdicts.add(within, o.valid);
  }
  RecordProperty("success", std::to_string(ok) + "/" + std::to_string(runs));
  verdicts.record("3dmatch_moved");
  EXPECT_GE(100 * ok, 95 * runs);
  verdicts.expect_trustworthy();
}
