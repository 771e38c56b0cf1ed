#include "pipeline/navigation/planar_run.hpp"

#include "core/constants.hpp"
#include "trajectory/estimation/update_test_log.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace georeg::pipeline {

namespace tj = georeg::trajectory;

tj::PlanarModelKind planar_model_from_cli(const std::string& name) {
  if (name == "planar-straight") return tj::PlanarModelKind::StraightLine;
  if (name == "planar-circle") return tj::PlanarModelKind::CircleDrive;
  if (name == "planar-kinematic") return tj::PlanarModelKind::StandardKinematic;
  throw std::invalid_argument("planar model '" + name + "' unknown (expected planar-straight, planar-circle or planar-kinematic)");
}

namespace {

/// The sensor corrections and noise of the planar models, from the configuration.
struct PlanarSensors {
  double latency;      ///< GNSS position latency [s]
  double odo_scale;    ///< odometer scale factor
  double gyro_offset;  ///< added to the body-up gyro [rad/s]
  double gyro_sigma;   ///< yaw-rate input sigma [rad/s]
};

PlanarSensors planar_sensors(const TrajectoryConfig& c) {
  PlanarSensors s;
  s.latency = c.options.gnss_latency_s;
  const bool scale_known = c.calibration && c.calibration->odometer_scale_estimated;
  const bool offset_known = c.calibration && c.calibration->gyro_offset_estimated;
  s.odo_scale = scale_known ? c.calibration->odometer_scale : 1.0 + c.options.odometer_scale_error;
  // calibrate_sensors' offset is for the clockwise rate (minus body up): up = gyro_z + offset.
  s.gyro_offset = offset_known ? c.calibration->gyro_z_offset_rad_per_s : -c.options.gyro_bias.z();
  // Noise from the configuration: horizontal fix sigma, odometer sigma, the gyro's white noise over
  // its sample interval (at least 3 mrad/s: a held sample also carries its quantisation and bias rest).
  const double imu_dt = c.inputs.imu.size() > 1 ? (c.inputs.imu.back().t_s - c.inputs.imu.front().t_s) / (c.inputs.imu.size() - 1) : 0.01;
  s.gyro_sigma = std::max(0.003, c.options.gyro_noise_rad_per_sqrt_s / std::sqrt(imu_dt));
  return s;
}

/// GNSS positions (outside the outage, at the latency-corrected time), odometer speeds and yaw rates.
std::vector<tj::PlanarObservation> planar_observations(const TrajectoryConfig& c, const PlanarSensors& sensors) {
  std::vector<tj::PlanarObservation> obs;
  for (const auto& f : c.inputs.gnss) {
    if (f.t_s >= c.options.gnss_outage_start_s && f.t_s < c.options.gnss_outage_end_s) continue;
    obs.push_back({f.t_s - sensors.latency, tj::PlanarMeasurementKind::Position, f.p_t.head<2>(),
                   f.sigma_m.head<2>().cwiseAbs2().asDiagonal().toDenseMatrix()});
  }
  for (const auto& s : c.inputs.odometer)
    obs.push_back({s.t_s, tj::PlanarMeasurementKind::Speed,
                   Eigen::VectorXd::Constant(1, sensors.odo_scale * s.speed_mps),
                   Eigen::MatrixXd::Constant(1, 1, c.options.odometer_sigma_mps * c.options.odometer_sigma_mps)});
  for (const auto& s : c.inputs.imu)
    obs.push_back({s.t_s, tj::PlanarMeasurementKind::YawRate,
                   Eigen::VectorXd::Constant(1, s.gyro.z() + sensors.gyro_offset),
                   Eigen::MatrixXd::Constant(1, 1, sensors.gyro_sigma * sensors.gyro_sigma)});
  return obs;
}

/// Starts the filter at the first fix with a chord of at least 1 s to the next ones: course and
/// speed from it. Returns the start time.
double initialise_at_first_fix(const std::vector<tj::InsInputs::Position>& gnss, double latency,
                               tj::PlanarFilter& filter) {
  const tj::PlanarModel& model = filter.model();
  const double t0 = gnss.front().t_s - latency;
  std::size_t j = 1;
  while (j + 1 < gnss.size() && gnss[j].t_s - gnss.front().t_s < 1.0) ++j;
  const Eigen::Vector2d chord = gnss[j].p_t.head<2>() - gnss.front().p_t.head<2>();
  const double dt = gnss[j].t_s - gnss.front().t_s;
  const double heading = std::atan2(chord.y(), chord.x());  // counter-clockwise from east
  const Eigen::VectorXd x0 = model.make_state(gnss.front().p_t.head<2>(), heading, chord.norm() / dt, 0.0);
  Eigen::VectorXd p0(model.dim());
  const double sp = gnss.front().sigma_m.head<2>().maxCoeff();
  const double sv = std::sqrt(2.0) * sp / dt;
  if (model.dim() == 4) p0 << sp * sp, sp * sp, sv * sv, sv * sv;
  else p0 << sp * sp, sp * sp, std::pow(std::sqrt(2.0) * sp / std::max(chord.norm(), 1.0), 2), sv * sv, 0.01 * 0.01;
  filter.initialise(t0, x0, p0.asDiagonal());
  return t0;
}

/// Up from the fixes (interpolated at the latency-corrected time): a planar model has no height.
double fix_height(const std::vector<tj::InsInputs::Position>& gnss, double latency, double t) {
  auto it = std::lower_bound(gnss.begin(), gnss.end(), t + latency, [](const auto& f, double x) { return f.t_s < x; });
  if (it == gnss.begin()) return it->p_t.z();
  if (it == gnss.end()) return gnss.back().p_t.z();
  const auto& b = *std::prev(it);
  const double w = (t + latency - b.t_s) / (it->t_s - b.t_s);
  return (1.0 - w) * b.p_t.z() + w * it->p_t.z();
}

/// The navigation epoch of planar state x (covariance P) at t.
tj::NavigationEpoch navigation_row(const tj::PlanarModel& model, double t, const Eigen::VectorXd& x,
                                   const Eigen::MatrixXd& P, double height) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  tj::NavigationEpoch row;
  row.t_s = t;
  const Eigen::Vector2d p = model.position(x);
  row.position_m = Eigen::Vector3d(p.x(), p.y(), height);
  const double h = model.heading(x), v = model.speed(x);
  row.rph_rad = Eigen::Vector3d(0.0, 0.0, std::remainder(0.5 * kPi - h, 2.0 * kPi));
  if (row.rph_rad.z() < 0.0) row.rph_rad.z() += 2.0 * kPi;
  row.velocity_mps = Eigen::Vector3d(v * std::cos(h), v * std::sin(h), kNaN);
  row.sigma_position_m = Eigen::Vector3d(std::sqrt(P(0, 0)), std::sqrt(P(1, 1)), kNaN);
  return row;
}

}  // namespace

