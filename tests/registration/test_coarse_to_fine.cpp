// Coarse registration end to end (registration/coarse/coarse_registration.hpp): FPFH, matching and
// a robust solver, then the fine stage, from arbitrary starts on the real 3DMatch and HDL-32E pairs;
// determinism, UTM-scale coordinates and unrelated clouds.
//
// The real-data runs default to 20 seeded starts each; GEOREG_LONG_TESTS=1 runs 100.

#include "io/point_cloud_io.hpp"
#include "pipeline/simulation/random_pose.hpp"
#include "registration/coarse/coarse_registration.hpp"
#include "registration/fine/registration.hpp"
#include "real_pairs.hpp"
#include "support/verdict_tally.hpp"
#include "support/data.hpp"
#include "support/long_tests.hpp"
#include "support/median.hpp"
#include "support/pose_error.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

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
  test::VerdictTally verdicts;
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
    if (!c.valid) {  // a failed coarse stage is a failed run, never an identity start
      t.verdicts.add(false, false);
      continue;
    }
    t.fine_ms.push_back(total_ms - c.time_ms);
    const test::PoseError e = test::pose_error(r.T_target_source * P, p.T_target_source);
    const bool ok = e.rotation_deg < deg && e.translation_m < m;
    t.ok += ok;
    t.verdicts.add(ok, r.valid);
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
  t.verdicts.record(prefix);
  std::printf("%s: %d/%d within tolerance, coarse valid %d, coarse in basin %d, median coarse %.1f ms, fine %.1f ms\n",
              prefix.c_str(), t.ok, t.runs, t.coarse_valid, t.coarse_ok, test::median(t.coarse_ms), test::median(t.fine_ms));
}

}  // namespace

class CoarseToFine : public ::testing::TestWithParam<CoarseSolver> {};

TEST_P(CoarseToFine, RecoversThreeDMatchFromUniformRotations) {
  const int runs = long_tests() ? 100 : 20;
  CoarseOptions co = tdm_coarse_options();
  co.solver.solver = GetParam();
  const Trials t = run_trials(three_d_match(), runs, 2024, [](std::mt19937& rng) { return random_rigid_so3(rng, 3.0); },
                              co, tdm_fine_options(), 15.0, 0.3, 5.0, 0.15);
  record(std::string("3dmatch_") + to_string(GetParam()), t);
  EXPECT_GE(t.ok, (95 * runs + 99) / 100);
  t.verdicts.expect_trustworthy();
}

TEST_P(CoarseToFine, RecoversHdl32FromAnyYawTiltAndOffset) {
  const int runs = long_tests() ? 100 : 20;
  CoarseOptions co = hdl_coarse_options();
  co.solver.solver = GetParam();
  const Trials t = run_trials(hdl32(), runs, 4242, [](std::mt19937& rng) { return random_vehicle_pose(rng, 10.0, 10.0); },
                              co, hdl_fine_options(), 10.0, 1.0, 1.0, 0.05);
  record(std::string("hdl32_") + to_string(GetParam()), t);
  EXPECT_GE(t.ok, (99 * runs + 99) / 100);
  t.verdicts.expect_trustworthy();
}

INSTANTIATE_TEST_SUITE_P(Solvers, CoarseToFine, ::testing::Values(CoarseSolver::MaxCliqueTls, CoarseSolver::Ransac),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(CoarseRegistration, SameResultForAnyThreadCount) {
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
