// Scene and scanner simulator (pipeline/simulation/scene*.hpp, simulate_*.hpp): ray-primitive intersections
// against closed forms; the grid agrees with brute force; noise-free scans lie on the surfaces to
// 1e-9 m (1e-8 m at UTM coordinates); range noise has the stated sigma; a moving LiDAR's truth lies
// on the surfaces while the sweep-start pose shows distortion of speed x time; sphere and
// checkerboard targets have the right geometry and intensity; targets simulated into a REAL
// HDL-32E scan replace what they occlude, with the expected point count.

#include "io/point_cloud_io.hpp"
#include "core/constants.hpp"
#include "pipeline/simulation/scene.hpp"
#include "pipeline/simulation/simulate_scanner.hpp"
#include "pipeline/simulation/simulate_scene.hpp"
#include "pipeline/simulation/simulate_targets.hpp"
#include "support/data.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>
#include <string>

using namespace georeg::simulation;

namespace {


void record(const std::string& key, double value) {
  std::ostringstream text;
  text << std::setprecision(4) << value;
  ::testing::Test::RecordProperty(key, text.str());
}

Ray ray(const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return {o, d.normalized()}; }

/// The street of these tests: sloped ground, default relief, three spheres and a checkerboard.
StreetOptions test_street(const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  StreetOptions o;
  o.origin = origin;
  o.slope_along = 0.02;
  o.slope_across = -0.01;
  o.spheres = {{1, {5.0, 3.0, 1.5}}, {2, {-6.0, -4.0, 1.2}}, {3, {12.0, -2.5, 2.0}}};
  CheckerboardTarget board;
  board.id = 10;
  board.centre = {-8.0, 5.0, 1.5};
  board.normal = (Eigen::Vector3d(2.0, 1.0, 1.6) - board.centre).normalized();
  board.side_m = 0.6;
  board.squares = 4;
  o.checkerboards = {board};
  return o;
}

Eigen::Isometry3d tls_pose(const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = origin + Eigen::Vector3d(2.0, 1.0, 1.6);
  return T;
}

/// Largest |T p_scanner - truth| and largest distance of the truth to the scene surface.
struct OnSurface {
  double max_cloud_vs_truth = 0.0, max_truth_to_surface = 0.0;
};
OnSurface check_on_surface(const Scene& scene, const SimulatedScan& scan, const Eigen::Isometry3d& T) {
  OnSurface r;
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    r.max_cloud_vs_truth = std::max(r.max_cloud_vs_truth, (T * scan.cloud.points[i] - scan.truth.point_world[i]).norm());
    r.max_truth_to_surface = std::max(r.max_truth_to_surface, scene.distance_to_surface(scan.truth.point_world[i]).distance);
  }
  return r;
}

}  // namespace

// --- primitives -------------------------------------------------------------------------------

TEST(ScenePrimitives, SphereClosedForm) {
  const Sphere s{{1.0, 2.0, 3.0}, 0.0725};
  SurfaceHit h;
  const double b = 0.03;  // impact parameter
  ASSERT_TRUE(intersect(s, ray({-29.0, 2.0 + b, 3.0}, Eigen::Vector3d::UnitX()), 0.0, 1e9, h));
  EXPECT_NEAR(h.t, 30.0 - std::sqrt(0.0725 * 0.0725 - b * b), 1e-12);
  EXPECT_NEAR(h.normal.x(), -std::sqrt(0.0725 * 0.0725 - b * b) / 0.0725, 1e-12);
  EXPECT_FALSE(intersect(s, ray({-29.0, 2.0 + 0.073, 3.0}, Eigen::Vector3d::UnitX()), 0.0, 1e9, h));
  EXPECT_FALSE(intersect(s, ray({-29.0, 2.0, 3.0}, Eigen::Vector3d::UnitX()), 0.0, 29.0, h));  // beyond t_max
  ASSERT_TRUE(intersect(s, ray({1.0, 2.0, 3.0}, Eigen::Vector3d::UnitZ()), 0.0, 1e9, h));       // from inside
  EXPECT_NEAR(h.t, 0.0725, 1e-15);
  EXPECT_NEAR(h.normal.z(), -1.0, 1e-15);  // faces the ray
  EXPECT_NEAR(distance_to_surface(s, {1.0, 2.0, 4.0}), 1.0 - 0.0725, 1e-15);
  EXPECT_NEAR(distance_to_surface(s, {1.0, 2.0, 3.05}), 0.0725 - 0.05, 1e-15);
}