PlanarRun run_planar(const TrajectoryConfig& c, tj::PlanarModelKind kind, bool smooth) {
  const auto& gnss = c.inputs.gnss;
  if (gnss.size() < 2) throw std::invalid_argument("planar model: need at least 2 GNSS fixes");
  const PlanarSensors sensors = planar_sensors(c);

  tj::PlanarProcessNoise noise;
  if (kind == tj::PlanarModelKind::CircleDrive) {
    noise.accel_psd = 0.1;
    noise.yaw_accel_psd = 1e-4;
  }
  tj::PlanarFilterOptions opt;
  opt.levels = c.options.tests;
  opt.yaw_rate_input_sigma = sensors.gyro_sigma;
  tj::PlanarFilter filter(tj::make_planar_model(kind, noise), opt);
  const tj::PlanarModel& model = filter.model();

  std::vector<tj::PlanarObservation> obs = planar_observations(c, sensors);
  const double t0 = initialise_at_first_fix(gnss, sensors.latency, filter);
  obs.erase(std::remove_if(obs.begin(), obs.end(), [&](const tj::PlanarObservation& o) { return o.t_s <= t0; }), obs.end());
  filter.process_all(std::move(obs));

  PlanarRun run;
  run.epochs = filter.epochs();
  tj::RtsResult smoothed;
  if (smooth) smoothed = filter.smooth();
  run.solution.name = std::string("planar ") + tj::to_string(kind);
  run.solution.time_scale = c.time_scale;
  run.solution.world.kind = tj::WorldFrame::Kind::LocalEnu;
  run.solution.world.origin = c.origin;
  double last_t = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < run.epochs.size(); ++i) {
    const tj::PlanarEpoch& e = run.epochs[i];
    if (e.t_s <= last_t) continue;  // one row per time (several observations may share one)
    last_t = e.t_s;
    const Eigen::VectorXd& x = smooth ? smoothed.x[i] : e.x;
    const Eigen::MatrixXd& P = smooth ? smoothed.P[i] : e.P;
    run.solution.epochs.push_back(navigation_row(model, e.t_s, x, P, fix_height(gnss, sensors.latency, e.t_s)));
  }
  return run;
}

void write_planar_test_log(const std::string& path, const PlanarRun& run) {
  std::vector<tj::UpdateLogRow> rows;
  for (std::size_t i = 0; i < run.epochs.size(); ++i) {
    const tj::PlanarEpoch& e = run.epochs[i];
    if (e.input_only) continue;
    const char* sensor = e.kind == tj::PlanarMeasurementKind::Position ? "gnss_position"
                         : e.kind == tj::PlanarMeasurementKind::Speed ? "odometer"
                                                                       : "gyro";
    rows.push_back({e.t_s, sensor, i, &e.test, e.q_inflation > 1.0});
  }
  tj::write_update_test_log(path, rows);
}

}  // namespace georeg::pipeline
