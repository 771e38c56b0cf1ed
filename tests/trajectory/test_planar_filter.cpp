// Planar Kalman models (trajectory/planar/planar_models.hpp) and their filter + RTS smoother:
//  - Jacobians of every model against central differences;
//  - simulated drives whose truth follows each model's discrete process exactly: NEES within the
//    95 % chi^2 band, the global test rejecting alpha of clean updates (binomial 99 % band), the
//    smoother better than the filter;
//  - the real comma2k19 drive (u-blox + gyro + CAN speed) against its reference pose, and ten
//    displaced fixes that data snooping must find and exclude.

#include "trajectory/poses/pose_trajectory_io.hpp"
#include "core/constants.hpp"
#include "pipeline/navigation/sensor_calibration.hpp"
#include "support/data.hpp"
#include "core/distributions.hpp"
#include "trajectory/geodesy/geodesy.hpp"
#include "trajectory/planar/planar_filter.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <random>

using namespace georeg::trajectory;
namespace pl = georeg::pipeline;

namespace {

const PlanarModelKind kAllModels[] = {PlanarModelKind::StraightLine, PlanarModelKind::CircleDrive,
                                      PlanarModelKind::StandardKinematic};

Eigen::MatrixXd numeric_jacobian(const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double h = 1e-6 * std::max(1.0, std::abs(x(j)));
    Eigen::VectorXd a = x, b = x;
    a(j) += h;
    b(j) -= h;
    J.col(j) = (f(a) - f(b)) / (2.0 * h);
  }
  return J;
}

}  // namespace

TEST(PlanarModels, JacobiansMatchCentralDifferences) {
  const Eigen::Vector2d lever(1.2, -0.7);
  for (PlanarModelKind kind : kAllModels) {
    const auto model = make_planar_model(kind, {});
    for (double omega : {0.0, 1e-6, 0.3}) {
      const Eigen::VectorXd x = model->make_state(Eigen::Vector2d(10.0, -4.0), 0.7, 12.0, omega);
      const double dt = 0.4, u = kind == PlanarModelKind::StraightLine ? omega : 0.0;
      const Eigen::MatrixXd T = model->jacobian(x, dt, u);
      const Eigen::MatrixXd Tn = numeric_jacobian([&](const Eigen::VectorXd& s) { return model->propagate(s, dt, u); }, x);
      EXPECT_LT((T - Tn).cwiseAbs().maxCoeff(), 1e-6) << to_string(kind) << " omega " << omega;
      if (model->yaw_rate_is_input()) {
        const Eigen::VectorXd Ju = model->input_jacobian(x, dt, u);
        const Eigen::VectorXd Jn = (model->propagate(x, dt, u + 1e-6) - model->propagate(x, dt, u - 1e-6)) / 2e-6;
        EXPECT_LT((Ju - Jn).cwiseAbs().maxCoeff(), 1e-6) << to_string(kind);
      }
      std::vector<PlanarMeasurementKind> kinds = {PlanarMeasurementKind::Position, PlanarMeasurementKind::Speed};
      if (!model->yaw_rate_is_input()) kinds.push_back(PlanarMeasurementKind::YawRate);
      for (PlanarMeasurementKind m : kinds) {
        const PlanarPrediction p = model->measure(m, x, lever);
        const Eigen::MatrixXd Hn = numeric_jacobian([&](const Eigen::VectorXd& s) { return model->measure(m, s, lever).h; }, x);
        EXPECT_LT((p.H - Hn).cwiseAbs().maxCoeff(), 1e-6) << to_string(kind) << " measurement " << static_cast<int>(m);
      }
    }
  }
  // Constant velocity: T, S and Q in closed form (continuous white acceleration, psd q).
  PlanarProcessNoise noise;
  noise.accel_psd = 0.3;
  const auto cv = make_planar_model(PlanarModelKind::StraightLine, noise);
  const double dt = 0.5, q = noise.accel_psd;
  const PlanarTransition tr = cv->discretise(Eigen::Vector4d(0, 0, 3, 4), dt);
  EXPECT_NEAR(tr.T(0, 2), dt, 1e-15);
  EXPECT_NEAR(tr.S(0, 0), dt * dt / 2, 1e-15);
  EXPECT_NEAR(tr.S(2, 0), dt, 1e-15);
  EXPECT_NEAR(tr.Q(0, 0), q * dt * dt * dt / 3, 1e-15);
  EXPECT_NEAR(tr.Q(0, 2), q * dt * dt / 2, 1e-15);
  EXPECT_NEAR(tr.Q(2, 2), q * dt, 1e-15);
  EXPECT_NEAR(tr.Q(0, 1), 0.0, 1e-15);
  EXPECT_THROW(cv->measure(PlanarMeasurementKind::YawRate, Eigen::Vector4d(0, 0, 3, 4), {}), std::invalid_argument);
  EXPECT_THROW(parse_planar_model("figure_eight"), std::invalid_argument);
  EXPECT_EQ(parse_planar_model("circle_drive"), PlanarModelKind::CircleDrive);
}