TEST(ScenePrimitives, BoxClosedForm) {
  Box b;
  b.centre = {10.0, 0.0, 0.0};
  b.half_extent = {0.5, 1.0, 2.0};
  b.R_world_box = Eigen::AngleAxisd(30.0 * georeg::kRadPerDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d ax = b.R_world_box.col(0);
  SurfaceHit h;
  // Along the box x axis through a point off-centre in y and z: enters the -x face at D - 0.5.
  const Eigen::Vector3d o = b.centre - 7.0 * ax + 0.3 * b.R_world_box.col(1) + 1.1 * Eigen::Vector3d::UnitZ();
  ASSERT_TRUE(intersect(b, ray(o, ax), 0.0, 1e9, h));
  EXPECT_NEAR(h.t, 6.5, 1e-12);
  EXPECT_NEAR((h.normal + ax).norm(), 0.0, 1e-12);
  // Oblique ray to the top face: z from 5 down to 2 along (1, 0, -1)/sqrt2 in box axes.
  const Eigen::Vector3d d = (b.R_world_box * Eigen::Vector3d(1.0, 0.0, -1.0)).normalized();
  ASSERT_TRUE(intersect(b, ray(b.centre + Eigen::Vector3d(0, 0, 5) - 3.1 * ax, d), 0.0, 1e9, h));
  EXPECT_NEAR(h.t, 3.0 * std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(h.normal.z(), 1.0, 1e-12);
  EXPECT_FALSE(intersect(b, ray(b.centre + 1.01 * b.R_world_box.col(1) - 5.0 * ax, ax), 0.0, 1e9, h));
  ASSERT_TRUE(intersect(b, ray(b.centre, Eigen::Vector3d::UnitZ()), 0.0, 1e9, h));  // from inside
  EXPECT_NEAR(h.t, 2.0, 1e-12);
  EXPECT_NEAR(distance_to_surface(b, b.centre), 0.5, 1e-12);  // inside: nearest face
  const Eigen::Vector3d corner = b.centre + b.R_world_box * Eigen::Vector3d(0.5, 1.0, 2.0);
  EXPECT_NEAR(distance_to_surface(b, corner + b.R_world_box * Eigen::Vector3d(3.0, 4.0, 0.0)), 5.0, 1e-12);
}

TEST(ScenePrimitives, CylinderClosedForm) {
  const Cylinder c{{3.0, -2.0, -1.0}, 0.1, 7.0};
  SurfaceHit h;
  const double b = 0.06;
  ASSERT_TRUE(intersect(c, ray({3.0 + b, -12.0, 2.0}, Eigen::Vector3d::UnitY()), 0.0, 1e9, h));
  EXPECT_NEAR(h.t, 10.0 - std::sqrt(0.01 - b * b), 1e-12);
  EXPECT_NEAR(h.normal.z(), 0.0, 1e-15);
  EXPECT_FALSE(intersect(c, ray({3.0, -12.0, 6.5}, Eigen::Vector3d(0.0, 1.0, 0.1)), 0.0, 1e9, h));  // over the top
  ASSERT_TRUE(intersect(c, ray({3.05, -2.0, 10.0}, -Eigen::Vector3d::UnitZ()), 0.0, 1e9, h));      // top cap
  EXPECT_NEAR(h.t, 4.0, 1e-12);
  EXPECT_NEAR(h.normal.z(), 1.0, 1e-15);
  // Slanted ray into the mantle: closed form in the xy projection.
  const Eigen::Vector3d d = Eigen::Vector3d(0.0, 1.0, 0.2).normalized();
  ASSERT_TRUE(intersect(c, ray({3.0, -7.0, 0.0}, d), 0.0, 1e9, h));
  EXPECT_NEAR(h.t * d.y(), 5.0 - 0.1, 1e-12);
  EXPECT_NEAR(distance_to_surface(c, {3.0, -1.0, 3.0}), 0.9, 1e-12);
  EXPECT_NEAR(distance_to_surface(c, {3.0, -2.0, 3.0}), 0.1, 1e-12);   // on the axis: to the mantle
  EXPECT_NEAR(distance_to_surface(c, {3.0, -1.0, 9.0}), std::hypot(0.9, 3.0), 1e-12);
}

TEST(ScenePrimitives, RectangleClosedForm) {
  Rectangle r;
  r.centre = {0.0, 0.0, 1.0};
  r.axis_u = Eigen::Vector3d(1.0, 0.0, 0.1).normalized();
  r.axis_v = Eigen::Vector3d::UnitY();
  r.half_u = 2.0;
  r.half_v = 1.0;
  const Eigen::Vector3d n = r.normal();
  SurfaceHit h;
  ASSERT_TRUE(intersect(r, ray(r.centre + 5.0 * n + 0.5 * r.axis_u, -n), 0.0, 1e9, h));
  EXPECT_NEAR(h.t, 5.0, 1e-12);
  EXPECT_NEAR(h.normal.dot(n), 1.0, 1e-12);
  ASSERT_TRUE(intersect(r, ray(r.centre - 5.0 * n, n), 0.0, 1e9, h));  // two-sided
  EXPECT_NEAR(h.normal.dot(n), -1.0, 1e-12);
  EXPECT_FALSE(intersect(r, ray(r.centre + 5.0 * n + 2.01 * r.axis_u, -n), 0.0, 1e9, h));
  EXPECT_FALSE(intersect(r, ray(r.centre + n, r.axis_u), 0.0, 1e9, h));  // parallel
  EXPECT_NEAR(distance_to_surface(r, r.centre + 0.3 * n + 3.0 * r.axis_u + 0.4 * r.axis_v), std::hypot(1.0, 0.3), 1e-12);
}

TEST(ScenePrimitives, ValidateNamesTheField) {
  Primitive p;
  p.shape = Sphere{{0, 0, 0}, -1.0};
  Scene scene;
  try {
    scene.add(p);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("radius"), std::string::npos) << e.what();
  }
  LidarOptions lidar;
  lidar.range_noise_sigma_m = -0.1;
  EXPECT_THROW(lidar.validate(), std::invalid_argument);
  try {
    lidar.validate();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("LidarOptions.range_noise_sigma_m"), std::string::npos) << e.what();
  }
  StreetOptions street;
  street.slope_along = 0.5;
  EXPECT_THROW(street.validate(), std::invalid_argument);
  TlsOptions tls;
  tls.elevation_max_rad = tls.elevation_min_rad;
  EXPECT_THROW(tls.validate(), std::invalid_argument);
}

