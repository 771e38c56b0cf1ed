// Variance-component estimation (trajectory/estimation/variance_components.hpp): a filter told the wrong
// noise of a sensor finds the right factor, on a linear model where the answer is exact in
// expectation and on simulated drives through the INS filter, and adaptation restores the tests.

#include "support/expect_error.hpp"
#include "core/distributions.hpp"
#include "trajectory/ins/ins_filter.hpp"
#include "pipeline/simulation/ins_simulation.hpp"
#include "trajectory/estimation/kalman_update.hpp"
#include "pipeline/simulation/simulate.hpp"
#include "trajectory/estimation/variance_components.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace georeg::trajectory;
using namespace georeg::simulation;

namespace {

/// A random walk x observed directly with noise sigma_true while the filter is told sigma_stated,
/// one update per second for 4000 s in 200 s windows; global-test rejections after 1000 s counted.
std::vector<VarianceComponentWindow> random_walk_run(double sigma_true, double sigma_stated, bool adapt,
                                                     std::size_t& rejected_late, std::size_t& late) {
  std::mt19937 rng(17);
  std::normal_distribution<double> n01;
  const double q = 0.5;  // process noise variance per step
  VarianceComponentOptions vo;
  vo.enabled = true;
  vo.window_s = 200.0;
  vo.adapt = adapt;
  VarianceComponentEstimator vce(vo);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  Eigen::MatrixXd P = Eigen::MatrixXd::Constant(1, 1, 10.0), H = Eigen::MatrixXd::Ones(1, 1);
  double truth = 0.0;
  rejected_late = late = 0;
  for (int t = 0; t < 4000; ++t) {
    truth += std::sqrt(q) * n01(rng);
    P(0, 0) += q;
    const double z = truth + sigma_true * n01(rng);
    const Eigen::MatrixXd R = Eigen::MatrixXd::Constant(1, 1, sigma_stated * sigma_stated * vce.factor(ObservationGroup::GnssPosition));
    Eigen::VectorXd d(1);
    d(0) = z - x(0);
    TestLevels levels;
    levels.snooping = false;
    const UpdateTest test = tested_update(x, P, d, H, R, levels);
    vce.add(t, {ObservationGroup::GnssPosition}, test);
    if (t >= 1000) {
      ++late;
      rejected_late += !test.global_passed;
    }
  }
  vce.finish(4000.0);
  return vce.windows();
}

}  // namespace

// One pass with a wrong R is biased towards 1 (the gain, and so the redundancy numbers, use the
// wrong R); it is unbiased at the fixed point, which adaptation reaches window by window (the
// filter form of Helmert's iterated VCE) when R is understated. An overstated R is shrunk only
// while the innovations stay white.
TEST(VarianceComponents, RandomWalkFindsTheTrueNoiseFactor) {
  for (const double ratio : {1.0, 2.0, 0.5}) {  // sigma_true / sigma_stated
    std::size_t rejected, late;
    const auto windows = random_walk_run(ratio, 1.0, false, rejected, late);
    ASSERT_EQ(windows.size(), 20u);
    const PooledVarianceComponent p = pool_variance_components(windows, ObservationGroup::GnssPosition);
    const auto adapted = random_walk_run(ratio, 1.0, true, rejected, late);
    const double converged = adapted.back().factor_in_use * adapted.back().variance_factor;
    std::printf("sigma ratio %.1f: one pass %.3f +- %.3f, adapted %.3f (true %.2f)\n", ratio, p.variance_factor,
                p.variance_factor_sd, converged, ratio * ratio);
    std::size_t passed = 0;
    for (const auto& w : windows) passed += w.passed;
    if (ratio == 1.0) {
      EXPECT_NEAR(p.variance_factor, 1.0, 3.0 * p.variance_factor_sd);
      EXPECT_GE(passed, 18u);  // two-sided test at alpha = 0.01 on 20 windows
    } else {
      EXPECT_GT((p.variance_factor - 1.0) * (ratio - 1.0), 0.0);  // the right side of 1 ...
      EXPECT_GT(std::abs(std::log(p.variance_factor)), 0.4);      // ... and clearly so
      EXPECT_LE(passed, 2u);
    }
    if (ratio >= 1.0) {
      EXPECT_NEAR(converged, ratio * ratio, 0.1 * ratio * ratio);
    } else {
      // Shrinking R stops once the overstated R colours the innovations: part of the way, never
      // past the truth.
      EXPECT_LT(converged, 0.9 * p.variance_factor);
      EXPECT_GT(converged, 0.9 * ratio * ratio);
    }
  }
}

