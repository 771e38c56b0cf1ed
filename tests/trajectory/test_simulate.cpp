// Sensor simulator (pipeline/simulation/simulate.hpp): the error-free IMU integrates back to the path with
// the mechanisation of trajectory/geodesy/earth_model.hpp; noise, bias walk, scale and quantisation have
// the stated statistics; GNSS outages, outliers, latency and lever arms are where the truth says;
// runs are reproducible from the seed; the files read back through the example column maps.

#include "support/scratch_dir.hpp"
#include "core/constants.hpp"
#include "io/sensor_csv.hpp"
#include "support/data.hpp"
#include "pipeline/simulation/simulate.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

using namespace georeg::trajectory;
using namespace georeg::simulation;

namespace georeg::trajectory {
// Test names and messages show the shape ("circle"), not its bytes.
void PrintTo(PathShape shape, std::ostream* os) { *os << to_string(shape); }
}  // namespace georeg::trajectory

namespace {


void record(const std::string& key, double value) {
  std::ostringstream text;
  text << std::setprecision(4) << value;
  ::testing::Test::RecordProperty(key, text.str());
}

// --- A reference strapdown, written here only to check the simulator (Groves 2013 sec. 5.3 in t):
//   q_dot = 1/2 (q * omega_ib^b - omega_ie^t * q),  v_dot = C_tb f - 2 omega_ie x v + g(r),  r_dot = v.
struct Nav {
  Eigen::Vector4d q;  // w, x, y, z
  Eigen::Vector3d v, r;
};

Eigen::Quaterniond quat(const Eigen::Vector4d& c) { return Eigen::Quaterniond(c(0), c(1), c(2), c(3)); }
Eigen::Vector4d coeffs(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

Nav rate(const TangentFrame& frame, const Nav& x, const Eigen::Vector3d& omega_ib, const Eigen::Vector3d& f) {
  const Eigen::Quaterniond q = quat(x.q);
  const Eigen::Quaterniond wb(0.0, omega_ib.x(), omega_ib.y(), omega_ib.z());
  const Eigen::Vector3d& ie = frame.omega_ie();
  const Eigen::Quaterniond wt(0.0, ie.x(), ie.y(), ie.z());
  Nav d;
  d.q = 0.5 * (coeffs(q * wb) - coeffs(wt * q));
  d.v = q.normalized() * f - 2.0 * ie.cross(x.v) + frame.gravity(x.r);  // RK4 stages leave |q| != 1
  d.r = x.v;
  return d;
}

Nav step(const Nav& x, const Nav& d, double h) { return {x.q + h * d.q, x.v + h * d.v, x.r + h * d.r}; }

/// Classical RK4 over steps of two IMU intervals, the middle sample as the half-step rate: 4th order
/// from the 200 Hz samples alone. Returns the largest position error against the truth.
struct StrapdownResult {
  double max_position_error_m = 0.0, final_position_error_m = 0.0, final_attitude_error_rad = 0.0;
};

StrapdownResult integrate(const SimulatedDrive& d) {
  const TangentFrame frame(d.options.path.origin);
  const auto& w = d.imu.gyro_radps;
  const auto& f = d.imu.accel_mps2;
  Nav x{coeffs(d.truth.q_t_body.values[0]), d.truth.velocity_t.values[0], d.truth.position_t.values[0]};
  StrapdownResult out;
  std::size_t k = 0;
  for (; k + 2 < w.size(); k += 2) {
    const double h = w.t_s[k + 2] - w.t_s[k];
    const Nav k1 = rate(frame, x, w.values[k], f.values[k]);
    const Nav k2 = rate(frame, step(x, k1, h / 2), w.values[k + 1], f.values[k + 1]);
    const Nav k3 = rate(frame, step(x, k2, h / 2), w.values[k + 1], f.values[k + 1]);
    const Nav k4 = rate(frame, step(x, k3, h), w.values[k + 2], f.values[k + 2]);
    x.q += h / 6.0 * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q);
    x.v += h / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v);
    x.r += h / 6.0 * (k1.r + 2.0 * k2.r + 2.0 * k3.r + k4.r);
    x.q.normalize();
    out.max_position_error_m =
        std::max(out.max_position_error_m, (x.r - d.truth.position_t.values[k + 2]).norm());
  }
  out.final_position_error_m = (x.r - d.truth.position_t.values[k]).norm();
  out.final_attitude_error_rad = quat(x.q).angularDistance(d.truth.q_t_body.values[k]);
  return out;
}