// --- scene --------------------------------------------------------------------------------------

TEST(Scene, GridAgreesWithBruteForce) {
  const Scene scene = make_street_scene(test_street());
  ASSERT_GT(scene.size(), 100u);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int hits = 0;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Vector3d o(50.0 * u(rng), 6.0 * u(rng), 1.0 + 8.0 * (u(rng) + 1.0));
    const Ray r = ray(o, Eigen::Vector3d(u(rng), u(rng), u(rng)));
    SceneHit a, b;
    const bool ha = scene.intersect(r, 0.0, 300.0, a), hb = scene.intersect_all(r, 0.0, 300.0, b);
    ASSERT_EQ(ha, hb) << "ray " << i;
    if (!ha) continue;
    ++hits;
    EXPECT_NEAR(a.range, b.range, 1e-12) << "ray " << i;
  }
  EXPECT_GT(hits, 10000);  // rays into the sky miss
  Scene stale = scene;
  Primitive extra;
  extra.shape = Sphere{};
  stale.add(extra);
  SceneHit h;
  EXPECT_THROW(stale.intersect(ray({0, 0, 0}, {1, 0, 0}), 0.0, 1.0, h), std::logic_error);
}

TEST(Scene, StreetHasEveryClassAndIsDeterministic) {
  const Scene a = make_street_scene(test_street()), b = make_street_scene(test_street());
  ASSERT_EQ(a.size(), b.size());
  int counts[7] = {};
  for (const Primitive& p : a.primitives()) ++counts[static_cast<int>(p.surface)];
  for (auto s : {SurfaceClass::Ground, SurfaceClass::Facade, SurfaceClass::Pole, SurfaceClass::Car,
                 SurfaceClass::SphereTarget, SurfaceClass::CheckerboardTarget})
    EXPECT_GT(counts[static_cast<int>(s)], 0) << to_string(s);
  EXPECT_EQ(counts[static_cast<int>(SurfaceClass::Car)], 12);
  record("street_primitives", static_cast<double>(a.size()));
}

