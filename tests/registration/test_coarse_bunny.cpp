// Coarse + fine registration of the Stanford bunny range scans from random starts (issue 4, "Stanford
// bunny"): every pair of scans that overlaps by >= 30 % under bun.conf, its source started from a
// pose uniform on SO(3), must end within 2 deg / 2 mm of the bun.conf relative pose for >= 90 % of
// the pairs.
//
// Overlap of a pair (A, B): with both scans placed by bun.conf, the fraction of A's points that
// have a point of B within 1 mm, and the same from B to A; the pair's overlap is the smaller of
// the two (each scan shares >= 30 % of its points with the other). 1 mm is the data folder
// README's fitness threshold, about twice the scans' point spacing plus their 0.3 mm RMSE.
//
// The default run registers each qualifying pair once (one seeded start per pair);
// GEOREG_LONG_TESTS=1 runs five starts per pair.

#include "io/point_cloud_io.hpp"
#include "registration/coarse/coarse_registration.hpp"
#include "pipeline/simulation/random_pose.hpp"
#include "registration/search/kdtree.hpp"
#include "support/bunny_scans.hpp"
#include "support/data.hpp"
#include "support/long_tests.hpp"
#include "support/median.hpp"
#include "support/pose_error.hpp"
#include "support/verdict_tally.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace georeg;
using namespace georeg::registration;
using namespace georeg::simulation;

namespace {

using test::long_tests;

using Scan = test::BunnyScan;
using test::load_bunny;

// Normals must face the same physical side in every scan (fpfh.hpp). The scans are height fields
// over x, y on their 400 x 512 range grid, seen along z; we put the viewpoint 1 m up +z in each
// scan's frame (an assumed standoff: any distant point on that axis orients alike).
const Eigen::Vector3d kScannerInScan(0.0, 0.0, 1.0);

/// The bunny is 0.15 m across with 0.5 mm point spacing: 3 mm keypoints give ~1-2k per scan,
/// FPFH over 5 voxels (15 mm) sees a distinctive patch of ear, back or foot.
CoarseOptions bunny_coarse_options() { return CoarseOptions::for_voxel(0.003); }

/// GICP on 1 mm voxels as StanfordBunny.Bun045OntoBun000FromPerturbedReference, but with a 2 mm
/// final gate instead of 4 mm: started at the bun.conf pose, the 4 mm gate pulls the pairs of
/// 31-51 % overlap (bun090 -> bun180, bun090 -> ear_back) 2.0-2.1 deg / 2.7 mm off, as points
/// beyond the overlap's rim find partners on the other scan's edge; with 2 mm they end within
/// 0.33 deg / 0.31 mm, and the 89 % pair bun000 -> bun045 stays at 0.08 deg / 0.12 mm. The
/// gate starts at 4x this and shrinks (RegistrationOptions), so the coarse stage's few-mm error
/// is still caught.
RegistrationOptions bunny_fine_options() {
  RegistrationOptions o;
  o.method = Method::GICP;
  o.voxel_size = 0.001;
  o.max_correspondence_distance = 0.002;
  o.num_neighbors = 20;
  return o;
}

}  // namespace

TEST(StanfordBunny, EveryOverlappingPairFromRandomStarts) {
  const std::vector<Scan> scans = load_bunny();
  ASSERT_EQ(scans.size(), 10u);

  const std::vector<test::BunnyPair> pairs = test::overlapping_pairs(scans, 0.30);
  ASSERT_FALSE(pairs.empty());

  const int starts = long_tests() ? 5 : 1;
  const CoarseOptions base = bunny_coarse_options();
  const RegistrationOptions fine = bunny_fine_options();
  std::mt19937 rng(45);
  int runs = 0, ok = 0, coarse_valid = 0;
  test::VerdictTally verdicts;
  std::vector<double> coarse_ms, total_ms;
  for (const test::BunnyPair& pr : pairs) {
    const Scan& src = scans[pr.source];
    const Scan& tgt = scans[pr.target];
    const Eigen::Isometry3d T_ref = tgt.T_world_scan.inverse() * src.T_world_scan;
    for (int k = 0; k < starts; ++k, ++runs) {
      const Eigen::Isometry3d P = random_rigid_so3(rng, 0.5);
      const io::PointCloud moved = src.cloud.transformed(P);
      CoarseOptions co = base;
      co.source_viewpoint = P * kScannerInScan;
      co.target_viewpoint = kScannerInScan;
      const auto t0 = std::chrono::steady_clock::now();
      const CoarseToFineResult r = coarse_to_fine(moved, tgt.cloud, co, fine);
      total_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      coarse_ms.push_back(r.coarse.time_ms);
      coarse_valid += r.coarse.valid;
      // Errors in the scans' own frames (estimate * P against the reference), as in
      // test_coarse_to_fine.cpp; a failed coarse stage is a failed run.
      const test::PoseError ec = test::pose_error(r.coarse.T_target_source * P, T_ref);
      const test::PoseError e = test::pose_error(r.fine.T_target_source * P, T_ref);
      const bool good = r.coarse.valid && e.rotation_deg < 2.0 && e.translation_m < 0.002;
      ok += good;
      verdicts.add(e.rotation_deg < 2.0 && e.translation_m < 0.002, r.coarse.valid && r.fine.valid);
      if (r.coarse.valid && !r.fine.valid) std::printf("  invalid: %s\n", r.fine.reasons.front().c_str());
      std::printf("  %-8s -> %-8s overlap %.2f: coarse %s %6.2f deg %6.1f mm (%zu inliers), fine %6.3f deg %5.2f mm %s\n",
                  src.name.c_str(), tgt.name.c_str(), pr.overlap, r.coarse.valid ? "valid" : "INVALID",
                  ec.rotation_deg, 1e3 * ec.translation_m, r.coarse.inliers.size(), e.rotation_deg,
                  1e3 * e.translation_m, good ? "ok" : "FAILED");
    }
  }
  RecordProperty("pairs", std::to_string(pairs.size()));
  RecordProperty("success", std::to_string(ok) + "/" + std::to_string(runs));
  RecordProperty("coarse_valid", std::to_string(coarse_valid) + "/" + std::to_string(runs));
  RecordProperty("median_coarse_ms", std::to_string(test::median(coarse_ms)));
  RecordProperty("median_total_ms", std::to_string(test::median(total_ms)));
  std::printf("bunny: %zu pairs with overlap >= 0.30, %d/%d runs within 2 deg / 2 mm, coarse valid %d, "
              "median coarse %.1f ms, coarse + fine %.1f ms\n",
              pairs.size(), ok, runs, coarse_valid, test::median(coarse_ms), test::median(total_ms));
  verdicts.record("bunny");
  EXPECT_GE(10 * ok, 9 * runs);
  verdicts.expect_trustworthy();
}