namespace {

struct SimFigures {
  double nees_final_mean = 0.0;      ///< over runs, at the last epoch (independent across runs)
  double nees_time_mean = 0.0;       ///< over all update epochs of all runs
  std::size_t updates = 0, rejected = 0, inflated = 0;
  double rms_filter = 0.0, rms_smoother = 0.0;  ///< horizontal [m]
};

/// Runs of `seconds` at 10 Hz: truth x_{k+1} = f(x_k) + w_k, w_k ~ N(0, Q_k) (the filter's own
/// discrete model, so its covariance must tell the truth); speed (0.05 m/s) and yaw rate (2 mrad/s)
/// every step, GNSS (0.5 m) every second step.
SimFigures simulate(PlanarModelKind kind, const PlanarProcessNoise& noise, double omega0, int runs, double seconds) {
  SimFigures s;
  double nees_time_sum = 0.0, se_f = 0.0, se_s = 0.0;
  std::size_t nees_time_n = 0, pos_n = 0;
  const double dt = 0.1, sp = 0.5, sv = 0.05, sw = 0.002;
  for (int run = 0; run < runs; ++run) {
    std::mt19937 rng(1000 + run);
    std::normal_distribution<double> n01;
    PlanarFilterOptions opt;
    PlanarFilter filter(make_planar_model(kind, noise), opt);
    const PlanarModel& model = filter.model();
    const Eigen::Index m = model.dim();
    Eigen::VectorXd truth = model.make_state(Eigen::Vector2d(0, 0), 0.3, 10.0, omega0);
    Eigen::VectorXd P0d(m);
    if (m == 4) P0d << 1.0, 1.0, 0.25, 0.25;
    else P0d << 1.0, 1.0, 0.01, 0.25, 1e-4;
    const Eigen::MatrixXd P0 = P0d.asDiagonal();
    Eigen::VectorXd x0 = truth;
    for (Eigen::Index i = 0; i < m; ++i) x0(i) += std::sqrt(P0d(i)) * n01(rng);
    filter.initialise(0.0, x0, P0);
    std::vector<Eigen::VectorXd> truths = {truth};
    const int steps = static_cast<int>(seconds / dt);
    for (int k = 1; k <= steps; ++k) {
      const PlanarTransition tr = model.discretise(truth, dt);
      const Eigen::LLT<Eigen::MatrixXd> llt(tr.Q + 1e-18 * Eigen::MatrixXd::Identity(m, m));
      Eigen::VectorXd w(m);
      for (Eigen::Index i = 0; i < m; ++i) w(i) = n01(rng);
      truth = tr.x + Eigen::MatrixXd(llt.matrixL()) * w;
      const double t = k * dt;
      auto observe = [&](PlanarMeasurementKind mk, double sigma) {
        const Eigen::VectorXd h = model.measure(mk, truth, Eigen::Vector2d::Zero()).h;
        PlanarObservation o;
        o.t_s = t;
        o.kind = mk;
        o.z = h;
        for (Eigen::Index i = 0; i < h.size(); ++i) o.z(i) += sigma * n01(rng);
        o.R = sigma * sigma * Eigen::MatrixXd::Identity(h.size(), h.size());
        filter.process(o);
        truths.push_back(truth);
      };
      observe(PlanarMeasurementKind::Speed, sv);
      if (!model.yaw_rate_is_input()) observe(PlanarMeasurementKind::YawRate, sw);
      if (k % 2 == 0) observe(PlanarMeasurementKind::Position, sp);
    }
    const auto& ep = filter.epochs();
    const RtsResult sm = filter.smooth();
    for (std::size_t i = 0; i < ep.size(); ++i) {
      const Eigen::VectorXd e = truths[i] - ep[i].x;
      const double nees = e.dot(ep[i].P.ldlt().solve(e));
      if (i > 0) {
        nees_time_sum += nees;
        ++nees_time_n;
        ++s.updates;
        if (!ep[i].first_test.global_passed) ++s.rejected;
        if (ep[i].q_inflation > 1.0) ++s.inflated;
      }
      if (i + 1 == ep.size()) s.nees_final_mean += nees / runs;
      if (ep[i].kind == PlanarMeasurementKind::Position && i > 0) {
        se_f += e.head<2>().squaredNorm();
        se_s += (truths[i] - sm.x[i]).head<2>().squaredNorm();
        ++pos_n;
      }
    }
  }
  s.nees_time_mean = nees_time_sum / nees_time_n;
  s.rms_filter = std::sqrt(se_f / pos_n);
  s.rms_smoother = std::sqrt(se_s / pos_n);
  return s;
}

}  // namespace