TEST(VarianceComponents, AdaptationRestoresTheGlobalTestRate) {
  std::size_t rejected_fixed, rejected_adapted, late;
  random_walk_run(2.0, 1.0, false, rejected_fixed, late);
  random_walk_run(2.0, 1.0, true, rejected_adapted, late);
  const double alpha = TestLevels{}.alpha_global;
  const double half = 2.576 * std::sqrt(late * alpha * (1.0 - alpha));
  std::printf("global test rejections after 1000 s: %zu fixed, %zu adapted (of %zu; alpha %.2f)\n", rejected_fixed,
              rejected_adapted, late, alpha);
  EXPECT_GT(static_cast<double>(rejected_fixed), 10.0 * alpha * late);
  EXPECT_LE(static_cast<double>(rejected_adapted), alpha * late + half + 1.0);
}

TEST(VarianceComponents, OptionsAreChecked) {
  VarianceComponentOptions o;
  o.window_s = 0.0;
  EXPECT_NE(georeg::test::invalid_argument_message([&] { o.validate(); }).find("window_s"), std::string::npos);
  EXPECT_THROW(VarianceComponentEstimator{o}, std::invalid_argument);
  InsOptions ins;
  ins.variance_components.alpha = 1.5;
  EXPECT_THROW(ins.validate(), std::invalid_argument);
}

// The INS filter on a simulated 10 min drive: told the true GNSS noise, VCE finds a factor near 1;
// told half the true sigma, the one-pass factor says "too small" and adaptation converges near 4,
// after which the global test rejects about alpha of the fixes again.
TEST(VarianceComponents, SimulatedDriveWithUnderstatedGnssNoise) {
  SimulationOptions so;
  so.seed = 31;
  so.path.shape = PathShape::UrbanGrid;
  so.path.duration_s = 600.0;
  so.path.seed = 31;
  so.imu.grade = ImuGrade::consumer();
  so.imu.grade.gyro.scale_sigma = so.imu.grade.accel.scale_sigma = 0.0;
  so.imu.grade.gyro.misalignment_sigma = so.imu.grade.accel.misalignment_sigma = 0.0;
  const SimulatedDrive d = simulate_drive(so);
  InsOptions o = ins_options_for(d);
  o.variance_components.enabled = true;
  o.variance_components.window_s = 60.0;
  struct Run {
    PooledVarianceComponent gnss, odometer;
    double final_factor = 1.0;
    std::size_t late = 0, rejected = 0;  // GNSS updates in the last 5 minutes
  };
  const auto run = [&](double stated, bool adapt) {
    InsInputs in = ins_inputs(d);
    for (auto& f : in.gnss) f.sigma_m *= stated;
    o.variance_components.adapt = adapt;
    const InsSolution s = run_ins_filter(in, o, TangentFrame(d.options.path.origin));
    Run r;
    r.gnss = pool_variance_components(s.variance_components, ObservationGroup::GnssPosition);
    r.odometer = pool_variance_components(s.variance_components, ObservationGroup::OdometerSpeed);
    for (const auto& w : s.variance_components)
      if (w.group == ObservationGroup::GnssPosition) r.final_factor = w.factor_in_use * w.variance_factor;
    for (const auto& u : s.updates)
      if (u.sensor == InsUpdateRecord::Sensor::GnssPosition && u.t_s > s.epochs.back().nominal.nav.t_s - 300.0) {
        ++r.late;
        r.rejected += !u.test.global_passed;
      }
    return r;
  };
  const Run right = run(1.0, false), fixed = run(0.5, false), adapted = run(0.5, true);
  std::printf("GNSS variance factor: right sigma %.3f +- %.3f; half sigma: one pass %.3f, adapted %.3f (true 4); "
              "odometer %.3f +- %.3f\n", right.gnss.variance_factor, right.gnss.variance_factor_sd,
              fixed.gnss.variance_factor, adapted.final_factor, right.odometer.variance_factor,
              right.odometer.variance_factor_sd);
  std::printf("GNSS global test rejections, last 5 min: half sigma %zu, adapted %zu of %zu\n", fixed.rejected,
              adapted.rejected, adapted.late);
  RecordProperty("gnss_factor_right_sigma", std::to_string(right.gnss.variance_factor));
  RecordProperty("gnss_factor_half_sigma_adapted", std::to_string(adapted.final_factor));
  EXPECT_NEAR(right.gnss.variance_factor, 1.0, 0.15);
  EXPECT_GT(fixed.gnss.variance_factor, 1.8);
  EXPECT_NEAR(adapted.final_factor, 4.0, 0.8);
  const double alpha = o.tests.alpha_global;
  EXPECT_GT(static_cast<double>(fixed.rejected), 5.0 * alpha * fixed.late);
  EXPECT_LE(static_cast<double>(adapted.rejected),
            alpha * adapted.late + 2.576 * std::sqrt(adapted.late * alpha * (1.0 - alpha)) + 1.0);
}
