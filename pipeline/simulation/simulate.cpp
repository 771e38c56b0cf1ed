#include "pipeline/simulation/simulate.hpp"

#include "core/constants.hpp"
#include "io/atomic_file.hpp"
#include "io/error.hpp"
#include "io/text_parse.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <system_error>

namespace georeg::simulation {

void SimulationOptions::validate() const {
  path.validate();
  imu.validate();
  odometer.validate();
  gnss.validate();
}

SimulatedDrive simulate_drive(const SimulationOptions& options) {
  options.validate();
  const ReferencePath path(options.path);
  SimulatedDrive drive;
  drive.options = options;
  drive.imu = simulate_imu(path, options.imu, options.seed);
  drive.odometer = simulate_odometer(path, options.odometer, options.seed);
  drive.gnss = simulate_gnss(path, options.gnss, options.seed);

  DriveTruth& truth = drive.truth;
  truth.position_t.name = "truth_position";
  truth.velocity_t.name = "truth_velocity";
  truth.q_t_body.name = "truth_attitude";
  truth.distance_m.name = "truth_distance";
  for (double t : drive.imu.gyro_radps.t_s) {  // the IMU sample times
    const PathState x = path.state_at(t);
    truth.position_t.push_back(t, x.p_t);
    truth.velocity_t.push_back(t, x.v_t);
    truth.q_t_body.push_back(t, x.q_t_body);
    truth.distance_m.push_back(t, Eigen::Matrix<double, 1, 1>(x.distance_m));
  }
  return drive;
}

namespace {

constexpr std::size_t kFlushBytes = 1 << 20;

/// A CSV written row by row through an AtomicFile, buffered.
class CsvWriter {
 public:
  CsvWriter(const std::string& path, const char* header) : file_(path) { buffer_ = std::string(header) + "\n"; }
  void row(std::initializer_list<double> values) {
    bool first = true;
    for (double v : values) {
      if (!first) buffer_ += ',';
      io::append_number(buffer_, v);
      first = false;
    }
    buffer_ += '\n';
    if (buffer_.size() > kFlushBytes) flush();
  }
  void commit() {
    flush();
    file_.commit();
  }

 private:
  void flush() {
    file_.stream().write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }
  io::AtomicFile file_;
  std::string buffer_;
};

void append_vector(std::string& out, const Eigen::Vector3d& v) {
  out += '[';
  for (int i = 0; i < 3; ++i) {
    if (i) out += ", ";
    io::append_number(out, v(i));
  }
  out += ']';
}

void append_matrix(std::string& out, const Eigen::Matrix3d& m) {
  out += '[';
  for (int r = 0; r < 3; ++r) {
    if (r) out += ", ";
    append_vector(out, m.row(r).transpose());
  }
  out += ']';
}

void append_key(std::string& out, const char* indent_key, double value) {
  out += indent_key;
  out += ": ";
  io::append_number(out, value);
  out += '\n';
}

void write_constants(const std::string& path, const SimulatedDrive& d) {
  const SimulationOptions& o = d.options;
  std::string y = "# georeg simulated drive: the constants of the truth (SI units; t = ENU tangent frame at origin)\n";
  y += std::string("shape: ") + to_string(o.path.shape) + "\n";
  append_key(y, "seed", static_cast<double>(o.seed));
  append_key(y, "path_seed", static_cast<double>(o.path.seed));
  append_key(y, "duration_s", o.path.duration_s);
  y += "origin:\n";
  append_key(y, "  lat_deg", o.path.origin.lat_rad * kDegPerRad);
  append_key(y, "  lon_deg", o.path.origin.lon_rad * kDegPerRad);
  append_key(y, "  height_m", o.path.origin.height_m);
  y += "imu:   # measured = bias(t) + (I + M) true + noise; M rows = sensor axes x, y, z\n";
  append_key(y, "  rate_hz", d.imu.rate_hz);
  y += "  gyro_scale_misalignment: ";
  append_matrix(y, d.imu.gyro_errors.scale_misalignment);
  y += "\n  accel_scale_misalignment: ";
  append_matrix(y, d.imu.accel_errors.scale_misalignment);
  y += "\n  gyro_bias_initial_radps: ";
  append_vector(y, d.imu.gyro_errors.bias.values.front());
  y += "\n  accel_bias_initial_mps2: ";
  append_vector(y, d.imu.accel_errors.bias.values.front());
  y += "\nodometer:   # measured = (1 + scale_error) true + noise\n";
  append_key(y, "  rate_hz", o.odometer.rate_hz);
  append_key(y, "  scale_error", d.odometer.scale_error);
  append_key(y, "  noise_sigma_mps", o.odometer.noise_sigma_mps);
  y += "  lever_arm_body_m: ";
  append_vector(y, d.odometer.lever_arm_body);
  y += "\ngnss:\n";
  append_key(y, "  rate_hz", o.gnss.rate_hz);
  append_key(y, "  sigma_h_m", d.gnss.sigma_h_m);
  append_key(y, "  sigma_v_m", d.gnss.sigma_v_m);
  append_key(y, "  gm_sigma_h_m", o.gnss.gm_sigma_h_m);
  append_key(y, "  gm_sigma_v_m", o.gnss.gm_sigma_v_m);
  append_key(y, "  gm_correlation_s", o.gnss.gm_correlation_s);
  append_key(y, "  latency_s", d.gnss.latency_s);
  y += "  lever_arm_body_m: ";
  append_vector(y, d.gnss.lever_arm_body);
  y += "\n  outages_s: [";
  for (std::size_t i = 0; i < o.gnss.outages.size(); ++i) {
    y += i ? ", [" : "[";
    io::append_number(y, o.gnss.outages[i].start_s);
    y += ", ";
    io::append_number(y, o.gnss.outages[i].end_s);
    y += ']';
  }
  y += "]\n  outlier_indices: [";
  for (std::size_t i = 0; i < d.gnss.outlier_indices.size(); ++i) {
    if (i) y += ", ";
    io::append_number(y, static_cast<std::int64_t>(d.gnss.outlier_indices[i]));
  }
  y += "]\n  outlier_offsets_t_m: [";
  for (std::size_t i = 0; i < d.gnss.outlier_offsets_t.size(); ++i) {
    if (i) y += ", ";
    append_vector(y, d.gnss.outlier_offsets_t[i]);
  }
  y += "]\n";
  io::AtomicFile file(path);
  file.stream() << y;
  file.commit();
}

}  // namespace

void write_simulated_drive(const std::string& dir, const SimulatedDrive& d) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw io::InputError(dir, "", "cannot create the output directory: " + ec.message());
  const std::filesystem::path base(dir);
  const trajectory::TangentFrame frame(d.options.path.origin);