TEST(PlanarFilter, SimulatedDrivesAreConsistent) {
  struct Case {
    PlanarModelKind kind;
    double omega0;
    PlanarProcessNoise noise;
    const char* drive;
  };
  const Case cases[] = {
      {PlanarModelKind::StraightLine, 0.0, {0.05, 0.0}, "straight"},
      {PlanarModelKind::CircleDrive, 0.05, {0.01, 1e-6}, "circle"},
      {PlanarModelKind::StandardKinematic, 0.05, {0.2, 1e-4}, "circle"},
  };
  const int runs = 40;
  for (const Case& c : cases) {
    const SimFigures f = simulate(c.kind, c.noise, c.omega0, runs, 60.0);
    const double m = c.kind == PlanarModelKind::StraightLine ? 4.0 : 5.0;
    // Average of `runs` independent NEES ~ chi^2(runs * m) / runs.
    const double lo = georeg::chi_square_quantile(0.025, runs * m) / runs, hi = georeg::chi_square_quantile(0.975, runs * m) / runs;
    // Binomial 99 % band of the rejection count around alpha (normal approximation, n alpha ~ 100+).
    const double alpha = TestLevels{}.alpha_global, n = static_cast<double>(f.updates);
    const double half = 2.576 * std::sqrt(n * alpha * (1.0 - alpha));
    const std::string name = std::string(to_string(c.kind)) + "_" + c.drive;
    RecordProperty(name + "_nees_final_mean", std::to_string(f.nees_final_mean) + " band [" + std::to_string(lo) + ", " +
                                                  std::to_string(hi) + "]");
    RecordProperty(name + "_nees_time_mean", std::to_string(f.nees_time_mean) + " (dim " + std::to_string(int(m)) + ")");
    RecordProperty(name + "_global_rejections", std::to_string(f.rejected) + " of " + std::to_string(f.updates) +
                                                    " band [" + std::to_string(n * alpha - half) + ", " +
                                                    std::to_string(n * alpha + half) + "]");
    RecordProperty(name + "_rms_filter_smoother_m", std::to_string(f.rms_filter) + " " + std::to_string(f.rms_smoother));
    EXPECT_GE(f.nees_final_mean, lo) << name;
    EXPECT_LE(f.nees_final_mean, hi) << name;
    // The time average has no chi^2 band (consecutive NEES are correlated): a sanity bound only. The
    // straight-line EKF sits ~10 % high (4.4 for 4; the |v| speed measurement's linearisation).
    EXPECT_NEAR(f.nees_time_mean, m, 0.15 * m) << name;
    EXPECT_GE(f.rejected, n * alpha - half) << name;
    EXPECT_LE(f.rejected, n * alpha + half) << name;
    EXPECT_LT(f.rms_smoother, f.rms_filter) << name;
  }
}