// --- TLS ------------------------------------------------------------------------------------------

TEST(SimulateTls, NoiseFreePointsLieOnTheSurface) {
  for (const Eigen::Vector3d& origin : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(500000.0, 5400000.0, 300.0)}) {
    const bool utm = origin.norm() > 0.0;
    const Scene scene = make_street_scene(test_street(origin));
    TlsOptions o;
    o.horizontal_step_rad = o.vertical_step_rad = 0.3 * georeg::kRadPerDeg;
    o.range_noise_sigma_m = 0.0;
    const SimulatedScan scan = simulate_tls_scan(scene, o, tls_pose(origin));
    ASSERT_GT(scan.cloud.size(), 0.9 * scan.rays * 0.6);  // everything below the horizon returns
    ASSERT_EQ(scan.truth.point_world.size(), scan.cloud.size());
    const OnSurface r = check_on_surface(scene, scan, tls_pose(origin));
    const double tol = utm ? 1e-8 : 1e-9;  // double spacing at 5.4e6 m is 9e-10 m
    EXPECT_LT(r.max_cloud_vs_truth, tol) << (utm ? "UTM" : "local");
    EXPECT_LT(r.max_truth_to_surface, tol) << (utm ? "UTM" : "local");
    // The truth primitive is the one the point is on.
    for (std::size_t i = 0; i < scan.cloud.size(); i += 97)
      EXPECT_LT(distance_to_surface(scene.primitives()[scan.truth.primitive[i]].shape, scan.truth.point_world[i]), tol);
    record(utm ? "tls_utm_max_surface_error_m" : "tls_local_max_surface_error_m", r.max_truth_to_surface);
  }
}

TEST(SimulateTls, RangeNoiseHasTheStatedSigma) {
  const Scene scene = make_street_scene(test_street());
  TlsOptions o;
  o.horizontal_step_rad = o.vertical_step_rad = 0.3 * georeg::kRadPerDeg;
  o.range_noise_sigma_m = 0.005;
  const SimulatedScan scan = simulate_tls_scan(scene, o, tls_pose());
  double sum = 0.0, sum2 = 0.0;
  const auto n = static_cast<double>(scan.cloud.size());
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    const double e = scan.cloud.points[i].norm() - scan.truth.range_m[i];
    sum += e, sum2 += e * e;
  }
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::abs(mean), 4.0 * o.range_noise_sigma_m / std::sqrt(n));
  EXPECT_NEAR(sd / o.range_noise_sigma_m, 1.0, 4.0 / std::sqrt(2.0 * n));  // 4 standard errors of a sd
  record("tls_noise_sd_over_sigma", sd / o.range_noise_sigma_m);
}

TEST(SimulateTls, SphereTargetPointsAtRadiusAndCountAsSolidAngle) {
  const StreetOptions street = test_street();
  const Scene scene = make_street_scene(street);
  TlsOptions o;
  o.horizontal_step_rad = o.vertical_step_rad = 0.05 * georeg::kRadPerDeg;
  o.elevation_min_rad = -20.0 * georeg::kRadPerDeg;
  o.elevation_max_rad = 20.0 * georeg::kRadPerDeg;
  o.range_noise_sigma_m = 0.0;
  const SimulatedScan scan = simulate_tls_scan(scene, o, tls_pose());
  const Eigen::Vector3d scanner = tls_pose().translation();
  int spheres = 0;
  for (const TargetTruth& t : scan.targets) {
    if (t.surface != SurfaceClass::SphereTarget) continue;
    ++spheres;
    double worst = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
      if (scene.primitives()[scan.truth.primitive[i]].target_id != t.id) continue;
      ++n;
      worst = std::max(worst, std::abs((scan.truth.point_world[i] - t.centre).norm() - t.radius_m));
      worst = std::max(worst, std::abs((tls_pose() * scan.cloud.points[i] - t.centre).norm() - t.radius_m));
    }
    EXPECT_EQ(n, t.points);
    EXPECT_LT(worst, 1e-9) << "sphere " << t.id;
    // Expected count: solid angle of the disc over the solid angle of one grid cell.
    const double D = (t.centre - scanner).norm();
    const double el = std::asin((t.centre - scanner).z() / D);
    const double expected = georeg::kPi * std::asin(t.radius_m / D) * std::asin(t.radius_m / D) /
                            (o.horizontal_step_rad * std::cos(el) * o.vertical_step_rad);
    EXPECT_NEAR(static_cast<double>(n) / expected, 1.0, 0.1) << "sphere " << t.id << ": " << n << " vs " << expected;
  }
  EXPECT_EQ(spheres, 3);
}

