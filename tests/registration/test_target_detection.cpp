// Sphere and checkerboard target detection (issue 4 item 3), on targets simulated into REAL scans
// (pipeline/simulation/simulate_targets.hpp) with a TLS-density ray pattern and 2 mm range noise, and on the
// real scans alone (false detections).

#include "registration/targets/checkerboard_target.hpp"
#include "core/constants.hpp"
#include "registration/targets/sphere_target.hpp"

#include "io/point_cloud_io.hpp"
#include "pipeline/simulation/simulate_targets.hpp"
#include "target_test_support.hpp"
#include "support/data.hpp"

#include <gtest/gtest.h>

#include <iostream>

#include <algorithm>
#include <chrono>
#include <limits>
#include <numeric>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

namespace {

using namespace georeg;
using namespace georeg::simulation;

void record(const std::string& key, double value) {
  std::ostringstream text;
  text << value;
  ::testing::Test::RecordProperty(key, text.str());
}

io::PointCloud koide_scan(const std::string& name) {
  return io::read_point_cloud(test::data_path("pointclouds/hdl32_lidar_pair_koide/small_gicp/" + name));
}

/// Directions with a clear line of sight to `range` + 1 m (2 deg cone), at least 5 deg apart from
/// each other; searched over azimuth (1 deg steps) at a few elevations near the horizon, then above
/// the HDL-32E's top beam (+10.67 deg), where a real scan has nothing to hide a target.
std::vector<Eigen::Vector3d> clear_directions(const io::PointCloud& cloud, const std::vector<double>& ranges) {
  std::vector<Eigen::Vector3d> used, out;
  for (const double range : ranges) {
    bool found = false;
    for (const double el : {-2.0, 2.0, 6.0, 13.0, 16.0}) {
      for (int az = 0; az < 360 && !found; ++az) {
        const double a = (az * 37 % 360) * kRadPerDeg;  // spread the choices around the scanner
        const Eigen::Vector3d d(std::cos(el * kRadPerDeg) * std::cos(a), std::cos(el * kRadPerDeg) * std::sin(a), std::sin(el * kRadPerDeg));
        if (std::any_of(used.begin(), used.end(), [&](const Eigen::Vector3d& u) { return u.dot(d) > std::cos(5.0 * kRadPerDeg); }))
          continue;
        if (test::clear_range(cloud, d, 2.0 * kRadPerDeg) < range + 1.0) continue;
        used.push_back(d), out.push_back(d), found = true;
      }
      if (found) break;
    }
    EXPECT_TRUE(found) << "no clear direction for range " << range;
  }
  return out;
}

struct SimulatedTargets {
  simulation::TargetInsertionResult scan;
  std::vector<simulation::SphereTarget> spheres;
  std::vector<simulation::CheckerboardTarget> boards;
};

/// Spheres (r = 0.0725 m) and 0.3 m 2 x 2 boards at 3..30 m simulated into `real` by a TLS pattern
/// of 0.03 deg (~16 mm at 30 m), 2 mm range noise; the HDL-32E's sparser rings hide what lies behind
/// them within 0.7 deg.
/// `board_roll_deg` turns the boards in their plane: with point-sampled intensity, an edge parallel
/// to the scan lines is only located to within one point spacing (every sample lies on the same
/// side), while an oblique edge crosses the scan lines at every phase and is located far better.
SimulatedTargets simulate(const io::PointCloud& real, std::uint64_t seed, double board_roll_deg = 30.0) {
  const std::vector<double> ranges{3.0, 6.0, 10.0, 15.0, 20.0, 25.0, 30.0};
  std::vector<double> all = ranges;
  all.insert(all.end(), ranges.begin(), ranges.end());
  const std::vector<Eigen::Vector3d> dirs = clear_directions(real, all);
  SimulatedTargets t;
  for (std::size_t k = 0; k < dirs.size(); ++k) {
    const double range = all[k];
    if (k < ranges.size()) {
      simulation::SphereTarget s;
      s.id = static_cast<int>(k);
      s.centre = range * dirs[k];
      t.spheres.push_back(s);
    } else {
      simulation::CheckerboardTarget b;
      b.id = static_cast<int>(k);
      b.centre = range * dirs[k];
      // Facing the scanner, turned 20 deg about the vertical: an oblique view.
      b.normal = Eigen::AngleAxisd(20.0 * kRadPerDeg, Eigen::Vector3d::UnitZ()) * (-dirs[k]);
      b.up_hint = Eigen::AngleAxisd(board_roll_deg * kRadPerDeg, b.normal) * Eigen::Vector3d::UnitZ();
      t.boards.push_back(b);
    }
  }
  const simulation::TargetInsertionOptions o = test::tls_target_insertion(seed);
  t.scan = simulation::insert_targets(real, t.spheres, t.boards, o);
  return t;
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// --- sphere fit -------------------------------------------------------------------------------

TEST(SphereFit, CovarianceMatchesMonteCarloScatter) {
  // A hemisphere cap seen from +x, 300 points, 2 mm noise along the ray; the centre errors
  // normalised by the reported covariance have chi^2(3) statistics (mean 3).
  const Eigen::Vector3d centre(5.4e5, 5.8e6, 120.0);  // UTM-scale coordinates
  const double R = 0.0725;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  double chi2 = 0.0, err_ss = 0.0;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    std::vector<Eigen::Vector3d> pts;
    while (pts.size() < 300) {
      const double y = uni(rng), z = uni(rng);
      if (y * y + z * z > 0.95) continue;
      const Eigen::Vector3d n(std::sqrt(1.0 - y * y - z * z), y, z);
      pts.push_back(centre + (R + noise(rng)) * n);
    }
    std::vector<std::size_t> idx(pts.size());
    std::iota(idx.begin(), idx.end(), 0);
    const registration::SphereFit f = registration::fit_sphere(pts, idx, centre + Eigen::Vector3d(0.01, -0.01, 0.005));
    ASSERT_TRUE(f.converged) << f.termination;
    const Eigen::Vector3d e = f.centre - centre;
    chi2 += e.dot(f.covariance.inverse() * e);
    err_ss += e.squaredNorm();
    EXPECT_NEAR(f.sigma0_m, 0.002, 0.0004);
    EXPECT_GT(f.coverage, 0.8);
  }
  EXPECT_NEAR(chi2 / trials, 3.0, 0.6);
  record("fit_centre_rms_mm", 1e3 * std::sqrt(err_ss / trials));
  record("fit_chi2_mean", chi2 / trials);
}

TEST(SphereFit, FreeRadiusAndBadOptions) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) {
      const double a = (i - 9.5) * 0.07, b = (j - 9.5) * 0.07;
      pts.push_back(0.1 * Eigen::Vector3d(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b)));
    }
  std::vector<std::size_t> idx(pts.size());
  std::iota(idx.begin(), idx.end(), 0);
  registration::SphereFitOptions o;
  o.radius_m = 0.095;
  o.estimate_radius = true;
  o.inlier_band_m = 0.02;
  const registration::SphereFit f = registration::fit_sphere(pts, idx, Eigen::Vector3d(0.01, 0.0, 0.0), o);
  ASSERT_TRUE(f.converged);
  EXPECT_NEAR(f.radius_m, 0.1, 1e-9);
  EXPECT_LT(f.centre.norm(), 1e-9);
  o.inlier_band_m = 0.0;
  try {
    registration::fit_sphere(pts, idx, Eigen::Vector3d::Zero(), o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SphereFitOptions.inlier_band_m"), std::string::npos) << e.what();
  }
  registration::SphereDetectionOptions d;
  d.min_coverage = 1.5;
  EXPECT_THROW(registration::detect_spheres(io::PointCloud{}, d), std::invalid_argument);
  registration::CheckerboardDetectionOptions c;
  c.squares = 3;
  try {
    registration::detect_checkerboards(io::PointCloud{}, c);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("CheckerboardDetectionOptions.squares"), std::string::npos) << e.what();
  }
  io::PointCloud no_intensity;
  no_intensity.points.assign(100, Eigen::Vector3d::Ones());
  EXPECT_THROW(registration::detect_checkerboards(no_intensity, {}), std::invalid_argument);
}

