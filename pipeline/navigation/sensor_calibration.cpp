#include "pipeline/navigation/sensor_calibration.hpp"

#include "core/constants.hpp"
#include "io/atomic_file.hpp"
#include "trajectory/calibration/baseline_calibration.hpp"
#include "trajectory/geodesy/geodesy.hpp"
#include "trajectory/time/latency.hpp"
#include "io/npy.hpp"
#include "pipeline/navigation/sensor_streams.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace georeg::pipeline {

namespace tj = trajectory;

namespace {

/// Median of the positive steps of `t` [s] (0 for fewer than two samples).
double median_step(const std::vector<double>& t) {
  std::vector<double> dt;
  for (std::size_t i = 1; i < t.size(); ++i) {
    if (t[i] > t[i - 1]) dt.push_back(t[i] - t[i - 1]);
  }
  if (dt.empty()) return 0.0;
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  return dt[dt.size() / 2];
}

/// Steps i -> i + 1 that no vehicle drives: across an outage (over 3 median intervals), or farther
/// from the distance the Doppler speeds give than kJumpM (a displaced or multipath fix).
std::vector<bool> unusable_steps(const GnssStream& gnss, const std::vector<Eigen::Vector2d>& en) {
  constexpr double kJumpM = 3.0;
  const double typical = median_step(gnss.t_s);
  std::vector<bool> bad(en.size(), false);
  for (std::size_t i = 0; i + 1 < en.size(); ++i) {
    const double dt = gnss.t_s[i + 1] - gnss.t_s[i];
    const double doppler_m = 0.5 * (gnss.speed_mps[i] + gnss.speed_mps[i + 1]) * dt;
    const bool gap = !(dt > 0.0) || dt > 3.0 * typical;
    bad[i] = gap || std::abs((en[i + 1] - en[i]).norm() - doppler_m) > kJumpM;
  }
  return bad;
}

/// GNSS speeds from positions by central differences over +-k fixes (k = 5: 1 s at 10 Hz, the
/// time of the middle fix), only over windows of usable steps.
tj::ScalarSeries position_speeds(const GnssStream& gnss, const std::vector<Eigen::Vector2d>& en, tj::TimeScale scale) {
  constexpr std::size_t k = 5;
  const std::vector<bool> bad = unusable_steps(gnss, en);
  tj::ScalarSeries out;
  out.name = "gnss_position_speed";
  out.time_scale = scale;
  const std::size_t n = en.size();
  for (std::size_t i = k; i + k < n; ++i) {
    if (std::any_of(bad.begin() + static_cast<std::ptrdiff_t>(i - k), bad.begin() + static_cast<std::ptrdiff_t>(i + k),
                    [](bool b) { return b; }))
      continue;
    const double v = (en[i + k] - en[i - k]).norm() / (gnss.t_s[i + k] - gnss.t_s[i - k]);
    out.push_back(gnss.t_s[i], Eigen::Matrix<double, 1, 1>(v));
  }
  return out;
}

/// One latency estimate, or a warning naming the series and why.
bool estimate_one_latency(const tj::ScalarSeries& gnss_speed, const tj::ScalarSeries& odometer,
                          const tj::LatencyOptions& opt, double& tau, double& sigma, std::vector<std::string>& warnings) {
  try {
    const tj::LatencyResult r = tj::estimate_latency(gnss_speed, odometer, opt);
    if (r.converged) {
      tau = r.tau_s;
      sigma = r.sigma_s;
      return true;
    }
    warnings.push_back("gnss latency (" + gnss_speed.name + " against the odometer) did not converge: " + r.termination);
  } catch (const std::invalid_argument& e) {
    warnings.push_back("gnss latency (" + gnss_speed.name + " against the odometer): " + e.what());
  }
  return false;
}

}  // namespace

SensorCalibration calibrate_sensors(const GnssStream& gnss, const tj::ScalarSeries& yaw_rate_radps,
                                    const tj::ScalarSeries& odometer_speed_mps) {
  SensorCalibration c;
  const std::size_t n = gnss.t_s.size();
  if (n < 20) {
    c.warnings.push_back("gnss: need at least 20 fixes to calibrate, got " + std::to_string(n));
    return c;
  }
  const tj::EnuFrame frame(tj::Geodetic::from_degrees(gnss.lat_deg[0], gnss.lon_deg[0], gnss.h_m[0]));
  std::vector<Eigen::Vector2d> en(n);
  std::vector<double> course_rad(n);
  for (std::size_t i = 0; i < n; ++i) {
    const tj::Enu p = frame.from_geodetic(tj::Geodetic::from_degrees(gnss.lat_deg[i], gnss.lon_deg[i], gnss.h_m[i]));
    en[i] = p.enu_m.head<2>();
    course_rad[i] = gnss.course_deg[i] * kPi / 180.0;
  }
  try {
    const tj::CalibrationEstimate scale = tj::odometer_scale_from_gnss(gnss.t_s, en, odometer_speed_mps, 100.0, 10.0);
    c.odometer_scale = scale.value;
    c.odometer_scale_sigma = scale.sigma_mean;
    c.odometer_baselines = scale.baselines();
    c.odometer_scale_estimated = true;
  } catch (const std::invalid_argument& e) {
    c.warnings.push_back(std::string("odometer scale: ") + e.what());
  }
  try {
    const tj::CalibrationEstimate gyro = tj::gyro_z_offset_from_gnss(gnss.t_s, course_rad, yaw_rate_radps, 10.0);
    c.gyro_z_offset_rad_per_s = gyro.value;
    c.gyro_z_offset_rad_per_s_sigma = gyro.sigma_mean;
    c.gyro_offset_estimated = true;
  } catch (const std::invalid_argument& e) {
    c.warnings.push_back(std::string("gyro z offset: ") + e.what());
  }

  // Both speeds agree at rest, so no offset is fitted; the scale absorbs the odometer's. The
  // streams share one clock, so the GNSS series take the odometer's time scale.
  tj::LatencyOptions opt;
  opt.fit_offset = false;
  opt.max_gap_s = 1.0;
  // Over spans split by an outage the fit converges slowly (residuals at the spans' ends move in
  // and out of reach of the shifted odometer), so it gets more than the default iterations.
  opt.max_iterations = 200;
  const tj::ScalarSeries doppler =
      tj::make_scalar_series("gnss_doppler_speed", odometer_speed_mps.time_scale, gnss.t_s, gnss.speed_mps);
  const tj::ScalarSeries from_positions = position_speeds(gnss, en, odometer_speed_mps.time_scale);
  const bool speed_ok = estimate_one_latency(doppler, odometer_speed_mps, opt, c.gnss_speed_latency_s,
                                             c.gnss_speed_latency_s_sigma, c.warnings);
  const bool position_ok = estimate_one_latency(from_positions, odometer_speed_mps, opt, c.gnss_position_latency_s,
                                                c.gnss_position_latency_s_sigma, c.warnings);
  c.latency_estimated = speed_ok && position_ok;
  if (!c.latency_estimated) {
    c.gnss_speed_latency_s = c.gnss_speed_latency_s_sigma = 0.0;
    c.gnss_position_latency_s = c.gnss_position_latency_s_sigma = 0.0;
  }
  return c;
}