SimulationOptions ideal_options(PathShape shape) {
  SimulationOptions o;
  o.path.shape = shape;
  o.imu.grade = ImuGrade::ideal();
  return o;
}

// Noise-free sensors of one kind, for comparing a noisy run against.
ImuSimulation ideal_imu_run(const ReferencePath& path, double rate_hz) {
  ImuOptions o;
  o.grade = ImuGrade::ideal();
  o.rate_hz = rate_hz;
  return simulate_imu(path, o, 1);
}

double sample_std(const std::vector<double>& v) {
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  return std::sqrt(ss / static_cast<double>(v.size() - 1));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Consistency with the mechanisation.

class StrapdownConsistency : public ::testing::TestWithParam<PathShape> {};

TEST_P(StrapdownConsistency, ErrorFreeImuIntegratesBackToThePath) {
  SimulationOptions o = ideal_options(GetParam());
  o.path.duration_s = 600.0;
  o.path.pitch_amplitude_rad = 0.03;  // terrain on: pitch and roll rates enter omega and f
  o.path.roll_amplitude_rad = 0.02;
  if (GetParam() == PathShape::UrbanGrid) o.path.stop_every_s = 60.0;  // stops: accelerations too
  const SimulatedDrive d = simulate_drive(o);
  ASSERT_EQ(d.imu.gyro_radps.size(), 120001u);
  const StrapdownResult r = integrate(d);
  const std::string name = to_string(GetParam());
  record(name + "_max_position_error_m", r.max_position_error_m);
  record(name + "_final_attitude_error_rad", r.final_attitude_error_rad);
  // A 1 mm drift in 10 min is an error of ~1e-8 m/s^2 in f or 1e-11 rad/s in omega: far below
  // the tactical grade's noise (4e-4 rad/s, 6e-3 m/s^2 per 200 Hz sample).
  EXPECT_LT(r.max_position_error_m, 1e-3) << name;
  EXPECT_LT(r.final_attitude_error_rad, 1e-8) << name;
}

INSTANTIATE_TEST_SUITE_P(Paths, StrapdownConsistency,
                         ::testing::Values(PathShape::Straight, PathShape::Circle, PathShape::FigureEight,
                                           PathShape::UrbanGrid),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(ReferencePath, NonHolonomicSmoothAndShaped) {
  PathOptions o;
  o.pitch_amplitude_rad = 0.03;
  o.roll_amplitude_rad = 0.02;
  for (PathShape shape : {PathShape::Circle, PathShape::FigureEight, PathShape::UrbanGrid}) {
    o.shape = shape;
    const ReferencePath path(o);
    double max_lateral = 0.0, max_radius = 0.0, max_jump_a = 0.0, max_jump_w = 0.0;
    PathState prev = path.state_at(0.0);
    for (double t = 0.01; t <= o.duration_s; t += 0.01) {
      const PathState x = path.state_at(t);
      const Eigen::Vector3d v_body = x.q_t_body.conjugate() * x.v_t;
      max_lateral = std::max(max_lateral, v_body.tail<2>().norm());
      max_radius = std::max(max_radius, x.p_t.head<2>().norm());
      max_jump_a = std::max(max_jump_a, (x.a_t - prev.a_t).norm());
      max_jump_w = std::max(max_jump_w, (x.omega_tb_b - prev.omega_tb_b).norm());
      prev = x;
    }
    EXPECT_LT(max_lateral, 1e-12) << to_string(shape);  // the vehicle moves along body x
    // Continuous acceleration and rate: no jump larger than a smooth change over 10 ms.
    EXPECT_LT(max_jump_a, 0.05) << to_string(shape);
    EXPECT_LT(max_jump_w, 0.01) << to_string(shape);
    if (shape == PathShape::Circle) {
      EXPECT_NEAR(max_radius, 2.0 * o.radius_m, 0.5);  // a circle through the origin
    }
    if (shape == PathShape::FigureEight) {
      EXPECT_LT(max_radius, 8.0 * o.radius_m);  // closed: stays bounded
    }
  }
  // The figure eight closes exactly: one heading period later the vehicle is back at the start.
  o.shape = PathShape::FigureEight;
  o.pitch_amplitude_rad = o.roll_amplitude_rad = 0.0;
  o.stationary_s = 0.0;
  o.ramp_s = 1e-3;
  o.speed_mps = 1.0;
  o.duration_s = 2.0 * georeg::kPi * 2.404825557695773 * o.radius_m + 1.0;
  const ReferencePath eight(o);
  const double period_t = o.duration_s - 1.0 + 0.5 * o.ramp_s;  // the ramp loses half its duration
  const double closure = eight.state_at(period_t).p_t.norm();
  record("figure_eight_closure_m", closure);
  EXPECT_LT(closure, 1e-6);
}

// ---------------------------------------------------------------------------------------------
// Error statistics.

TEST(SimulateImu, WhiteNoiseHasTheStatedDensity) {
  PathOptions po;
  po.duration_s = 600.0;
  const ReferencePath path(po);
  ImuOptions o;
  o.grade = ImuGrade::ideal();
  o.grade.gyro.noise_density = ImuGrade::consumer().gyro.noise_density;
  o.grade.accel.noise_density = ImuGrade::consumer().accel.noise_density;
  const ImuSimulation noisy = simulate_imu(path, o, 7), clean = ideal_imu_run(path, o.rate_hz);
  std::vector<double> dg, da;
  for (std::size_t k = 0; k < noisy.gyro_radps.size(); ++k)
    for (int i = 0; i < 3; ++i) {
      dg.push_back(noisy.gyro_radps.values[k](i) - clean.gyro_radps.values[k](i));
      da.push_back(noisy.accel_mps2.values[k](i) - clean.accel_mps2.values[k](i));
    }
  const double expect_g = o.grade.gyro.noise_density * std::sqrt(o.rate_hz);
  const double expect_a = o.grade.accel.noise_density * std::sqrt(o.rate_hz);
  record("gyro_white_std_ratio", sample_std(dg) / expect_g);
  record("accel_white_std_ratio", sample_std(da) / expect_a);
  EXPECT_NEAR(sample_std(dg) / expect_g, 1.0, 0.02);  // 360 000 samples: 1 sigma = 0.12 %
  EXPECT_NEAR(sample_std(da) / expect_a, 1.0, 0.02);
}

TEST(SimulateImu, BiasRandomWalkGrowsLinearlyAndTurnOnBiasHasItsSigma) {
  PathOptions po;
  po.duration_s = 20.0;
  const ReferencePath path(po);
  ImuOptions o;
  o.grade = ImuGrade::ideal();
  o.rate_hz = 50.0;
  o.grade.gyro.bias_sigma = 1e-3;
  o.grade.gyro.bias_random_walk = 2e-4;
  o.grade.accel.bias_random_walk = 3e-3;
  constexpr int kRuns = 300;
  std::vector<double> walk5, walk20, walk20_accel, turn_on;
  for (int run = 0; run < kRuns; ++run) {
    const ImuSimulation s = simulate_imu(path, o, 1000 + run);
    const auto& b = s.gyro_errors.bias.values;
    const auto& ba = s.accel_errors.bias.values;
    for (int i = 0; i < 3; ++i) {
      turn_on.push_back(b[0](i));
      walk5.push_back(b[250](i) - b[0](i));  // 5 s
      walk20.push_back(b[1000](i) - b[0](i));  // 20 s
      walk20_accel.push_back(ba[1000](i) - ba[0](i));
    }
  }
  const double var5 = std::pow(sample_std(walk5), 2), var20 = std::pow(sample_std(walk20), 2);
  const double rw2 = o.grade.gyro.bias_random_walk * o.grade.gyro.bias_random_walk;
  record("gyro_rw_var_ratio_5s", var5 / (rw2 * 5.0));
  record("gyro_rw_var_ratio_20s", var20 / (rw2 * 20.0));
  record("gyro_turn_on_bias_std_ratio", sample_std(turn_on) / o.grade.gyro.bias_sigma);
  // 900 samples: the sample variance has 1 sigma = 4.7 %, the sample std 2.4 %.
  EXPECT_NEAR(var5 / (rw2 * 5.0), 1.0, 0.15);
  EXPECT_NEAR(var20 / (rw2 * 20.0), 1.0, 0.15);
  EXPECT_NEAR(std::pow(sample_std(walk20_accel) / o.grade.accel.bias_random_walk, 2) / 20.0, 1.0, 0.15);
  EXPECT_NEAR(sample_std(turn_on) / o.grade.gyro.bias_sigma, 1.0, 0.08);
}

TEST(SimulateImu, ScaleMisalignmentAndQuantisationAreApplied) {
  PathOptions po;
  po.duration_s = 60.0;
  const ReferencePath path(po);
  ImuOptions o;
  o.grade = ImuGrade::ideal();
  o.grade.gyro.scale_sigma = o.grade.accel.scale_sigma = 3e-3;
  o.grade.gyro.misalignment_sigma = o.grade.accel.misalignment_sigma = 1e-3;
  const ImuSimulation s = simulate_imu(path, o, 3), clean = ideal_imu_run(path, o.rate_hz);
  const Eigen::Matrix3d Mg = s.gyro_errors.scale_misalignment, Ma = s.accel_errors.scale_misalignment;
  EXPECT_GT(Mg.cwiseAbs().minCoeff(), 0.0);  // every entry realised
  double worst = 0.0;
  for (std::size_t k = 0; k < s.gyro_radps.size(); ++k) {
    worst = std::max(worst, (s.gyro_radps.values[k] - (Eigen::Matrix3d::Identity() + Mg) * clean.gyro_radps.values[k]).norm());
    worst = std::max(worst, (s.accel_mps2.values[k] - (Eigen::Matrix3d::Identity() + Ma) * clean.accel_mps2.values[k]).norm());
  }
  EXPECT_LT(worst, 1e-12);

  ImuOptions q;
  q.grade = ImuGrade::consumer();
  const ImuSimulation c = simulate_imu(path, q, 3);
  for (std::size_t k = 0; k < c.gyro_radps.size(); k += 97)
    for (int i = 0; i < 3; ++i) {
      const double lsb_g = c.gyro_radps.values[k](i) / q.grade.gyro.quantisation;
      const double lsb_a = c.accel_mps2.values[k](i) / q.grade.accel.quantisation;
      ASSERT_NEAR(lsb_g, std::round(lsb_g), 1e-6);
      ASSERT_NEAR(lsb_a, std::round(lsb_a), 1e-6);
    }
}

TEST(SimulateOdometer, ScaleNoiseAndLeverArm) {
  PathOptions po;  // left circle, R = 50 m, 10 m/s
  const ReferencePath path(po);
  OdometerOptions o;
  o.lever_arm_body = {0.0, 1.0, 0.0};  // 1 m left: the inner side of the turn
  const OdometerSimulation s = simulate_odometer(path, o, 11);
  ASSERT_EQ(s.speed_mps.size(), 6001u);
  std::vector<double> noise;
  for (std::size_t k = 0; k < s.speed_mps.size(); ++k)
    noise.push_back(s.speed_mps.values[k](0) - (1.0 + o.scale_error) * s.true_speed_mps.values[k](0));
  record("odometer_noise_std_ratio", sample_std(noise) / o.noise_sigma_mps);
  EXPECT_NEAR(sample_std(noise) / o.noise_sigma_mps, 1.0, 0.05);  // 6001 samples: 1 sigma = 0.9 %
  // At cruise, a point 1 m inside a 50 m circle moves at v (1 - 1/R).
  EXPECT_NEAR(s.true_speed_mps.values[3000](0), po.speed_mps * (1.0 - 1.0 / po.radius_m), 1e-9);
  EXPECT_NEAR(s.correction_model().correct((1.0 + o.scale_error) * 7.0), 7.0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// GNSS.

TEST(SimulateGnss, WhiteAndCorrelatedNoiseStatistics) {
  PathOptions po;
  po.duration_s = 600.0;
  const ReferencePath path(po);
  const TangentFrame& frame = path.frame();
  GnssOptions o;
  o.rate_hz = 10.0;
  const GnssSimulation s = simulate_gnss(path, o, 5);
  std::vector<double> h, v;
  for (std::size_t k = 0; k < s.error_t.size(); ++k) {
    const Eigen::Vector3d enu = frame.R_enu_t(s.true_antenna_t.values[k]) * s.error_t.values[k];
    h.push_back(enu.x());
    h.push_back(enu.y());
    v.push_back(enu.z());
  }
  record("gnss_sigma_h_ratio", sample_std(h) / o.sigma_h_m);
  record("gnss_sigma_v_ratio", sample_std(v) / o.sigma_v_m);
  EXPECT_NEAR(sample_std(h) / o.sigma_h_m, 1.0, 0.03);  // 12 000 samples: 1 sigma = 0.65 %
  EXPECT_NEAR(sample_std(v) / o.sigma_v_m, 1.0, 0.04);  // 6 000 samples: 0.9 %

  GnssOptions gm;
  gm.sigma_h_m = gm.sigma_v_m = 0.0;
  gm.gm_sigma_h_m = 2.0;
  gm.gm_correlation_s = 5.0;
  const GnssSimulation g = simulate_gnss(path, gm, 5);
  std::vector<double> e;
  double lag = 0.0, zero = 0.0;
  for (std::size_t k = 0; k < g.error_t.size(); ++k) {
    const Eigen::Vector3d enu = frame.R_enu_t(g.true_antenna_t.values[k]) * g.error_t.values[k];
    e.push_back(enu.x());
  }
  for (std::size_t k = 1; k < e.size(); ++k) {
    lag += e[k] * e[k - 1];
    zero += e[k] * e[k];
  }
  record("gnss_gm_std_ratio", sample_std(e) / gm.gm_sigma_h_m);
  record("gnss_gm_lag1_correlation", lag / zero);
  // 601 samples correlated over 5 s: about 60 independent ones, sample std 1 sigma ~ 9 %.
  EXPECT_NEAR(sample_std(e) / gm.gm_sigma_h_m, 1.0, 0.3);
  EXPECT_NEAR(lag / zero, std::exp(-1.0 / gm.gm_correlation_s), 0.06);
}

TEST(SimulateGnss, OutagesOutliersLatencyAndLeverArm) {
  PathOptions po;
  po.duration_s = 600.0;
  const ReferencePath path(po);
  GnssOptions clean;
  clean.sigma_h_m = clean.sigma_v_m = 0.0;
  clean.lever_arm_body = {0.8, -0.4, 1.6};
  clean.latency_s = 0.25;
  const GnssSimulation c = simulate_gnss(path, clean, 9);
  ASSERT_EQ(c.antenna_t.size(), 600u);  // epochs 1 .. 600 s (t - latency >= 0)
  double lever_worst = 0.0;
  for (std::size_t k = 0; k < c.antenna_t.size(); ++k) {
    const PathState x = path.state_at(c.antenna_t.t_s[k] - clean.latency_s);
    lever_worst = std::max(lever_worst, (c.antenna_t.values[k] - (x.p_t + x.q_t_body * clean.lever_arm_body)).norm());
    const Geodetic g = c.antenna_geodetic.values[k];
    lever_worst = std::max(lever_worst, (path.frame().from_geodetic(g) - c.antenna_t.values[k]).norm());
  }
  EXPECT_LT(lever_worst, 1e-6);

  GnssOptions o;
  o.outages = {{100.0, 130.0}, {300.0, 310.0}};
  o.num_outliers = 10;
  o.outlier_min_m = 5.0;
  o.outlier_max_m = 30.0;
  GnssOptions no_outliers = o;
  no_outliers.num_outliers = 0;
  const GnssSimulation s = simulate_gnss(path, o, 21), base = simulate_gnss(path, no_outliers, 21);
  ASSERT_EQ(s.antenna_t.size(), 601u - 30u - 10u);
  for (double t : s.antenna_t.t_s) EXPECT_FALSE((t >= 100.0 && t < 130.0) || (t >= 300.0 && t < 310.0)) << t;
  EXPECT_EQ(std::count(s.antenna_t.t_s.begin(), s.antenna_t.t_s.end(), 130.0), 1);
  ASSERT_EQ(s.outlier_indices.size(), 10u);
  ASSERT_TRUE(std::is_sorted(s.outlier_indices.begin(), s.outlier_indices.end()));
  std::size_t changed = 0;
  double min_mag = 1e9, max_mag = 0.0;
  for (std::size_t k = 0; k < s.antenna_t.size(); ++k) {
    const Eigen::Vector3d diff = s.antenna_t.values[k] - base.antenna_t.values[k];
    const auto it = std::find(s.outlier_indices.begin(), s.outlier_indices.end(), k);
    if (it == s.outlier_indices.end()) {
      EXPECT_EQ(diff.norm(), 0.0) << k;  // only the outliers move: their draws have their own engine
      continue;
    }
    ++changed;
    const Eigen::Vector3d& offset = s.outlier_offsets_t[static_cast<std::size_t>(it - s.outlier_indices.begin())];
    EXPECT_LT((diff - offset).norm(), 1e-9);
    const Eigen::Vector3d enu = path.frame().R_enu_t(s.true_antenna_t.values[k]) * offset;
    EXPECT_LT(std::abs(enu.z()), 1e-9);  // horizontal displacement
    min_mag = std::min(min_mag, offset.norm());
    max_mag = std::max(max_mag, offset.norm());
  }
  EXPECT_EQ(changed, 10u);
  EXPECT_GE(min_mag, 5.0);
  EXPECT_LE(max_mag, 30.0);
  record("outlier_min_m", min_mag);
  record("outlier_max_m", max_mag);
}

// ---------------------------------------------------------------------------------------------
// Seeds, options, files.

TEST(SimulateDrive, ReproducibleFromTheSeed) {
  SimulationOptions o;
  o.path.shape = PathShape::UrbanGrid;
  o.path.duration_s = 120.0;
  o.imu.grade = ImuGrade::consumer();
  o.gnss.num_outliers = 3;
  const SimulatedDrive a = simulate_drive(o), b = simulate_drive(o);
  EXPECT_EQ(a.imu.gyro_radps.values, b.imu.gyro_radps.values);
  EXPECT_EQ(a.imu.accel_mps2.values, b.imu.accel_mps2.values);
  EXPECT_EQ(a.odometer.speed_mps.values, b.odometer.speed_mps.values);
  EXPECT_EQ(a.gnss.antenna_t.values, b.gnss.antenna_t.values);
  EXPECT_EQ(a.gnss.outlier_indices, b.gnss.outlier_indices);
  EXPECT_EQ(a.truth.position_t.values, b.truth.position_t.values);
  o.seed = 2;
  const SimulatedDrive c = simulate_drive(o);
  EXPECT_NE(a.imu.gyro_radps.values, c.imu.gyro_radps.values);
  EXPECT_EQ(a.truth.position_t.values, c.truth.position_t.values);  // same path: path.seed unchanged
  o.path.seed = 2;
  EXPECT_NE(a.truth.position_t.values.back(), simulate_drive(o).truth.position_t.values.back());
}

TEST(SimulateDrive, BadOptionsNameTheField) {
  auto message = [](SimulationOptions o) {
    try {
      simulate_drive(o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  SimulationOptions o;
  o.path.speed_mps = -1.0;
  EXPECT_NE(message(o).find("PathOptions.speed_mps"), std::string::npos) << message(o);
  o = {};
  o.path.shape = PathShape::UrbanGrid;
  o.path.block_length_m = 20.0;
  EXPECT_NE(message(o).find("PathOptions.block_length_m"), std::string::npos) << message(o);
  o = {};
  o.gnss.sigma_h_m = -0.1;
  EXPECT_NE(message(o).find("GnssOptions.sigma_h_m"), std::string::npos) << message(o);
  o = {};
  o.gnss.outages = {{50.0, 40.0}};
  EXPECT_NE(message(o).find("GnssOptions.outages[0].end_s"), std::string::npos) << message(o);
  o = {};
  o.gnss.num_outliers = 5000;
  EXPECT_NE(message(o).find("GnssOptions.num_outliers"), std::string::npos) << message(o);
  o = {};
  o.imu.grade.gyro.noise_density = -1.0;
  EXPECT_NE(message(o).find("ImuOptions.grade.gyro.noise_density"), std::string::npos) << message(o);
  o = {};
  o.odometer.scale_error = -2.0;
  EXPECT_NE(message(o).find("OdometerOptions.scale_error"), std::string::npos) << message(o);
  const ReferencePath path(PathOptions{});
  EXPECT_THROW(path.state_at(601.0), std::invalid_argument);
}

TEST(SimulateDrive, FilesReadBackThroughTheExampleMaps) {
  SimulationOptions o;
  o.path.duration_s = 30.0;
  o.imu.grade = ImuGrade::consumer();
  o.gnss.num_outliers = 2;
  const SimulatedDrive d = simulate_drive(o);
  const georeg::test::ScratchDir scratch;
  const std::filesystem::path dir = scratch.path() / "drive";
  write_simulated_drive(dir.string(), d);
  const std::string examples = georeg::test::repo_test_path("../../examples/");

  const auto imu = georeg::io::read_sensor_csv((dir / "imu.csv").string(),
                                               georeg::io::load_sensor_csv_map(examples + "sim_imu.yaml"));
  ASSERT_EQ(imu.rows, d.imu.gyro_radps.size());
  const auto* gz = imu.find("gyro_z");
  const auto* ax = imu.find("accel_x");
  ASSERT_TRUE(gz && ax);
  for (std::size_t k = 0; k < imu.rows; ++k) {  // shortest round-trip text: exact
    ASSERT_EQ(gz->value[k], d.imu.gyro_radps.values[k](2));
    ASSERT_EQ(ax->value[k], d.imu.accel_mps2.values[k](0));
    ASSERT_EQ(gz->t_s[k], d.imu.gyro_radps.t_s[k]);
  }
  const auto odo = georeg::io::read_sensor_csv((dir / "odometer.csv").string(),
                                               georeg::io::load_sensor_csv_map(examples + "sim_odometer.yaml"));
  ASSERT_TRUE(odo.find("odo_speed"));
  EXPECT_EQ(odo.find("odo_speed")->value.back(), d.odometer.speed_mps.values.back()(0));
  const auto gnss = georeg::io::read_sensor_csv((dir / "gnss.csv").string(),
                                                georeg::io::load_sensor_csv_map(examples + "sim_gnss.yaml"));
  ASSERT_EQ(gnss.rows, d.gnss.antenna_t.size());
  EXPECT_EQ(gnss.find("east")->value[5], d.gnss.antenna_t.values[5](0));
  EXPECT_NEAR(gnss.find("lat")->value[5], d.gnss.antenna_geodetic.values[5].lat_rad, 1e-15);

  std::ifstream truth(dir / "truth.csv");
  std::string line;
  std::size_t rows = 0;
  std::getline(truth, line);
  EXPECT_EQ(line.rfind("t_s,east_m,north_m,up_m", 0), 0u);
  while (std::getline(truth, line)) ++rows;
  EXPECT_EQ(rows, d.truth.position_t.size());
  std::ifstream constants(dir / "truth_constants.yaml");
  const std::string text((std::istreambuf_iterator<char>(constants)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("outlier_indices: ["), std::string::npos);
  EXPECT_NE(text.find("scale_error: 0.005"), std::string::npos);
  for (const auto& entry : std::filesystem::directory_iterator(dir))  // no temporary left behind
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  std::filesystem::remove_all(dir);
}