// --- detection in real scans ------------------------------------------------------------------

TEST(SphereDetection, TargetsSimulatedIntoRealScans) {
  std::size_t truth_total = 0, detected = 0, false_detections = 0;
  double ss = 0.0, worst = 0.0, time_ms = 0.0;
  int scans = 0;
  for (const char* name : {"target.ply", "source.ply"}) {
    const io::PointCloud real = koide_scan(name);
    const SimulatedTargets sim = simulate(real, 11 + scans);
    registration::SphereDetectionOptions o;
    o.threads = 2;
    const auto t0 = std::chrono::steady_clock::now();
    const registration::SphereDetectionResult r = registration::detect_spheres(sim.scan.cloud, o);
    time_ms += ms_since(t0);
    ++scans;
    std::vector<bool> matched(r.spheres.size(), false);
    for (const simulation::SphereTarget& s : sim.spheres) {
      if (s.centre.norm() > 30.0 + 1e-9) continue;
      ++truth_total;
      const int j = test::nearest_detection(r.spheres, s.centre, 0.05);
      EXPECT_GE(j, 0) << name << ": sphere " << s.id << " at " << s.centre.norm() << " m not detected";
      if (j < 0) continue;
      matched[static_cast<std::size_t>(j)] = true;
      ++detected;
      const double e = (r.spheres[j].centre - s.centre).norm();
      ss += e * e, worst = std::max(worst, e);
      // The reported precision is of the size of the error (within 4 sigma of the trace).
      EXPECT_LT(e, 4.0 * std::sqrt(r.spheres[j].covariance.trace()) + 2e-4) << name << " sphere " << s.id;
    }
    for (std::size_t j = 0; j < matched.size(); ++j)
      if (!matched[j])
        ADD_FAILURE() << name << ": false sphere at " << r.spheres[j].centre.transpose() << " ("
                      << r.spheres[j].inliers.size() << " points, rms " << r.spheres[j].rms_m << ", coverage "
                      << r.spheres[j].coverage << ")";
    for (const bool m : matched) false_detections += !m;
  }
  const double rate = static_cast<double>(detected) / static_cast<double>(truth_total);
  const double rms = std::sqrt(ss / std::max<std::size_t>(detected, 1));
  record("sphere_detection_rate", rate);
  record("sphere_centre_rms_mm", 1e3 * rms);
  record("sphere_centre_worst_mm", 1e3 * worst);
  record("sphere_false_detections_with_targets", static_cast<double>(false_detections));
  record("sphere_time_per_scan_ms", time_ms / scans);
  EXPECT_EQ(rate, 1.0);
  EXPECT_LT(rms, 0.002);
  EXPECT_EQ(false_detections, 0u);
}

