// The 3-D INS filter on simulated drives (pipeline/simulation/simulate.hpp) where the truth is exact: its
// covariance tells the truth (NEES), calibration states land within 3 sigma of the simulated
// values, and on clean data the global test rejects about alpha of the updates.

#include "support/data.hpp"
#include "core/distributions.hpp"
#include "trajectory/ins/ins_filter.hpp"
#include "pipeline/simulation/ins_simulation.hpp"
#include "trajectory/ins/ins_smoother.hpp"
#include "pipeline/simulation/simulate.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

using namespace georeg::trajectory;
using namespace georeg::simulation;
namespace ins = georeg::trajectory::ins;

namespace {

struct Case {
  ImuGrade grade;
  const char* name;
};

SimulationOptions drive_options(const ImuGrade& grade, std::uint64_t seed, PathShape shape) {
  SimulationOptions o;
  o.seed = seed;
  o.path.shape = shape;
  o.path.duration_s = 600.0;
  o.path.seed = seed;
  o.imu.grade = grade;
  // The filter carries biases, not IMU scale factors or misalignments: simulate what it models.
  o.imu.grade.gyro.scale_sigma = o.imu.grade.accel.scale_sigma = 0.0;
  o.imu.grade.gyro.misalignment_sigma = o.imu.grade.accel.misalignment_sigma = 0.0;
  return o;
}

struct Consistency {
  double mean_nees = 0.0;   ///< time-averaged NEES of position, velocity, attitude (9 dof)
  double gyro_bias_z_error_sigmas = 0.0, odometer_scale_error_sigmas = 0.0;
  std::size_t gnss_updates = 0, gnss_rejected = 0;
};

Consistency check_run(const SimulatedDrive& d, bool smooth) {
  const InsOptions o = ins_options_for(d);
  InsSolution s = run_ins_filter(ins_inputs(d), o, TangentFrame(d.options.path.origin));
  EXPECT_TRUE(s.static_alignment) << "the simulated drives start standing: static levelling expected";
  if (smooth) smooth_ins(s, o);
  const ReferencePath path(d.options.path);
  Consistency c;
  std::size_t n = 0;
  for (const InsEpoch& e : s.epochs) {
    const double t = e.nominal.nav.t_s;
    if (t < s.alignment_time_s + 60.0) continue;  // after convergence
    const PathState truth = path.state_at(t);
    Eigen::Matrix<double, 9, 1> err;
    err.segment<3>(0) = truth.p_t - e.nominal.nav.p_t;
    err.segment<3>(3) = truth.v_t - e.nominal.nav.v_t;
    const Eigen::AngleAxisd phi(truth.q_t_body * e.nominal.nav.q_t_body.inverse());  // C = (I + [phi x]) C^
    err.segment<3>(6) = phi.angle() * phi.axis();
    const Eigen::Matrix<double, 9, 9> P = e.P.topLeftCorner<9, 9>();
    c.mean_nees += err.dot(P.ldlt().solve(err));
    ++n;
  }
  c.mean_nees /= static_cast<double>(n);
  const InsEpoch& last = s.epochs.back();
  const double true_bias_z = d.imu.gyro_errors.bias.values.back().z();
  c.gyro_bias_z_error_sigmas =
      std::abs(last.nominal.gyro_bias.z() - true_bias_z) / std::sqrt(last.P(ins::kGyroBias + 2, ins::kGyroBias + 2));
  const double true_k = 1.0 / (1.0 + d.odometer.scale_error) - 1.0;  // true = (1 + k) measured
  c.odometer_scale_error_sigmas =
      std::abs(last.nominal.odometer_scale_error - true_k) / std::sqrt(last.P(ins::kOdoScale, ins::kOdoScale));
  for (const auto& u : s.updates)
    if (u.sensor == InsUpdateRecord::Sensor::GnssPosition) {
      ++c.gnss_updates;
      c.gnss_rejected += !u.test.global_passed;
    }
  return c;
}

}  // namespace

class InsSimulated : public ::testing::TestWithParam<Case> {};