namespace {

struct Comma {
  pl::GnssStream gnss;
  ScalarSeries gyro_down, can;
  pl::SensorCalibration cal;
  PoseTrajectory ref;  ///< camera poses, ECEF
  std::unique_ptr<EnuFrame> frame;
  std::vector<Eigen::Vector2d> ref_en;
};

const Comma& comma() {
  static const Comma c = [] {
    Comma d;
    const std::string dir = georeg::test::data_path("trajectory/comma2k19_example1");
    const std::string log = dir + "/original/processed_log/";
    d.gnss = pl::read_comma2k19_gnss(log + "GNSS/live_gnss_ublox");
    d.gyro_down = pl::read_comma2k19_scalar(log + "IMU/gyro", 2, "gyro_down");
    d.can = pl::read_comma2k19_scalar(log + "CAN/speed", 0, "can_speed");
    // The calibration takes a clockwise (course-like) rate: the down-axis gyro as it is.
    d.cal = pl::calibrate_sensors(d.gnss, d.gyro_down, d.can);
    d.ref = read_comma2k19_pose_csv(dir + "/csv/reference_pose.csv");
    d.frame = std::make_unique<EnuFrame>(Geodetic::from_degrees(d.gnss.lat_deg[0], d.gnss.lon_deg[0], d.gnss.h_m[0]));
    for (const Eigen::Isometry3d& T : d.ref.T_world_body) d.ref_en.push_back(d.frame->from_ecef(Ecef{T.translation()}).enu_m.head<2>());
    return d;
  }();
  return c;
}

struct RealRun {
  double rms_filter = 0.0, rms_smoother = 0.0;
  std::size_t epochs = 0, inflated = 0, gnss_excluded = 0;
  std::vector<UpdateTest> displaced_tests;  ///< copies: the filter dies with run_comma
  std::vector<Eigen::Vector2d> displacement;
};

/// One planar model through the whole drive: u-blox fixes (latency from calibrate_sensors, 0.5 m),
/// gyro yaw rate (up = -down, offset from calibrate_sensors, 3 mrad/s), CAN speed (odometer scale
/// from calibrate_sensors, 0.05 m/s). `displace`: fix index -> displacement [m].
RealRun run_comma(PlanarModelKind kind, const std::vector<std::pair<std::size_t, Eigen::Vector2d>>& displace = {}) {
  const Comma& c = comma();
  PlanarProcessNoise noise;
  noise.accel_psd = kind == PlanarModelKind::CircleDrive ? 0.1 : 0.5;
  noise.yaw_accel_psd = kind == PlanarModelKind::CircleDrive ? 1e-4 : 1e-3;
  PlanarFilterOptions opt;
  opt.yaw_rate_input_sigma = 0.003;
  PlanarFilter filter(make_planar_model(kind, noise), opt);
  const PlanarModel& model = filter.model();

  std::vector<PlanarObservation> obs;
  const double sp = 0.5, sv = 0.05, sw = 0.003;
  std::vector<double> fix_time(c.gnss.t_s.size());
  for (std::size_t i = 0; i < c.gnss.t_s.size(); ++i) {
    PlanarObservation o;
    o.t_s = c.gnss.t_s[i] - c.cal.gnss_position_latency_s;
    fix_time[i] = o.t_s;
    o.kind = PlanarMeasurementKind::Position;
    o.z = c.frame->from_geodetic(Geodetic::from_degrees(c.gnss.lat_deg[i], c.gnss.lon_deg[i], c.gnss.h_m[i])).enu_m.head<2>();
    for (const auto& [idx, off] : displace) {
      if (idx == i) o.z += off;
    }
    o.R = sp * sp * Eigen::MatrixXd::Identity(2, 2);
    obs.push_back(o);
  }
  for (std::size_t i = 0; i < c.can.size(); ++i) {
    obs.push_back({c.can.t_s[i], PlanarMeasurementKind::Speed, Eigen::VectorXd::Constant(1, c.cal.odometer_scale * c.can.values[i](0)),
                   Eigen::MatrixXd::Constant(1, 1, sv * sv)});
  }
  for (std::size_t i = 0; i < c.gyro_down.size(); ++i) {
    const double up = -(c.gyro_down.values[i](0) - c.cal.gyro_z_offset_rad_per_s);
    obs.push_back({c.gyro_down.t_s[i], PlanarMeasurementKind::YawRate, Eigen::VectorXd::Constant(1, up),
                   Eigen::MatrixXd::Constant(1, 1, sw * sw)});
  }
  // Start at the first fix: position from it, heading from its course, speed from its Doppler.
  const double t0 = fix_time[0];
  const double heading = georeg::kPi / 2.0 - c.gnss.course_deg[0] * georeg::kPi / 180.0;
  const Eigen::VectorXd x0 = model.make_state(obs[0].z, heading, c.gnss.speed_mps[0], 0.0);
  Eigen::VectorXd P0d(model.dim());
  if (model.dim() == 4) P0d << 1.0, 1.0, 1.0, 1.0;
  else P0d << 1.0, 1.0, 0.05 * 0.05, 1.0, 0.01 * 0.01;
  filter.initialise(t0, x0, P0d.asDiagonal());
  obs.erase(std::remove_if(obs.begin(), obs.end(), [&](const PlanarObservation& o) { return o.t_s <= t0; }), obs.end());
  filter.process_all(obs);

  const RtsResult sm = filter.smooth();
  const auto& ep = filter.epochs();
  const std::vector<double>& tr = c.ref.t_s;
  RealRun r;
  r.epochs = ep.size();
  double se_f = 0.0, se_s = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ep.size(); ++i) {
    if (ep[i].q_inflation > 1.0) ++r.inflated;
    if (ep[i].kind == PlanarMeasurementKind::Position && !ep[i].input_only && ep[i].test.num_excluded > 0) ++r.gnss_excluded;
    const double t = ep[i].t_s;
    if (t < tr.front() || t > tr.back()) continue;
    const std::size_t j = std::min<std::size_t>(std::upper_bound(tr.begin(), tr.end(), t) - tr.begin(), tr.size() - 1);
    const double w = (t - tr[j - 1]) / (tr[j] - tr[j - 1]);
    const Eigen::Vector2d ref = (1.0 - w) * c.ref_en[j - 1] + w * c.ref_en[j];
    se_f += (model.position(ep[i].x) - ref).squaredNorm();
    se_s += (model.position(sm.x[i]) - ref).squaredNorm();
    ++n;
  }
  r.rms_filter = std::sqrt(se_f / n);
  r.rms_smoother = std::sqrt(se_s / n);
  for (const auto& [idx, off] : displace) {
    for (const PlanarEpoch& e : ep) {
      if (e.kind == PlanarMeasurementKind::Position && e.t_s == fix_time[idx]) {
        r.displaced_tests.push_back(e.test);
        r.displacement.push_back(off);
      }
    }
  }
  return r;
}

}  // namespace