TEST(SphereDetection, FreeRadiusEstimate) {
  const io::PointCloud real = koide_scan("target.ply");
  const SimulatedTargets sim = simulate(real, 5);
  registration::SphereDetectionOptions o;
  o.fit.estimate_radius = true;
  const registration::SphereDetectionResult r = registration::detect_spheres(sim.scan.cloud, o);
  double ss = 0.0;
  std::size_t n = 0;
  for (const simulation::SphereTarget& s : sim.spheres) {
    const int j = test::nearest_detection(r.spheres, s.centre, 0.05);
    ASSERT_GE(j, 0) << "sphere at " << s.centre.norm() << " m";
    EXPECT_NEAR(r.spheres[j].radius_m, s.radius_m, std::max(0.003, 4.0 * r.spheres[j].radius_sigma_m));
    ss += std::pow(r.spheres[j].radius_m - s.radius_m, 2), ++n;
  }
  record("sphere_free_radius_rms_mm", 1e3 * std::sqrt(ss / n));
}

TEST(SphereDetection, NoFalseDetectionsOnRealScans) {
  std::size_t false_detections = 0, points = 0, candidates = 0;
  for (const std::string& path :
       {std::string("pointclouds/hdl32_lidar_pair_koide/small_gicp/target.ply"),
        std::string("pointclouds/hdl32_lidar_pair_koide/small_gicp/source.ply"),
        std::string("pointclouds/3dtk_uos_scans/scan000.3d"), std::string("pointclouds/3dtk_uos_scans/scan001.3d"),
        std::string("pointclouds/3dtk_uos_scans/scan002.3d")}) {
    io::PointCloud cloud = io::read_point_cloud(test::data_path(path));
    const registration::SphereDetectionResult r = registration::detect_spheres(cloud, {});
    false_detections += r.spheres.size();
    points += cloud.size();
    candidates += r.candidates;
    const registration::SphereRejections& why = r.rejected;
    std::cout << path << ": " << cloud.size() << " points, " << r.candidates << " candidates, rejected: "
              << why.too_few_points << " few points, " << why.not_converged << " not converged, " << why.radius_misfit
              << " radius, " << why.rms << " rms, " << why.coverage << " coverage, " << why.surroundings
              << " surroundings, " << why.duplicate << " duplicates; " << r.time_ms << " ms\n";
    for (const registration::SphereFit& s : r.spheres)
      ADD_FAILURE() << path << ": false sphere at " << s.centre.transpose() << " (" << s.inliers.size()
                    << " points, rms " << s.rms_m << ", coverage " << s.coverage << ")";
  }
  record("sphere_false_detections_real", static_cast<double>(false_detections));
  record("sphere_candidates_real", static_cast<double>(candidates));
  EXPECT_EQ(false_detections, 0u);
}

TEST(SphereDetection, DeterministicAcrossThreadCounts) {
  const SimulatedTargets sim = simulate(koide_scan("target.ply"), 3);
  registration::SphereDetectionOptions o;
  o.threads = 1;
  const auto a = registration::detect_spheres(sim.scan.cloud, o);
  o.threads = 2;
  const auto b = registration::detect_spheres(sim.scan.cloud, o);
  ASSERT_EQ(a.spheres.size(), b.spheres.size());
  for (std::size_t j = 0; j < a.spheres.size(); ++j) {
    EXPECT_EQ(a.spheres[j].centre, b.spheres[j].centre);
    EXPECT_EQ(a.spheres[j].inliers, b.spheres[j].inliers);
  }
}

