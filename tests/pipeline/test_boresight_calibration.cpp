// Boresight and lever-arm calibration (pipeline/georeferencing/boresight_calibration.hpp) on simulated passes
// whose truth is exact: an HDL-32E on a car driving the street (pipeline/simulation/simulate_scene.hpp) twice,
// east in the north lane and west in the south lane, with an exact trajectory; the calibration used
// to georeference is off by 0.3 deg in each of roll, pitch and yaw and by 5 cm in the lever arm.
// Checked: the cost functor's Jacobian against central differences of plain georeferencing (at UTM
// scale); recovery to 0.01 deg / 5 mm with sigmas and correlations, also at UTM
// coordinates; lever arm z flagged
// unobservable from level passes (and held, not fitted); a single pass and a purely planar scene
// flagged degenerate.

#include "pipeline/georeferencing/boresight_calibration.hpp"
#include "core/constants.hpp"
#include "pipeline/georeferencing/georeference.hpp"
#include "pipeline/simulation/simulate_scanner.hpp"
#include "pipeline/simulation/simulate_scene.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>

using namespace georeg;
using namespace georeg::pipeline;
using namespace georeg::simulation;

namespace {

constexpr double kT0 = 1000.0, kSpeed = 10.0, kPassS = 4.0, kSweepEvery = 0.4;

void record(const std::string& key, double value) {
  std::ostringstream text;
  text << std::setprecision(5) << value;
  ::testing::Test::RecordProperty(key, text.str());
}

ScannerCalibration true_calibration() {
  ScannerCalibration c;
  c.lever_arm_m = Eigen::Vector3d(0.80, 0.00, 1.60);
  c.boresight_rpy_rad = Eigen::Vector3d(0.5, -1.0, 90.0) * kRadPerDeg;  // a mount turned to the left
  return c;
}

/// The calibration georeferencing starts from: 0.3 deg off in every angle, 5 cm off in the lever arm
/// (horizontal by default; `lever_z_error_m` adds a vertical error).
ScannerCalibration initial_calibration(double lever_z_error_m = 0.0) {
  ScannerCalibration c = true_calibration();
  c.boresight_rpy_rad += Eigen::Vector3d(0.3, -0.3, 0.3) * kRadPerDeg;
  c.lever_arm_m += Eigen::Vector3d(0.03, -0.04, lever_z_error_m);
  return c;
}

/// A pass at 10 m/s along x (direction +1 or -1) in the lane at y = lane_y, body 0.4 m above the
/// road, with small roll / pitch / heading oscillations (a real car is never still), poses at 100 Hz.
trajectory::PoseTrajectory pass_trajectory(int direction, double lane_y, const Eigen::Vector3d& origin) {
  trajectory::PoseTrajectory traj;
  traj.name = direction > 0 ? "eastbound" : "westbound";
  for (int k = -10; k <= static_cast<int>(kPassS * 100) + 20; ++k) {
    const double tau = 0.01 * k;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    const double heading = (direction > 0 ? 0.0 : kPi) + 0.5 * kRadPerDeg * std::sin(1.1 * tau);
    T.linear() = (Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(0.3 * kRadPerDeg * std::sin(2 * kPi * 0.7 * tau), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(0.4 * kRadPerDeg * std::sin(2 * kPi * 0.5 * tau), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    T.translation() = origin + Eigen::Vector3d(direction * (kSpeed * tau - 20.0), lane_y, 0.4);
    traj.t_s.push_back(kT0 + tau);
    traj.T_world_body.push_back(T);
  }
  return traj;
}

/// Simulates a pass with the true calibration: the simulator casts from the georeferencer's own
/// exact pose, so the only error left in the georeferenced points is the calibration's (and noise).
CalibrationPass simulate_pass(const Scene& scene, int direction, double lane_y, const Eigen::Vector3d& origin,
                              std::uint64_t seed) {
  CalibrationPass pass;
  pass.trajectory = pass_trajectory(direction, lane_y, origin);
  pass.name = pass.trajectory.name;
  const Georeferencer truth(pass.trajectory, true_calibration().T_body_scanner());
  LidarOptions lidar = LidarOptions::hdl32e();
  lidar.range_noise_sigma_m = 0.02;  // the HDL-32E's "< 2 cm"
  lidar.threads = 2;
  lidar.seed = seed;
  const auto pose = [&truth](double t) { return truth.T_world_body(t) * truth.T_body_scanner(); };
  const int sweeps = static_cast<int>(kPassS / kSweepEvery);
  for (int k = 0; k < sweeps; ++k)
    pass.frames.push_back(simulate_lidar_sweep(scene, lidar, pose, kT0 + kSweepEvery * k, k).cloud);
  return pass;
}

const Scene& street() {
  static const Scene scene = make_street_scene(StreetOptions{});
  return scene;
}

const std::vector<CalibrationPass>& two_passes() {
  static const std::vector<CalibrationPass> passes = {
      simulate_pass(street(), +1, 1.5, Eigen::Vector3d::Zero(), 11),
      simulate_pass(street(), -1, -1.5, Eigen::Vector3d::Zero(), 12)};
  return passes;
}

void expect_recovered(const BoresightCalibrationResult& r, const std::string& tag, bool lever_z) {
  const CalibrationVector err = r.theta - to_vector(true_calibration());
  const auto& names = calibration_parameter_names();
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(std::abs(err[k]), 0.01 * kRadPerDeg) << names[k];
    record(tag + "_" + names[k] + "_error_deg", err[k] / kRadPerDeg);
    record(tag + "_" + names[k] + "_sigma_deg", r.sigma[k] / kRadPerDeg);
  }
  for (int k = 3; k < (lever_z ? 6 : 5); ++k) {
    EXPECT_LE(std::abs(err[k]), 0.005) << names[k];
    record(tag + "_" + names[k] + "_error_m", err[k]);
    record(tag + "_" + names[k] + "_sigma_m", r.sigma[k]);
  }
  // Formal sigmas (sigma0-scaled) are optimistic (header note), so they are checked for being
  // computed and well below the tolerance; the true error / sigma ratio is recorded.
  for (int k = 0; k < 5; ++k)
    if (r.estimated[k]) {
      EXPECT_GT(r.sigma[k], 0.0) << names[k];
      EXPECT_LT(r.sigma[k], (k < 3 ? 0.01 * kRadPerDeg : 0.005) / 3.0) << names[k];
      record(tag + "_" + names[k] + "_error_over_sigma", std::abs(err[k]) / r.sigma[k]);
    }
  double max_corr = 0.0;
  for (int a = 0; a < 6; ++a)
    for (int b = a + 1; b < 6; ++b) max_corr = std::max(max_corr, std::abs(r.correlation(a, b)));
  record(tag + "_max_abs_correlation", max_corr);
  record(tag + "_sigma0_m", r.sigma0_m);
  record(tag + "_initial_rmse_m", r.initial_rmse_m);
  record(tag + "_final_rmse_m", r.final_rmse_m);
  record(tag + "_correspondences", static_cast<double>(r.correspondences));
  record(tag + "_observations", static_cast<double>(r.observations));
  record(tag + "_iterations", r.iterations);
  record(tag + "_seconds", r.seconds);
}

}  // namespace

TEST(BoresightCalibration, JacobianMatchesNumericalDifferences) {
  // Two observations at UTM-scale positions with arbitrary attitudes; the residual is recomputed
  // with plain double georeferencing (ScannerCalibration::T_body_scanner, independent of the
  // functor's own rotation formula) at theta +- h.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const auto random_obs = [&] {
    pipeline::detail::CalibrationObservation o;
    o.p_scanner = Eigen::Vector3d(20 * u(rng), 20 * u(rng), 5 * u(rng));
    o.R_world_body = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    o.t_world_body = Eigen::Vector3d(500000.0, 5400000.0, 300.0) + Eigen::Vector3d(u(rng), u(rng), u(rng));
    return o;
  };
  const auto plain = [](const pipeline::detail::CalibrationObservation& i, const pipeline::detail::CalibrationObservation& j,
                        const Eigen::Vector3d& n, const CalibrationVector& theta) {
    const Eigen::Isometry3d T = from_vector(theta).T_body_scanner();
    // Differences of world points taken relative to t_i keep the numerical derivative clean.
    const Eigen::Vector3d pi = i.R_world_body * (T * i.p_scanner);
    const Eigen::Vector3d pj = j.R_world_body * (T * j.p_scanner) + (j.t_world_body - i.t_world_body);
    return n.dot(pi - pj);
  };
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const pipeline::detail::CalibrationObservation i = random_obs(), j = random_obs();
    const Eigen::Vector3d n = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    CalibrationVector theta;
    theta << 0.3 * u(rng), 0.3 * u(rng), kPi * u(rng), u(rng), u(rng), 2 * u(rng);
    Eigen::Matrix<double, 1, 6> J;
    const double r = pipeline::detail::pair_residual(i, j, n, theta, &J);
    EXPECT_NEAR(r, plain(i, j, n, theta), 1e-9);
    for (int k = 0; k < 6; ++k) {
      const double h = 1e-6;
      CalibrationVector tp = theta, tm = theta;
      tp[k] += h;
      tm[k] -= h;
      const double numeric = (plain(i, j, n, tp) - plain(i, j, n, tm)) / (2 * h);
      worst = std::max(worst, std::abs(numeric - J(0, k)) / std::max(1.0, std::abs(J(0, k))));
    }
  }
  EXPECT_LT(worst, 1e-6);
  record("jacobian_max_relative_error", worst);
}

