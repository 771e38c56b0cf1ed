// Issue 4, "Targets" must-hold, end to end: sphere targets (r = 0.0725 m, 2 mm range noise) and
// checkerboard targets simulated into the REAL HDL-32E pair (pipeline/simulation/simulate_targets.hpp, a
// TLS-density ray pattern as in test_target_detection.cpp), DETECTED in both scans
// (detect_spheres, detect_checkerboards), MATCHED without ids (match_targets), ADJUSTED with the
// detections' covariances (align_targets), and a wrong correspondence flagged and excluded.
//
// Truth: the same physical targets are placed at positions p (chosen in the TARGET scan's frame)
// into target.ply and at T_ref^-1 p into source.ply, where T_ref = small_gicp/T_target_source.txt
// (p_target = T_ref p_source). So the true T_target_source of these targets is T_ref exactly (the
// reference being itself a registration result does not matter here: the targets define the truth).
// Both scans are treated as static, scanner at their frame origin.

#include "io/matrix_text.hpp"
#include "core/constants.hpp"
#include "io/point_cloud_io.hpp"
#include "pipeline/simulation/simulate_targets.hpp"
#include "registration/targets/checkerboard_target.hpp"
#include "registration/targets/sphere_target.hpp"
#include "registration/targets/target_alignment.hpp"
#include "registration/targets/target_matching.hpp"
#include "support/pose_error.hpp"
#include "target_test_support.hpp"
#include "support/data.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

namespace {

using namespace georeg;
using namespace georeg::simulation;
namespace reg = georeg::registration;
namespace pl = georeg::simulation;

void record(const std::string& key, double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  ::testing::Test::RecordProperty(key, buf);
}

/// Positions (target frame) at the given ranges with a clear line of sight (2 deg cone, range + 1 m)
/// from BOTH scanners: from the target scanner to p and from the source scanner to T_ref^-1 p; at
/// least 5 deg apart; azimuths spread, elevations near the horizon or above the HDL-32E's top beam
/// (as test_target_detection.cpp).
std::vector<Eigen::Vector3d> clear_positions(const io::PointCloud& target, const io::PointCloud& source,
                                             const Eigen::Isometry3d& T_ref, const std::vector<double>& ranges) {
  const Eigen::Isometry3d T_inv = T_ref.inverse();
  std::vector<Eigen::Vector3d> used, out;
  for (const double range : ranges) {
    bool found = false;
    for (const double el : {-2.0, 2.0, 6.0, 13.0, 16.0}) {
      for (int az = 0; az < 360 && !found; ++az) {
        const double a = (az * 37 % 360) * kRadPerDeg;
        const Eigen::Vector3d d(std::cos(el * kRadPerDeg) * std::cos(a), std::cos(el * kRadPerDeg) * std::sin(a), std::sin(el * kRadPerDeg));
        if (std::any_of(used.begin(), used.end(), [&](const Eigen::Vector3d& u) { return u.dot(d) > std::cos(5.0 * kRadPerDeg); }))
          continue;
        const Eigen::Vector3d p = range * d;
        if (test::clear_range(target, d, 2.0 * kRadPerDeg) < range + 1.0) continue;
        const Eigen::Vector3d q = T_inv * p;
        if (test::clear_range(source, q.normalized(), 2.0 * kRadPerDeg) < q.norm() + 1.0) continue;
        used.push_back(d), out.push_back(p), found = true;
      }
      if (found) break;
    }
    EXPECT_TRUE(found) << "no clear position for range " << range;
  }
  return out;
}

struct Scan {
  std::vector<reg::TargetObservation> obs;  ///< detections, id = index (no truth ids)
  std::vector<int> truth_id;                ///< physical target of each detection (-1 = false)
};

}  // namespace