TEST(CheckerboardDetection, TargetsSimulatedIntoRealScans) {
  std::size_t truth_total = 0, detected = 0, false_detections = 0;
  double ss = 0.0, worst = 0.0, time_ms = 0.0, normal_ss = 0.0;
  int scans = 0;
  for (const char* name : {"target.ply", "source.ply"}) {
    const io::PointCloud real = koide_scan(name);
    const SimulatedTargets sim = simulate(real, 21 + scans);
    registration::CheckerboardDetectionOptions o;
    o.threads = 2;
    const auto t0 = std::chrono::steady_clock::now();
    const registration::CheckerboardDetectionResult r = registration::detect_checkerboards(sim.scan.cloud, o);
    time_ms += ms_since(t0);
    ++scans;
    std::vector<bool> matched(r.boards.size(), false);
    for (const simulation::CheckerboardTarget& b : sim.boards) {
      if (b.centre.norm() > 30.0 + 1e-9) continue;
      ++truth_total;
      const int j = test::nearest_detection(r.boards, b.centre, 0.05);
      EXPECT_GE(j, 0) << name << ": board " << b.id << " at " << b.centre.norm() << " m not detected";
      if (j < 0) continue;
      matched[static_cast<std::size_t>(j)] = true;
      ++detected;
      const double e = (r.boards[j].centre - b.centre).norm();
      ss += e * e, worst = std::max(worst, e);
      std::cout << name << ": board at " << b.centre.norm() << " m: error " << 1e3 * e << " mm, sigma "
                << 1e3 * std::sqrt(r.boards[j].covariance.trace()) << " mm, pixel " << 1e3 * r.boards[j].pixel_m
                << " mm, " << r.boards[j].inliers.size() << " points\n";
      normal_ss += std::pow(std::acos(std::min(1.0, r.boards[j].normal.dot(b.normal))), 2);
    }
    for (const bool m : matched) false_detections += !m;
  }
  const double rate = static_cast<double>(detected) / static_cast<double>(truth_total);
  const double rms = std::sqrt(ss / std::max<std::size_t>(detected, 1));
  record("board_detection_rate", rate);
  record("board_centre_rms_mm", 1e3 * rms);
  record("board_centre_worst_mm", 1e3 * worst);
  record("board_normal_rms_deg", std::sqrt(normal_ss / std::max<std::size_t>(detected, 1)) / kRadPerDeg);
  record("board_false_detections_with_targets", static_cast<double>(false_detections));
  record("board_time_per_scan_ms", time_ms / scans);
  EXPECT_EQ(rate, 1.0);
  EXPECT_LT(rms, 0.005);
  EXPECT_EQ(false_detections, 0u);
}

TEST(CheckerboardDetection, NoFalseDetectionsOnRealScans) {
  std::size_t false_detections = 0, candidates = 0;
  for (const char* name : {"target.ply", "source.ply"}) {
    const io::PointCloud real = koide_scan(name);
    const registration::CheckerboardDetectionResult r = registration::detect_checkerboards(real, {});
    false_detections += r.boards.size();
    candidates += r.candidates;
    for (const auto& b : r.boards) ADD_FAILURE() << name << ": false board at " << b.centre.transpose();
  }
  record("board_false_detections_real", static_cast<double>(false_detections));
  record("board_candidates_real", static_cast<double>(candidates));
  EXPECT_EQ(false_detections, 0u);
}

TEST(CheckerboardDetection, EdgesAlignedWithScanLines) {
  // Boards upright (edges parallel to the scan rows and columns): the sampling limit. Every board
  // is still found, each centre within one point spacing (the image pixel) of the truth.
  const SimulatedTargets sim = simulate(koide_scan("target.ply"), 31, 0.0);
  const registration::CheckerboardDetectionResult r = registration::detect_checkerboards(sim.scan.cloud, {});
  double ss = 0.0;
  for (const simulation::CheckerboardTarget& b : sim.boards) {
    const int j = test::nearest_detection(r.boards, b.centre, 0.05);
    ASSERT_GE(j, 0) << "board at " << b.centre.norm() << " m not detected";
    const double e = (r.boards[j].centre - b.centre).norm();
    EXPECT_LT(e, r.boards[j].pixel_m) << "board at " << b.centre.norm() << " m";
    ss += e * e;
  }
  EXPECT_EQ(r.boards.size(), sim.boards.size());
  record("board_aligned_centre_rms_mm", 1e3 * std::sqrt(ss / sim.boards.size()));
}