TEST(BoresightCalibration, TwoOppositePassesRecoverBoresightAndLeverArm) {
  // The case: 0.3 deg and 5 cm off. The lever arm's z is not observable from two level
  // passes (header comment), so it is not requested here; the next test asks for it.
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<CalibrationPass>& passes = two_passes();
  const double sim_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  BoresightCalibrationOptions o;
  o.estimate = {true, true, true, true, true, false};
  o.threads = 2;
  const BoresightCalibrationResult r = calibrate_boresight(passes, initial_calibration(), o);
  EXPECT_TRUE(r.converged) << r.termination;
  EXPECT_FALSE(r.degenerate) << r.termination;
  EXPECT_TRUE(r.valid) << r.termination;
  expect_recovered(r, "two_passes", false);
  EXPECT_LT(r.final_rmse_m, r.initial_rmse_m);
  EXPECT_EQ(r.sigma[5], 0.0);  // held
  EXPECT_DOUBLE_EQ(r.theta[5], initial_calibration().lever_arm_m.z());
  EXPECT_NEAR(r.calibration.boresight_sigma_rad.x(), r.sigma[0], 1e-15);
  record("simulation_seconds", sim_s);
}

TEST(BoresightCalibration, AtUtmScale) {
  // The same drive with the street at E 500 000, N 5 400 000 (docs/design.md: test at UTM scale): the
  // residuals take world translations only as double differences, so nothing is lost.
  const Eigen::Vector3d utm(500000.0, 5400000.0, 300.0);
  StreetOptions so;
  so.origin = utm;
  const Scene scene = make_street_scene(so);
  const std::vector<CalibrationPass> passes = {simulate_pass(scene, +1, 1.5, utm, 11),
                                               simulate_pass(scene, -1, -1.5, utm, 12)};
  BoresightCalibrationOptions o;
  o.estimate = {true, true, true, true, true, false};
  o.threads = 2;
  const BoresightCalibrationResult r = calibrate_boresight(passes, initial_calibration(), o);
  EXPECT_TRUE(r.valid) << r.termination;
  expect_recovered(r, "utm", false);
}