TEST(PlanarFilter, Comma2k19EachModelWithinOneMetre) {
  const Comma& c = comma();
  RecordProperty("calibration", "odometer_scale " + std::to_string(c.cal.odometer_scale) + ", gyro_down_offset " +
                                    std::to_string(c.cal.gyro_z_offset_rad_per_s) + " rad/s, gnss_position_latency " +
                                    std::to_string(c.cal.gnss_position_latency_s) + " s");
  for (PlanarModelKind kind : kAllModels) {
    const RealRun r = run_comma(kind);
    RecordProperty(std::string(to_string(kind)) + "_h_rms_m",
                   "filter " + std::to_string(r.rms_filter) + ", smoother " + std::to_string(r.rms_smoother) + " (" +
                       std::to_string(r.epochs) + " epochs, " + std::to_string(r.inflated) + " Q inflations, " +
                       std::to_string(r.gnss_excluded) + " fixes with exclusions)");
    EXPECT_LE(r.rms_filter, 1.0) << to_string(kind);
    EXPECT_LE(r.rms_smoother, 1.0) << to_string(kind);
  }
}

TEST(PlanarFilter, Comma2k19DisplacedFixesAreExcluded) {
  const Comma& c = comma();
  std::mt19937 rng(6);
  // Ten fixes spread over 5 s .. 55 s of the drive (one in each 4.8 s slot, seeded position in the
  // slot), each displaced 5-30 m in a seeded direction.
  std::vector<std::pair<std::size_t, Eigen::Vector2d>> displace;
  std::uniform_int_distribution<std::size_t> jitter(0, 20);
  std::uniform_real_distribution<double> mag(5.0, 30.0), dir(0.0, 2.0 * georeg::kPi);
  for (std::size_t k = 0; k < 10; ++k) {
    const std::size_t i = 50 + 48 * k + jitter(rng);
    ASSERT_LT(i, c.gnss.t_s.size());
    const double a = dir(rng), r = mag(rng);
    displace.push_back({i, r * Eigen::Vector2d(std::cos(a), std::sin(a))});
  }
  for (PlanarModelKind kind : kAllModels) {
    const std::string name = to_string(kind);
    const RealRun clean = run_comma(kind);
    const RealRun bad = run_comma(kind, displace);
    ASSERT_EQ(bad.displaced_tests.size(), 10u) << name;
    std::size_t flagged = 0, fully = 0;
    for (std::size_t k = 0; k < 10; ++k) {
      const UpdateTest& t = bad.displaced_tests[k];
      const Eigen::Vector2d& off = bad.displacement[k];
      const bool w_flag = std::abs(t.w[0]) > t.w_critical || std::abs(t.w[1]) > t.w_critical;
      flagged += (!t.global_passed && w_flag && t.num_excluded > 0) ? 1 : 0;
      fully += t.num_excluded == 2 ? 1 : 0;
      EXPECT_FALSE(t.global_passed) << name << " fix " << k;
      EXPECT_TRUE(w_flag) << name << " fix " << k;
      EXPECT_GE(t.num_excluded, 1u) << name << " fix " << k;
      // A coordinate that was kept carries less than its minimal detectable bias.
      for (int i = 0; i < 2; ++i) {
        if (!t.excluded[i]) {
          EXPECT_LT(std::abs(off(i)), t.mdb[i]) << name << " fix " << k << " axis " << i;
        }
      }
    }
    const double growth = bad.rms_filter / clean.rms_filter - 1.0;
    RecordProperty(name + "_outliers", std::to_string(flagged) + "/10 flagged and excluded (" + std::to_string(fully) +
                                           " both coordinates); h rms " + std::to_string(clean.rms_filter) + " -> " +
                                           std::to_string(bad.rms_filter) + " m (" + std::to_string(100.0 * growth) + " %)");
    EXPECT_EQ(flagged, 10u) << name;
    EXPECT_LE(growth, 0.10) << name;
  }
}