TEST(SimulateTls, CheckerboardIntensityPattern) {
  const StreetOptions street = test_street();
  const Scene scene = make_street_scene(street);
  const CheckerboardTarget& board = street.checkerboards[0];
  const Primitive prim = board.primitive();
  const Rectangle& rect = std::get<Rectangle>(prim.shape);
  TlsOptions o;
  o.horizontal_step_rad = o.vertical_step_rad = 0.05 * georeg::kRadPerDeg;
  o.elevation_min_rad = -10.0 * georeg::kRadPerDeg;
  o.elevation_max_rad = 10.0 * georeg::kRadPerDeg;
  o.range_noise_sigma_m = 0.0;
  const SimulatedScan scan = simulate_tls_scan(scene, o, tls_pose());
  std::size_t black = 0, white = 0, wrong = 0;
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    const Primitive& p = scene.primitives()[scan.truth.primitive[i]];
    if (p.surface != SurfaceClass::CheckerboardTarget) continue;
    const Eigen::Vector3d q = scan.truth.point_world[i] - rect.centre;
    const int iu = static_cast<int>(std::floor((q.dot(rect.axis_u) + rect.half_u) / (board.side_m / board.squares)));
    const int iv = static_cast<int>(std::floor((q.dot(rect.axis_v) + rect.half_v) / (board.side_m / board.squares)));
    const bool is_black = (iu + iv) % 2 == 0;
    // Invert the intensity model: reflectance = I / (scale cos(incidence) falloff).
    const Eigen::Vector3d d = (scan.truth.point_world[i] - tls_pose().translation()).normalized();
    const double model = o.intensity.evaluate(1.0, std::abs(d.dot(rect.normal())), scan.truth.range_m[i]);
    const double rho = scan.cloud.intensity[i] / model;
    const double expected = is_black ? board.black_reflectance : board.white_reflectance;
    if (std::abs(rho - expected) > 1e-5) ++wrong;
    (is_black ? black : white)++;
  }
  EXPECT_EQ(wrong, 0u);
  EXPECT_GT(black, 100u);
  EXPECT_NEAR(static_cast<double>(black) / static_cast<double>(white), 1.0, 0.15);
}

TEST(SimulateTls, DeterministicForAnyThreadCount) {
  const Scene scene = make_street_scene(test_street());
  TlsOptions o;
  o.horizontal_step_rad = o.vertical_step_rad = 0.5 * georeg::kRadPerDeg;
  const SimulatedScan a = simulate_tls_scan(scene, o, tls_pose());
  o.threads = 2;
  const SimulatedScan b = simulate_tls_scan(scene, o, tls_pose());
  ASSERT_EQ(a.cloud.size(), b.cloud.size());
  for (std::size_t i = 0; i < a.cloud.size(); ++i) ASSERT_EQ(a.cloud.points[i], b.cloud.points[i]);
  o.seed = 2;
  const SimulatedScan c = simulate_tls_scan(scene, o, tls_pose());
  EXPECT_NE(a.cloud.points[0], c.cloud.points[0]);
}

// --- LiDAR ----------------------------------------------------------------------------------------