TEST(BoresightCalibration, LeverArmHeightIsFlaggedNotFitted) {
  // All six requested, with a 5 cm vertical lever-arm error as well: z moves both level passes
  // alike, so it is flagged unobservable and held at its initial value; the rest is still recovered.
  BoresightCalibrationOptions o;
  o.threads = 2;
  const BoresightCalibrationResult r = calibrate_boresight(two_passes(), initial_calibration(0.05), o);
  EXPECT_TRUE(r.degenerate);
  EXPECT_FALSE(r.valid);
  ASSERT_EQ(r.unobservable.size(), 1u) << r.termination;
  EXPECT_EQ(r.unobservable[0], "lever_arm_z");
  EXPECT_FALSE(r.observable[5]);
  EXPECT_FALSE(r.estimated[5]);
  EXPECT_DOUBLE_EQ(r.theta[5], initial_calibration(0.05).lever_arm_m.z());
  EXPECT_NE(r.termination.find("lever_arm_z"), std::string::npos);
  expect_recovered(r, "all_six", false);
}

TEST(BoresightCalibration, SinglePassIsDegenerate) {
  const std::vector<CalibrationPass> one = {two_passes()[0]};
  const BoresightCalibrationResult r = calibrate_boresight(one, initial_calibration());
  EXPECT_TRUE(r.degenerate);
  EXPECT_FALSE(r.valid);
  EXPECT_EQ(r.unobservable.size(), 6u);
  EXPECT_EQ(r.theta, to_vector(initial_calibration()));
  EXPECT_NE(r.termination.find("pass"), std::string::npos);
}

TEST(BoresightCalibration, PlanarSceneIsDegenerate) {
  // Ground only: a plane constrains only its normal's tilt, so yaw and every horizontal lever-arm
  // component (and z, as always) are flagged.
  Scene ground;
  Primitive plane;
  plane.shape = Rectangle{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 80.0, 40.0};
  plane.surface = SurfaceClass::Ground;
  plane.reflectance = 0.15;
  ground.add(plane);
  ground.build();
  std::vector<CalibrationPass> passes = {simulate_pass(ground, +1, 1.5, Eigen::Vector3d::Zero(), 21),
                                         simulate_pass(ground, -1, -1.5, Eigen::Vector3d::Zero(), 22)};
  for (CalibrationPass& p : passes) p.frames.resize(4);  // a plane needs few sweeps to be a plane
  BoresightCalibrationOptions o;
  o.threads = 2;
  const BoresightCalibrationResult r = calibrate_boresight(passes, initial_calibration(), o);
  EXPECT_TRUE(r.degenerate) << r.termination;
  EXPECT_FALSE(r.valid);
  const auto flagged = [&r](const std::string& n) {
    return std::find(r.unobservable.begin(), r.unobservable.end(), n) != r.unobservable.end();
  };
  EXPECT_TRUE(flagged("boresight_yaw")) << r.termination;
  EXPECT_TRUE(flagged("lever_arm_x")) << r.termination;
  EXPECT_TRUE(flagged("lever_arm_y")) << r.termination;
  EXPECT_TRUE(flagged("lever_arm_z")) << r.termination;
  record("planar_unobservable", static_cast<double>(r.unobservable.size()));
}

TEST(BoresightCalibration, BadOptionsNameTheField) {
  BoresightCalibrationOptions o;
  o.final_gate_m = 2.0;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("BoresightCalibrationOptions.final_gate_m"), std::string::npos);
  }
}