TEST(TargetEndToEnd, SimulatedIntoRealPairDetectMatchAdjustSnoop) {
  const std::string dir = test::data_path("pointclouds/hdl32_lidar_pair_koide/small_gicp/");
  const io::PointCloud target_real = io::read_point_cloud(dir + "target.ply");
  const io::PointCloud source_real = io::read_point_cloud(dir + "source.ply");
  const Eigen::Isometry3d T_ref = io::read_transform_text(dir + "T_target_source.txt");

  // 4 spheres (ids 0..3) and 4 boards (ids 10..13), 4-30 m, in the target frame.
  const std::vector<double> sphere_ranges{6.0, 12.0, 20.0, 30.0}, board_ranges{4.0, 10.0, 18.0, 28.0};
  std::vector<double> all = sphere_ranges;
  all.insert(all.end(), board_ranges.begin(), board_ranges.end());
  const std::vector<Eigen::Vector3d> pos = clear_positions(target_real, source_real, T_ref, all);
  ASSERT_EQ(pos.size(), all.size());
  const Eigen::Isometry3d T_inv = T_ref.inverse();
  std::vector<pl::SphereTarget> sph_t, sph_s;
  std::vector<pl::CheckerboardTarget> brd_t, brd_s;
  for (std::size_t k = 0; k < pos.size(); ++k) {
    if (k < sphere_ranges.size()) {
      pl::SphereTarget s;
      s.id = static_cast<int>(k);
      s.centre = pos[k];
      sph_t.push_back(s);
      s.centre = T_inv * pos[k];
      sph_s.push_back(s);
    } else {
      pl::CheckerboardTarget b;
      b.id = 10 + static_cast<int>(k - sphere_ranges.size());
      b.centre = pos[k];
      b.normal = Eigen::AngleAxisd(20.0 * kRadPerDeg, Eigen::Vector3d::UnitZ()) * (-pos[k].normalized());
      b.up_hint = Eigen::AngleAxisd(30.0 * kRadPerDeg, b.normal) * Eigen::Vector3d::UnitZ();
      brd_t.push_back(b);
      b.centre = T_inv * b.centre;
      b.normal = T_inv.linear() * b.normal;
      b.up_hint = T_inv.linear() * b.up_hint;
      brd_s.push_back(b);
    }
  }

  const pl::TargetInsertionResult ins_t = pl::insert_targets(target_real, sph_t, brd_t, test::tls_target_insertion(41));
  const pl::TargetInsertionResult ins_s = pl::insert_targets(source_real, sph_s, brd_s, test::tls_target_insertion(42));

  // --- detect ---------------------------------------------------------------------------------
  std::size_t truth_total = 0, detected = 0, false_det = 0;
  double sphere_ss = 0.0, sphere_worst = 0.0, board_ss = 0.0;
  std::size_t sphere_n = 0, board_n = 0;
  auto detect = [&](const io::PointCloud& cloud, const std::vector<pl::SphereTarget>& spheres,
                    const std::vector<pl::CheckerboardTarget>& boards, const char* name) {
    Scan scan;
    reg::SphereDetectionOptions so;
    so.threads = 2;
    so.seed = 3;
    const reg::SphereDetectionResult sr = reg::detect_spheres(cloud, so);
    reg::CheckerboardDetectionOptions co;
    co.threads = 2;
    co.seed = 3;
    const reg::CheckerboardDetectionResult cr = reg::detect_checkerboards(cloud, co);
    for (const auto& s : sr.spheres) {
      reg::TargetObservation o;
      o.id = static_cast<int>(scan.obs.size());
      o.centre = s.centre, o.covariance = s.covariance;
      scan.obs.push_back(o), scan.truth_id.push_back(-1);
    }
    const std::size_t first_board = scan.obs.size();
    for (const auto& b : cr.boards) {
      reg::TargetObservation o;
      o.id = static_cast<int>(scan.obs.size());
      o.centre = b.centre, o.covariance = b.covariance;
      scan.obs.push_back(o), scan.truth_id.push_back(-1);
    }
    for (const pl::SphereTarget& s : spheres) {
      if (s.centre.norm() > 30.0 + 1e-6) continue;
      ++truth_total;
      const int j = test::nearest_detection(sr.spheres, s.centre, 0.05);
      EXPECT_GE(j, 0) << name << ": sphere " << s.id << " at " << s.centre.norm() << " m not detected";
      if (j < 0) continue;
      ++detected;
      scan.truth_id[static_cast<std::size_t>(j)] = s.id;
      const double e = (sr.spheres[j].centre - s.centre).norm();
      sphere_ss += e * e, ++sphere_n, sphere_worst = std::max(sphere_worst, e);
      std::cout << name << ": sphere " << s.id << " at " << s.centre.norm() << " m: error " << 1e3 * e
                << " mm, sigma " << 1e3 * std::sqrt(sr.spheres[j].covariance.trace()) << " mm, "
                << sr.spheres[j].inliers.size() << " points\n";
    }
    for (const pl::CheckerboardTarget& b : boards) {
      if (b.centre.norm() > 30.0 + 1e-6) continue;
      ++truth_total;
      const int j = test::nearest_detection(cr.boards, b.centre, 0.05);
      EXPECT_GE(j, 0) << name << ": board " << b.id << " at " << b.centre.norm() << " m not detected";
      if (j < 0) continue;
      ++detected;
      scan.truth_id[first_board + static_cast<std::size_t>(j)] = b.id;
      const double e = (cr.boards[j].centre - b.centre).norm();
      board_ss += e * e, ++board_n;
      std::cout << name << ": board " << b.id << " at " << b.centre.norm() << " m: error " << 1e3 * e
                << " mm, sigma " << 1e3 * std::sqrt(cr.boards[j].covariance.trace()) << " mm\n";
    }
    for (const int id : scan.truth_id) false_det += id < 0;
    for (std::size_t j = 0; j < scan.obs.size(); ++j)
      if (scan.truth_id[j] < 0) ADD_FAILURE() << name << ": false detection at " << scan.obs[j].centre.transpose();
    return scan;
  };
  const Scan det_t = detect(ins_t.cloud, sph_t, brd_t, "target");
  const Scan det_s = detect(ins_s.cloud, sph_s, brd_s, "source");
  const double sphere_rms = std::sqrt(sphere_ss / std::max<std::size_t>(sphere_n, 1));
  record("targets_within_30m", static_cast<double>(truth_total));
  record("targets_detected", static_cast<double>(detected));
  record("false_detections", static_cast<double>(false_det));
  record("sphere_centre_rms_mm", 1e3 * sphere_rms);
  record("sphere_centre_worst_mm", 1e3 * sphere_worst);
  record("board_centre_rms_mm", 1e3 * std::sqrt(board_ss / std::max<std::size_t>(board_n, 1)));
  EXPECT_EQ(detected, truth_total);
  EXPECT_EQ(false_det, 0u);
  EXPECT_LT(sphere_rms, 0.002);

  // --- match without ids (all detections, spheres and boards together) -------------------------
  const reg::TargetMatchingResult m = reg::match_targets(det_s.obs, det_t.obs);
  ASSERT_TRUE(m.valid) << m.message;
  std::size_t wrong_matches = 0;
  for (const auto& [i, k] : m.matches) wrong_matches += det_s.truth_id[i] < 0 || det_s.truth_id[i] != det_t.truth_id[k];
  record("matches", static_cast<double>(m.matches.size()));
  record("wrong_matches", static_cast<double>(wrong_matches));
  EXPECT_EQ(m.matches.size(), detected / 2) << m.message;
  EXPECT_EQ(wrong_matches, 0u);

  // --- adjust on the 4 matched spheres ----------------------------------------------------------
  std::vector<reg::TargetPair> sphere_pairs, board_pairs;
  for (std::size_t p = 0; p < m.matches.size(); ++p) {
    const int id = det_t.truth_id[m.matches[p].second];
    if (id < 0) continue;
    (id < 10 ? sphere_pairs : board_pairs).push_back(m.pairs[p]);
  }
  ASSERT_EQ(sphere_pairs.size(), 4u);
  const reg::TargetAlignmentResult r4 = reg::align_targets(sphere_pairs);
  ASSERT_TRUE(r4.valid) << r4.message;
  const auto e4 = test::pose_error(r4.T_target_source, T_ref);
  record("four_spheres_rotation_error_deg", e4.rotation_deg);
  record("four_spheres_translation_error_mm", 1e3 * e4.translation_m);
  record("four_spheres_sigma0", r4.sigma0);
  record("four_spheres_excluded", static_cast<double>(r4.excluded.size()));
  std::cout << "4 spheres: " << r4.brief_report() << "\n";
  EXPECT_LT(e4.rotation_deg, 0.02);
  EXPECT_LT(e4.translation_m, 0.003);
  EXPECT_TRUE(r4.excluded.empty());

  // --- one wrong correspondence added: a spurious pair (source board A <-> target board B) ---------
  // Every ordered pair of distinct boards (12), each added to the 4 sphere pairs in turn; the one
  // with the first two boards is also checked in detail below.
  ASSERT_GE(board_pairs.size(), 2u);
  int trials = 0, flagged = 0, flagged_iso = 0;
  for (std::size_t a = 0; a < board_pairs.size(); ++a)
    for (std::size_t b = 0; b < board_pairs.size(); ++b) {
      if (a == b) continue;
      reg::TargetPair wrong{board_pairs[a].source, board_pairs[b].target};
      wrong.source.id = 100, wrong.target.id = 101;
      std::vector<reg::TargetPair> set = sphere_pairs;
      set.push_back(wrong);
      const reg::TargetAlignmentResult r = reg::align_targets(set);
      const bool ok = r.valid && r.excluded.size() == 1 && r.excluded[0].source_id == 100;
      const auto e = test::pose_error(r.T_target_source, T_ref);
      ++trials, flagged += ok;
      // Diagnostic only: the same sets with every covariance replaced by 2 mm RMS isotropic.
      for (auto& p : set) p.source.covariance = p.target.covariance = Eigen::Matrix3d::Identity() * (4e-6 / 3.0);
      const reg::TargetAlignmentResult ri = reg::align_targets(set);
      flagged_iso += ri.valid && ri.excluded.size() == 1 && ri.excluded[0].source_id == 100;
      std::cout << "wrong pair board " << a << " -> board " << b << " (gross "
                << (T_ref * wrong.source.centre - wrong.target.centre).norm() << " m): "
                << (ok ? "flagged" : "NOT flagged") << ", excluded";
      for (const auto& x : r.excluded) std::cout << " " << x.source_id << " (w " << x.w << ")";
      std::cout << "; error " << e.rotation_deg << " deg / " << 1e3 * e.translation_m << " mm; isotropic: "
                << (ri.excluded.size() == 1 && ri.excluded[0].source_id == 100 ? "flagged" : "NOT flagged") << "\n";
    }
  record("wrong_pair_trials", trials);
  record("wrong_pair_flagged", flagged);
  record("wrong_pair_flagged_isotropic_cov_diagnostic", flagged_iso);
  EXPECT_EQ(flagged, trials);

  reg::TargetPair spurious{board_pairs[0].source, board_pairs[1].target};
  spurious.source.id = 100, spurious.target.id = 101;
  std::vector<reg::TargetPair> with_wrong = sphere_pairs;
  with_wrong.push_back(spurious);
  // (Plain least squares without snooping is not asserted to put its largest |w| on the wrong
  // pair: a metre-scale outlier among five targets swamps a good one there. align_targets tests
  // at a robust first estimate for exactly that reason.)
  const reg::TargetAlignmentResult r5 = reg::align_targets(with_wrong);
  ASSERT_TRUE(r5.valid) << r5.message;
  std::cout << "4 spheres + 1 wrong: " << r5.brief_report() << "\n";
  ASSERT_EQ(r5.excluded.size(), 1u);
  EXPECT_EQ(r5.excluded[0].source_id, 100);
  EXPECT_EQ(r5.excluded[0].target_id, 101);
  EXPECT_EQ(r5.excluded[0].round, 0);
  EXPECT_FALSE(r5.residuals.back().used);
  EXPECT_FALSE(r5.outliers_remaining);
  const auto e5 = test::pose_error(r5.T_target_source, T_ref);
  record("wrong_pair_gross_error_m", (T_ref * spurious.source.centre - spurious.target.centre).norm());
  record("excluded_source_id", r5.excluded[0].source_id);
  record("excluded_target_id", r5.excluded[0].target_id);
  record("excluded_w", r5.excluded[0].w);
  record("excluded_w_critical", r5.excluded[0].critical);
  record("after_exclusion_rotation_error_deg", e5.rotation_deg);
  record("after_exclusion_translation_error_mm", 1e3 * e5.translation_m);
  EXPECT_LT(e5.rotation_deg, 0.02);
  EXPECT_LT(e5.translation_m, 0.003);
}