TEST(SimulateLidar, MovingPlatformTruthOnSurfaceAndSweepStartDistortion) {
  const Scene scene = make_street_scene(test_street());
  const double speed = 10.0, t0 = 100.0;
  // Straight drive along the street at 10 m/s, scanner 1.8 m above the (sloped) ground.
  auto pose = [&](double t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const double x = -20.0 + speed * (t - t0);
    T.translation() = Eigen::Vector3d(x, 0.5, 0.02 * x + 1.8);
    return T;
  };
  for (const bool hdl64 : {false, true}) {
    LidarOptions o = hdl64 ? LidarOptions::hdl64e() : LidarOptions::hdl32e();
    o.range_noise_sigma_m = 0.0;
    const SimulatedScan scan = simulate_lidar_sweep(scene, o, pose, t0);
    ASSERT_GT(scan.cloud.size(), scan.rays / 2);
    ASSERT_TRUE(scan.cloud.has_time() && scan.cloud.has_ring() && scan.cloud.has_intensity());
    double max_deskew = 0.0, max_surface = 0.0, max_distortion = 0.0, max_distortion_formula = 0.0;
    for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
      const double dt = scan.cloud.time[i] - t0;
      ASSERT_GE(dt, 0.0);
      ASSERT_LT(dt, o.sweep_duration_s());
      max_deskew = std::max(max_deskew, (pose(scan.cloud.time[i]) * scan.cloud.points[i] - scan.truth.point_world[i]).norm());
      max_surface = std::max(max_surface, scene.distance_to_surface(scan.truth.point_world[i]).distance);
      // Naive: every point with the sweep-start pose. For pure translation the error is exactly
      // the distance driven since the sweep start.
      const double naive = (pose(t0) * scan.cloud.points[i] - scan.truth.point_world[i]).norm();
      max_distortion = std::max(max_distortion, naive);
      max_distortion_formula = std::max(max_distortion_formula,
                                        std::abs(naive - (pose(scan.cloud.time[i]).translation() - pose(t0).translation()).norm()));
    }
    EXPECT_LT(max_deskew, 1e-9);
    EXPECT_LT(max_surface, 1e-9);
    EXPECT_LT(max_distortion_formula, 1e-9);
    const double expected = speed * o.sweep_duration_s() * std::hypot(1.0, 0.02);
    EXPECT_NEAR(max_distortion, expected, 0.01 * expected);  // the last column fires ~ one sweep later
    record(hdl64 ? "hdl64_points_per_sweep" : "hdl32_points_per_sweep", static_cast<double>(scan.cloud.size()));
    record(hdl64 ? "hdl64_sweep_start_distortion_max_m" : "hdl32_sweep_start_distortion_max_m", max_distortion);
  }
}

TEST(SimulateLidar, RangeNoiseAndRingsAndRotation) {
  const Scene scene = make_street_scene(test_street());
  LidarOptions o = LidarOptions::hdl32e();
  auto pose = [](double t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(0.5 * t, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // turning
    T.translation() = Eigen::Vector3d(3.0 * t, 0.0, 1.8);
    return T;
  };
  const SimulatedScan scan = simulate_lidar_sweep(scene, o, pose, 0.0, 3);
  double sum2 = 0.0;
  for (std::size_t i = 0; i < scan.cloud.size(); ++i) {
    const double e = scan.cloud.points[i].norm() - scan.truth.range_m[i];
    sum2 += e * e;
    // The ring's elevation is the point's elevation in the scanner frame (noise is along the ray).
    const Eigen::Vector3d& p = scan.cloud.points[i];
    ASSERT_NEAR(std::asin(p.z() / p.norm()), o.beam_elevations_rad[scan.cloud.ring[i]], 1e-9);
    // De-skewed with the pose at the point's time, the noisy point is within noise of the truth.
    ASSERT_NEAR((pose(scan.cloud.time[i]) * p - scan.truth.point_world[i]).norm(), std::abs(e), 1e-9);
  }
  const double sd = std::sqrt(sum2 / static_cast<double>(scan.cloud.size()));
  EXPECT_NEAR(sd / o.range_noise_sigma_m, 1.0, 4.0 / std::sqrt(2.0 * scan.cloud.size()));
  record("hdl32_noise_sd_over_sigma", sd / o.range_noise_sigma_m);
}

TEST(SimulateLidar, RaysPerSecond) {
  const Scene scene = make_street_scene(test_street());
  LidarOptions o = LidarOptions::hdl64e();
  auto pose = [](double t) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(-30.0 + 10.0 * t, 0.0, 1.8);
    return T;
  };
  std::size_t rays = 0;
  const auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < 5; ++k) rays += simulate_lidar_sweep(scene, o, pose, 0.1 * k, k).rays;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  record("lidar_rays_per_s_1thread", static_cast<double>(rays) / s);
  TlsOptions tls;
  const auto start_tls = std::chrono::steady_clock::now();
  const SimulatedScan scan = simulate_tls_scan(scene, tls, tls_pose());
  const double s_tls = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_tls).count();
  record("tls_rays_per_s_1thread", static_cast<double>(scan.rays) / s_tls);
  EXPECT_GT(rays, 0u);
}

// --- targets simulated into a real scan ----------------------------------------------------------