GnssStream read_comma2k19_gnss(const std::string& dir) {
  const tj::NpyArray v = tj::read_npy(dir + "/value");
  const std::vector<double> t = tj::read_npy(dir + "/t").column();
  if (v.cols() < 6 || v.rows() != t.size()) {
    throw std::invalid_argument(dir + ": expected a u-blox fix stream (value N x 6: lat, lon, speed, utc_ms, "
                                "altitude, bearing; t N)");
  }
  GnssStream g;
  g.t_s = t;
  for (std::size_t i = 0; i < v.rows(); ++i) {
    g.lat_deg.push_back(v.at(i, 0));
    g.lon_deg.push_back(v.at(i, 1));
    g.speed_mps.push_back(v.at(i, 2));
    g.h_m.push_back(v.at(i, 4));
    g.course_deg.push_back(v.at(i, 5));
  }
  return g;
}

tj::ScalarSeries read_comma2k19_scalar(const std::string& dir, std::size_t column, const std::string& name) {
  const tj::NpyArray v = tj::read_npy(dir + "/value");
  const std::vector<double> t = tj::read_npy(dir + "/t").column();
  if (column >= v.cols() || v.rows() != t.size()) {
    throw std::invalid_argument(dir + ": expected a stream with at least " + std::to_string(column + 1) +
                                " value columns and one time per row");
  }
  return tj::make_scalar_series(name, tj::TimeScale::DeviceBoot, t, v.column(column));
}

void write_calibration_yaml(const std::string& path, const SensorCalibration& c) {
  io::AtomicFile file(path);
  auto& o = file.stream();
  char buf[96];
  auto key = [&](const char* name, double value, double sigma) {
    std::snprintf(buf, sizeof buf, "%s: %.9g\n%s_sigma: %.3g\n", name, value, name, sigma);
    o << buf;
  };
  o << "# georeg sensors calibrate: estimated from the sensors alone; *_sigma = 1-sigma of the estimate\n";
  key("odometer_scale", c.odometer_scale, c.odometer_scale_sigma);
  key("gyro_z_offset_rad_per_s", c.gyro_z_offset_rad_per_s, c.gyro_z_offset_rad_per_s_sigma);
  key("gnss_speed_latency_s", c.gnss_speed_latency_s, c.gnss_speed_latency_s_sigma);
  key("gnss_position_latency_s", c.gnss_position_latency_s, c.gnss_position_latency_s_sigma);
  o << "odometer_baselines: " << c.odometer_baselines << "\n";
  file.commit();
}

void SensorCalibrationJob::validate() const {
  if (format == "csv") {
    if (gnss_map.empty() || imu_map.empty() || odo_map.empty()) {
      throw std::invalid_argument("--format csv needs --gnss-map, --imu-map and --odo-map (see examples/)");
    }
  } else if (format != "comma2k19") {
    throw std::invalid_argument("--format: unknown format '" + format + "' (expected comma2k19 or csv)");
  }
}

SensorCalibration calibrate_sensors_from_files(const SensorCalibrationJob& job) {
  job.validate();
  GnssStream gnss;
  tj::ScalarSeries gyro, odo;
  if (job.format == "comma2k19") {
    gnss = read_comma2k19_gnss(job.gnss);
    gyro = read_comma2k19_scalar(job.imu, job.gyro_column, "gyro_z");
    odo = read_comma2k19_scalar(job.odo, job.odo_column, "odometer_speed");
  } else {
    gnss = read_gnss_stream(job.gnss, job.gnss_map, true);
    gyro = read_scalar_stream(job.imu, job.imu_map, job.gyro_stream);
    odo = read_scalar_stream(job.odo, job.odo_map, job.odo_stream);
  }
  const SensorCalibration c = calibrate_sensors(gnss, gyro, odo);
  if (!c.complete()) {
    // Asked for by name, a calibration that cannot be made is an error, not a default.
    std::string why;
    for (const std::string& w : c.warnings) why += (why.empty() ? "" : "; ") + w;
    throw std::invalid_argument(why);
  }
  if (!job.out.empty()) write_calibration_yaml(job.out, c);
  return c;
}

}  // namespace georeg::pipeline