TEST_P(InsSimulated, CovarianceTellsTheTruthAndTestsRejectAboutAlpha) {
  const Case& k = GetParam();
  constexpr int kRuns = 4;
  double nees = 0.0;
  std::size_t updates = 0, rejected = 0;
  for (int run = 0; run < kRuns; ++run) {
    const SimulatedDrive d = simulate_drive(drive_options(k.grade, 100 + run, run % 2 ? PathShape::UrbanGrid : PathShape::Circle));
    const Consistency c = check_run(d, false);
    nees += c.mean_nees / kRuns;
    updates += c.gnss_updates;
    rejected += c.gnss_rejected;
    EXPECT_LE(c.gyro_bias_z_error_sigmas, 3.0) << k.name << " run " << run;
    EXPECT_LE(c.odometer_scale_error_sigmas, 3.0) << k.name << " run " << run;
    std::printf("%s run %d: mean NEES %.2f, gyro bias z %.2f sigma, odometer scale %.2f sigma, GNSS rejected %zu / %zu\n",
                k.name, run, c.mean_nees, c.gyro_bias_z_error_sigmas, c.odometer_scale_error_sigmas, c.gnss_rejected,
                c.gnss_updates);
  }
  // Average NEES of 9 states over kRuns runs: within the two-sided 95 % band of chi^2(9 kRuns) / kRuns.
  const double lo = georeg::chi_square_quantile(0.025, 9.0 * kRuns) / kRuns, hi = georeg::chi_square_quantile(0.975, 9.0 * kRuns) / kRuns;
  RecordProperty("mean_nees", std::to_string(nees));
  RecordProperty("nees_band", std::to_string(lo) + " .. " + std::to_string(hi));
  std::printf("%s: mean NEES %.2f, 95 %% band %.2f .. %.2f\n", k.name, nees, lo, hi);
  EXPECT_GE(nees, lo);
  EXPECT_LE(nees, hi);
  // Global test at alpha = 0.01 on clean fixes: the rejection count within the binomial 99 % band.
  const double alpha = InsOptions{}.tests.alpha_global, mean = alpha * updates;
  const double half = 2.576 * std::sqrt(updates * alpha * (1.0 - alpha));
  RecordProperty("gnss_global_test_rejection_rate", std::to_string(static_cast<double>(rejected) / updates));
  EXPECT_LE(static_cast<double>(rejected), mean + half + 1.0);
  EXPECT_GE(static_cast<double>(rejected), std::max(0.0, mean - half - 1.0));
}

INSTANTIATE_TEST_SUITE_P(Grades, InsSimulated,
                         ::testing::Values(Case{ImuGrade::tactical(), "tactical"}, Case{ImuGrade::consumer(), "consumer"}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(InsStreams, GapsAndTimeGoingBackwardsAreReportedAndHandled) {
  SimulationOptions sim = drive_options(ImuGrade::consumer(), 7, PathShape::UrbanGrid);
  sim.path.duration_s = 180.0;
  const SimulatedDrive d = simulate_drive(sim);
  InsInputs in = ins_inputs(d);
  const std::size_t n_imu = in.imu.size();
  std::swap(in.imu[20000], in.imu[20001]);                               // one step back in time
  in.imu.erase(in.imu.begin() + 25000, in.imu.begin() + 25100);          // a 0.5 s gap
  in.gnss.insert(in.gnss.begin() + 60, in.gnss[50]);                     // a stale fix out of order
  in.odometer.insert(in.odometer.begin() + 900, in.odometer[800]);       // a stale speed
  in.imu[30000].t_s = std::numeric_limits<double>::quiet_NaN();          // a broken time stamp
  const InsOptions o = ins_options_for(d);
  InsSolution s = run_ins_filter(in, o, TangentFrame(d.options.path.origin));
  EXPECT_EQ(s.imu_samples_dropped, 2u);  // the sample after the swap, and the NaN time
  EXPECT_EQ(s.imu_gaps, 1u);
  EXPECT_EQ(s.gnss_dropped, 1u);
  EXPECT_EQ(s.odometer_dropped, 1u);
  EXPECT_LT(s.imu_samples_used, n_imu);
  // Still a sound solution: the last epoch within 3 sigma of the truth horizontally.
  const InsEpoch& last = s.epochs.back();
  const PathState truth = ReferencePath(d.options.path).state_at(last.nominal.nav.t_s);
  const Eigen::Vector2d e = (truth.p_t - last.nominal.nav.p_t).head<2>();
  EXPECT_LT(e.norm(), 3.0 * std::sqrt(last.P(0, 0) + last.P(1, 1))) << e.transpose();
}