namespace {

/// Index of a real point near the horizon at 8..20 m, at azimuth nearest `azimuth` (a place to
/// put a target in front of).
std::size_t point_near(const georeg::io::PointCloud& cloud, double azimuth) {
  std::size_t best = 0;
  double best_d = 1e9;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    const double r = p.norm();
    if (r < 8.0 || r > 20.0 || std::abs(p.z() / r) > 0.02) continue;
    const double d = std::abs(std::remainder(std::atan2(p.y(), p.x()) - azimuth, 2.0 * georeg::kPi));
    if (d < best_d) best_d = d, best = i;
  }
  return best;
}

}  // namespace

TEST(InsertTargets, IntoRealHdl32Scan) {
  const std::string path = georeg::test::data_path("pointclouds/hdl32_lidar_pair_koide/small_gicp/target.ply");
  const georeg::io::PointCloud real = georeg::io::read_point_cloud(path);
  ASSERT_TRUE(real.has_intensity());
  // A sphere 3 m out along a real point's ray, and a 0.5 m board 5 m out facing the scanner: both
  // occlude at least that real point.
  const std::size_t behind_sphere = point_near(real, 0.5), behind_board = point_near(real, 2.5);
  const Eigen::Vector3d us = real.points[behind_sphere].normalized(), ub = real.points[behind_board].normalized();
  SphereTarget sphere{7, 3.0 * us};
  CheckerboardTarget board;
  board.id = 8;
  board.centre = 5.0 * ub;
  board.normal = -ub;
  board.side_m = 0.5;
  TargetInsertionOptions o;  // HDL-32E pattern, 2 mm noise
  o.intensity.scale = 255.0;
  const TargetInsertionResult r = insert_targets(real, {sphere}, {board}, o);

  EXPECT_NE(std::find(r.removed.begin(), r.removed.end(), behind_sphere), r.removed.end());
  EXPECT_NE(std::find(r.removed.begin(), r.removed.end(), behind_board), r.removed.end());
  EXPECT_EQ(r.cloud.size(), real.size() - r.removed.size() + r.truth.point_world.size());
  EXPECT_EQ(r.cloud.intensity.size(), r.cloud.size());
  ASSERT_EQ(r.targets.size(), 2u);

  // Point counts: target solid angle over the pattern's pixel (0.16 deg x 1.33 deg).
  const double pixel = o.pattern.azimuth_step_rad * 1.33 * georeg::kRadPerDeg;
  const double expect_sphere = georeg::kPi * std::pow(sphere.radius_m / 3.0, 2) / pixel;
  const double expect_board = board.side_m * board.side_m / 25.0 / pixel;
  for (const TargetTruth& t : r.targets) {
    const double expected = t.id == 7 ? expect_sphere : expect_board;
    EXPECT_GT(t.points, 0.3 * expected) << "target " << t.id;
    EXPECT_LT(t.points, 3.0 * expected) << "target " << t.id;
    record("real_scan_target_" + std::to_string(t.id) + "_points", static_cast<double>(t.points));
    record("real_scan_target_" + std::to_string(t.id) + "_expected", expected);
  }
  // Geometry: sphere points at radius r (2 mm noise along the ray), board points on its plane;
  // no kept real point lies behind a target along its own ray.
  double sphere_ss = 0.0, board_ss = 0.0;
  std::size_t ns = 0, nb = 0;
  for (std::size_t k = 0; k < r.truth.point_world.size(); ++k) {
    const Eigen::Vector3d& p = r.cloud.points[r.first_target_point + k];
    if (r.target_id[k] == 7) {
      const double e = (p - sphere.centre).norm() - sphere.radius_m;
      sphere_ss += e * e, ++ns;
      EXPECT_LT(std::abs((r.truth.point_world[k] - sphere.centre).norm() - sphere.radius_m), 1e-12);
    } else {
      const double e = (p - board.centre).dot(board.normal);
      board_ss += e * e, ++nb;
    }
  }
  ASSERT_GT(ns, 0u);
  ASSERT_GT(nb, 0u);
  EXPECT_LT(std::sqrt(sphere_ss / ns), 0.004);
  EXPECT_LT(std::sqrt(board_ss / nb), 0.004);
  Scene targets;
  add_target(targets, sphere);
  add_target(targets, board);
  targets.build();
  SceneHit hit;
  for (std::size_t i = 0; i < r.first_target_point; ++i) {
    const Eigen::Vector3d& p = r.cloud.points[i];
    ASSERT_FALSE(targets.intersect(Ray{Eigen::Vector3d::Zero(), p.normalized()}, 0.0, p.norm(), hit)) << i;
  }
  record("real_scan_removed_points", static_cast<double>(r.removed.size()));
}