  CsvWriter imu((base / "imu.csv").string(),
                "t_s,gyro_x_radps,gyro_y_radps,gyro_z_radps,accel_x_mps2,accel_y_mps2,accel_z_mps2");
  for (std::size_t k = 0; k < d.imu.gyro_radps.size(); ++k) {
    const Eigen::Vector3d& w = d.imu.gyro_radps.values[k];
    const Eigen::Vector3d& f = d.imu.accel_mps2.values[k];
    imu.row({d.imu.gyro_radps.t_s[k], w.x(), w.y(), w.z(), f.x(), f.y(), f.z()});
  }

  CsvWriter odo((base / "odometer.csv").string(), "t_s,speed_mps");
  for (std::size_t k = 0; k < d.odometer.speed_mps.size(); ++k)
    odo.row({d.odometer.speed_mps.t_s[k], d.odometer.speed_mps.values[k](0)});

  CsvWriter gnss((base / "gnss.csv").string(), "t_s,lat_deg,lon_deg,height_m,east_m,north_m,up_m,sigma_h_m,sigma_v_m");
  for (std::size_t k = 0; k < d.gnss.antenna_t.size(); ++k) {
    const trajectory::Geodetic& g = d.gnss.antenna_geodetic.values[k];
    const Eigen::Vector3d& p = d.gnss.antenna_t.values[k];
    gnss.row({d.gnss.antenna_t.t_s[k], g.lat_rad * kDegPerRad, g.lon_rad * kDegPerRad, g.height_m, p.x(), p.y(), p.z(),
              d.gnss.sigma_h_m, d.gnss.sigma_v_m});
  }

  CsvWriter truth((base / "truth.csv").string(),
                  "t_s,east_m,north_m,up_m,vel_east_mps,vel_north_mps,vel_up_mps,q_w,q_x,q_y,q_z,lat_deg,lon_deg,"
                  "height_m,roll_rad,pitch_rad,heading_rad,distance_m,gyro_bias_x_radps,gyro_bias_y_radps,"
                  "gyro_bias_z_radps,accel_bias_x_mps2,accel_bias_y_mps2,accel_bias_z_mps2");
  const DriveTruth& tr = d.truth;
  for (std::size_t k = 0; k < tr.position_t.size(); ++k) {
    const Eigen::Vector3d& p = tr.position_t.values[k];
    const Eigen::Vector3d& v = tr.velocity_t.values[k];
    const Eigen::Quaterniond& q = tr.q_t_body.values[k];
    const trajectory::Geodetic g = frame.to_geodetic(p);
    // Local-level attitude: C_enu_b = R_enu_t C_tb = Rz(yaw) Ry(-pitch) Rx(roll) (FLU body).
    const Eigen::Matrix3d C = frame.R_enu_t(p) * q.toRotationMatrix();
    const double pitch = std::asin(std::clamp(C(2, 0), -1.0, 1.0)), roll = std::atan2(C(2, 1), C(2, 2));
    double heading = kPi / 2.0 - std::atan2(C(1, 0), C(0, 0));  // azimuth, clockwise from north
    if (heading < 0.0) heading += 2.0 * kPi;
    const Eigen::Vector3d& bg = d.imu.gyro_errors.bias.values[k];
    const Eigen::Vector3d& ba = d.imu.accel_errors.bias.values[k];
    truth.row({tr.position_t.t_s[k], p.x(), p.y(), p.z(), v.x(), v.y(), v.z(), q.w(), q.x(), q.y(), q.z(),
               g.lat_rad * kDegPerRad, g.lon_rad * kDegPerRad, g.height_m, roll, pitch, heading,
               tr.distance_m.values[k](0), bg.x(), bg.y(), bg.z(), ba.x(), ba.y(), ba.z()});
  }

  write_constants((base / "truth_constants.yaml").string(), d);
  imu.commit();
  odo.commit();
  gnss.commit();
  truth.commit();
}

}  // namespace georeg::simulation
