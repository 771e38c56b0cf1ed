#include "pipeline/navigation/sensor_calibration.hpp"

#include "core/constants.hpp"
#include "io/atomic_file.hpp"
#include "trajectory/calibration/baseline_calibration.hpp"
#include "trajectory/geodesy/geodesy.hpp"
#include "trajectory/time/latency.hpp"
#include "io/npy.hpp"
#include "pipeline/navigation/sensor_streams.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace georeg::pipeline {

namespace tj = trajectory;

SensorCalibration calibrate_sensors(const GnssStream& gnss, const tj::ScalarSeries& yaw_rate_radps,
                                    const tj::ScalarSeries& odometer_speed_mps) {
  const std::size_t n = gnss.t_s.size();
  if (n < 20) throw std::invalid_argument("gnss: need at least 20 fixes, got " + std::to_string(n));
  const tj::EnuFrame frame(tj::Geodetic::from_degrees(gnss.lat_deg[0], gnss.lon_deg[0], gnss.h_m[0]));
  std::vector<Eigen::Vector2d> en(n);
  std::vector<double> course_rad(n);
  for (std::size_t i = 0; i < n; ++i) {
    const tj::Enu p = frame.from_geodetic(tj::Geodetic::from_degrees(gnss.lat_deg[i], gnss.lon_deg[i], gnss.h_m[i]));
    en[i] = p.enu_m.head<2>();
    course_rad[i] = gnss.course_deg[i] * kPi / 180.0;
  }
  SensorCalibration c;
  const tj::CalibrationEstimate scale = tj::odometer_scale_from_gnss(gnss.t_s, en, odometer_speed_mps, 100.0, 10.0);
  c.odometer_scale = scale.value;
  c.odometer_scale_sigma = scale.sigma_mean;
  c.odometer_baselines = scale.baselines();
  const tj::CalibrationEstimate gyro = tj::gyro_z_offset_from_gnss(gnss.t_s, course_rad, yaw_rate_radps, 10.0);
  c.gyro_z_offset_rad_per_s = gyro.value;
  c.gyro_z_offset_rad_per_s_sigma = gyro.sigma_mean;

  // Both speeds agree at rest, so no offset is fitted; the scale absorbs the odometer's.
  tj::LatencyOptions opt;
  opt.fit_offset = false;
  // The streams share one clock, so the GNSS series take the odometer's time scale.
  const tj::ScalarSeries doppler =
      tj::make_scalar_series("gnss_doppler_speed", odometer_speed_mps.time_scale, gnss.t_s, gnss.speed_mps);
  const tj::LatencyResult speed = tj::estimate_latency(doppler, odometer_speed_mps, opt);
  // Central differences over +-k fixes (k = 5: 1 s at 10 Hz) keep the time of the middle fix.
  constexpr std::size_t k = 5;
  tj::ScalarSeries from_positions;
  from_positions.name = "gnss_position_speed";
  from_positions.time_scale = odometer_speed_mps.time_scale;
  for (std::size_t i = k; i + k < n; ++i) {
    const double v = (en[i + k] - en[i - k]).norm() / (gnss.t_s[i + k] - gnss.t_s[i - k]);
    from_positions.push_back(gnss.t_s[i], Eigen::Matrix<double, 1, 1>(v));
  }
  const tj::LatencyResult position = tj::estimate_latency(from_positions, odometer_speed_mps, opt);
  if (!speed.converged || !position.converged) {
    throw std::invalid_argument("gnss: latency against the odometer did not converge (" +
                                (speed.converged ? position.termination : speed.termination) + ")");
  }
  c.gnss_speed_latency_s = speed.tau_s;
  c.gnss_speed_latency_s_sigma = speed.sigma_s;
  c.gnss_position_latency_s = position.tau_s;
  c.gnss_position_latency_s_sigma = position.sigma_s;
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
  if (!job.out.empty()) write_calibration_yaml(job.out, c);
  return c;
}

}  // namespace georeg::pipeline