TEST(InsertTargets, DensePatternCheckerboardAndSphereGeometry) {
  const std::string path = georeg::test::data_path("pointclouds/hdl32_lidar_pair_koide/small_gicp/target.ply");
  const georeg::io::PointCloud real = georeg::io::read_point_cloud(path);
  // A TLS-density pattern (0.05 deg) around the horizon, scanner offset from the cloud origin.
  TlsOptions tls;
  tls.horizontal_step_rad = tls.vertical_step_rad = 0.05 * georeg::kRadPerDeg;
  tls.elevation_min_rad = -10.0 * georeg::kRadPerDeg;
  tls.elevation_max_rad = 10.0 * georeg::kRadPerDeg;
  TargetInsertionOptions o;
  o.pattern = tls.pattern();
  o.T_cloud_scanner.translation() = Eigen::Vector3d(0.1, -0.2, 0.05);
  o.range_noise_sigma_m = 0.0;
  o.occluder_footprint_rad = 0.7 * georeg::kRadPerDeg;  // the real scan's sparser spacing hides what is behind it
  const Eigen::Vector3d s = o.T_cloud_scanner.translation();
  // In front of real surfaces (8..20 m away), so the real scan does not hide them.
  const Eigen::Vector3d us = (real.points[point_near(real, 0.3)] - s).normalized();
  const Eigen::Vector3d ub = (real.points[point_near(real, 2.0)] - s).normalized();
  const SphereTarget sphere{1, s + 6.0 * us};
  CheckerboardTarget board;
  board.id = 2;
  board.centre = s + 5.0 * ub;
  board.normal = -ub;
  board.squares = 2;
  const TargetInsertionResult r = insert_targets(real, {sphere}, {board}, o);
  const Rectangle rect = std::get<Rectangle>(board.primitive().shape);
  double worst_sphere = 0.0;
  std::size_t black = 0, white = 0, wrong = 0;
  for (std::size_t k = 0; k < r.truth.point_world.size(); ++k) {
    const Eigen::Vector3d& p = r.cloud.points[r.first_target_point + k];
    const float intensity = r.cloud.intensity[r.first_target_point + k];
    if (r.target_id[k] == 1) {
      worst_sphere = std::max(worst_sphere, std::abs((p - sphere.centre).norm() - sphere.radius_m));
      continue;
    }
    const Eigen::Vector3d q = p - rect.centre;
    // 2 x 2 board: black where the u and v coordinates have the same sign (squares (0,0), (1,1)).
    const bool is_black = (q.dot(rect.axis_u) < 0.0) == (q.dot(rect.axis_v) < 0.0);
    const double cos_inc = std::abs((p - s).normalized().dot(board.normal));
    const double rho = intensity / o.intensity.evaluate(1.0, cos_inc, (p - s).norm());
    if (std::abs(rho - (is_black ? board.black_reflectance : board.white_reflectance)) > 1e-4) ++wrong;
    (is_black ? black : white)++;
  }
  EXPECT_LT(worst_sphere, 1e-9);
  EXPECT_EQ(wrong, 0u);
  EXPECT_NEAR(static_cast<double>(black) / static_cast<double>(white), 1.0, 0.1);
  ASSERT_EQ(r.targets.size(), 2u);
  // ~ pi (0.0725 / 6)^2 / ((0.05 deg)^2 cos(elevation)) = 600
  const double expected = georeg::kPi * std::pow(sphere.radius_m / 6.0, 2) /
                          (tls.horizontal_step_rad * tls.vertical_step_rad * std::sqrt(1.0 - us.z() * us.z()));
  EXPECT_NEAR(r.targets[0].points / expected, 1.0, 0.1) << r.targets[0].points << " vs " << expected;
  EXPECT_NEAR((r.targets[0].centre - sphere.centre).norm(), 0.0, 1e-12);
  record("dense_sphere_points", static_cast<double>(r.targets[0].points));
  record("dense_board_points", static_cast<double>(r.targets[1].points));
}
