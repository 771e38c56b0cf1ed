#include "pipeline/navigation/trajectory_config.hpp"

#include "core/format.hpp"
#include "io/error.hpp"
#include "io/yaml_reader.hpp"
#include "pipeline/navigation/sensor_calibration.hpp"
#include "pipeline/navigation/sensor_streams.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

namespace georeg::pipeline {

namespace fs = std::filesystem;
namespace tj = georeg::trajectory;

namespace {

/// "a.b.c=value": sets root[a][b][c] to the YAML value.
void apply_override(YAML::Node& root, const std::string& assignment, const std::string& path) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw std::invalid_argument("--set '" + assignment + "': expected key.path=value");
  const std::string key = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("--set '" + assignment + "': bad YAML value: " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string p; std::getline(ss, p, '.');) {
    if (p.empty()) throw std::invalid_argument("--set '" + assignment + "': empty key component");
    parts.push_back(p);
  }
  // yaml-cpp nodes are handles: walking with operator[] on copies edits the tree in place.
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (next && !next.IsMap())
      throw std::invalid_argument("--set '" + assignment + "': '" + parts[i] + "' in " + path + " is not a mapping");
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
}

std::string expand_env(const std::string& text, const std::string& path) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    if (text.compare(i, 2, "${") == 0) {
      const auto end = text.find('}', i);
      if (end == std::string::npos) throw io::InputError(path, "", "unterminated ${ in '" + text + "'");
      const std::string name = text.substr(i + 2, end - i - 2);
      const char* v = std::getenv(name.c_str());
      if (!v || !*v) {
        const std::string hint = name == "GEOREG_DATA"
                                     ? " (the shared data folder: export GEOREG_DATA=/path/to/shared/data, "
                                       "or fetch it with scripts/fetch-data.sh)"
                                     : "";
        throw io::InputError(path, "", "environment variable " + name + " (used in '" + text + "') is not set" + hint);
      }
      out += v;
      i = end + 1;
    } else {
      out += text[i++];
    }
  }
  return out;
}

tj::TimeScale parse_time_scale(const std::string& s, const io::YamlReader& r, const YAML::Node& n) {
  try {
    return tj::parse_time_scale(s);
  } catch (const std::invalid_argument& e) {
    r.fail(n, "time_scale", e.what());
  }
}

/// Every key is checked before any stream is read: a typo fails fast, naming the key.
void check_keys(const io::YamlReader& r, YAML::Node& root) {
  r.keys(root, "", {"model", "data_root", "time_scale", "imu", "odometer", "gnss", "tests"});
  const YAML::Node imu = root["imu"];
  if (!imu) r.fail(root, "imu", "missing (required stream)");
  r.keys(imu, "imu", {"file", "columns", "axes", "gyro_noise_rad_per_sqrt_s", "accel_noise_mps2_per_sqrt_hz",
                      "gyro_bias_walk_rad_per_s_sqrt_s", "accel_bias_walk_mps2_sqrt_s", "gyro_bias_sigma_rad_per_s",
                      "accel_bias_sigma_mps2"});
  if (const YAML::Node odo = root["odometer"]) {
    r.keys(odo, "odometer", {"file", "columns", "stream", "sigma_mps", "scale_sigma", "interval_s", "nhc_sigma_mps",
                             "mount_sigma_rad", "zupt_sigma_mps", "use_nhc", "use_zupt"});
  }
  const YAML::Node gnss = root["gnss"];
  if (!gnss) r.fail(root, "gnss", "missing (required stream)");
  r.keys(gnss, "gnss", {"file", "columns", "sigma_m", "lever_arm_m", "lever_arm_sigma_m", "latency_s", "latency_sigma_s",
                        "outage_s"});
  if (const YAML::Node t = root["tests"]) {
    r.keys(t, "tests", {"alpha_global", "alpha_local", "power", "snooping", "system_noise_inflation",
                        "variance_components"});
    if (const YAML::Node v = t["variance_components"])
      r.keys(v, "tests.variance_components", {"window_s", "adapt", "min_redundancy", "alpha", "max_factor"});
  }
}

/// The reader with the two path roots: data files are relative to data_root (the YAML's folder
/// unless set), column maps to the YAML's folder.
struct StreamFiles {
  const io::YamlReader& r;
  const std::string& yaml_path;
  fs::path yaml_dir;
  fs::path data_root;

  std::string data_file(const YAML::Node& n, const std::string& where) const {
    const fs::path p = expand_env(r.text(n, where, "file", true), yaml_path);
    return (p.is_absolute() ? p : data_root / p).string();
  }
  std::string map_file(const YAML::Node& n, const std::string& where) const {
    const fs::path p = expand_env(r.text(n, where, "columns", true), yaml_path);
    return (p.is_absolute() ? p : yaml_dir / p).string();
  }
};

void read_imu(const StreamFiles& f, const YAML::Node& imu, TrajectoryConfig& c) {
  const io::YamlReader& r = f.r;
  tj::InsOptions& o = c.options;
  const ImuAxes axes = [&] {
    try {
      return parse_imu_axes(r.text(imu, "imu", "axes", true));
    } catch (const std::invalid_argument& e) {
      r.fail(imu["axes"], "imu.axes", e.what());
    }
  }();
  c.inputs.imu = read_imu_stream(f.data_file(imu, "imu"), f.map_file(imu, "imu"), axes);
  o.gyro_noise_rad_per_sqrt_s = r.number(imu, "imu", "gyro_noise_rad_per_sqrt_s", o.gyro_noise_rad_per_sqrt_s);
  o.accel_noise_mps2_per_sqrt_hz = r.number(imu, "imu", "accel_noise_mps2_per_sqrt_hz", o.accel_noise_mps2_per_sqrt_hz);
  o.gyro_bias_walk = r.number(imu, "imu", "gyro_bias_walk_rad_per_s_sqrt_s", o.gyro_bias_walk);
  o.accel_bias_walk = r.number(imu, "imu", "accel_bias_walk_mps2_sqrt_s", o.accel_bias_walk);
  o.initial_gyro_bias_sigma = r.number(imu, "imu", "gyro_bias_sigma_rad_per_s", o.initial_gyro_bias_sigma);
  o.initial_accel_bias_sigma = r.number(imu, "imu", "accel_bias_sigma_mps2", o.initial_accel_bias_sigma);
  c.imu_samples = c.inputs.imu.size();
  if (c.inputs.imu.empty()) r.fail(imu, "imu.file", "no IMU samples");
}

/// The odometer stream (optional: without it the odometer, NHC and ZUPT updates are off). Returns
/// the speed series as read, for the GNSS latency calibration.
tj::ScalarSeries read_odometer(const StreamFiles& f, YAML::Node& root, TrajectoryConfig& c) {
  const io::YamlReader& r = f.r;
  tj::InsOptions& o = c.options;
  tj::ScalarSeries odometer;
  if (const YAML::Node odo = root["odometer"]) {
    odometer = read_scalar_stream(f.data_file(odo, "odometer"), f.map_file(odo, "odometer"),
                                  r.text(odo, "odometer", "stream", false, "odo_speed"));
    for (std::size_t i = 0; i < odometer.size(); ++i) c.inputs.odometer.push_back({odometer.t_s[i], odometer.values[i](0)});
    o.odometer_sigma_mps = r.number(odo, "odometer", "sigma_mps", o.odometer_sigma_mps);
    o.initial_odometer_scale_sigma = r.number(odo, "odometer", "scale_sigma", o.initial_odometer_scale_sigma);
    o.odometer_interval_s = r.number(odo, "odometer", "interval_s", o.odometer_interval_s);
    o.nhc_sigma_mps = r.number(odo, "odometer", "nhc_sigma_mps", o.nhc_sigma_mps);
    o.initial_mount_sigma_rad = r.number(odo, "odometer", "mount_sigma_rad", o.initial_mount_sigma_rad);
    o.zupt_sigma_mps = r.number(odo, "odometer", "zupt_sigma_mps", o.zupt_sigma_mps);
    o.use_nhc = r.flag(odo, "odometer", "use_nhc", true);
    o.use_zupt = r.flag(odo, "odometer", "use_zupt", true);
  } else {
    o.use_odometer = o.use_nhc = o.use_zupt = false;
    o.initial_odometer_scale_sigma = o.initial_mount_sigma_rad = 0.0;
  }
  c.odometer_samples = c.inputs.odometer.size();
  return odometer;
}

/// The latency prior's sigma when `auto` cannot estimate one [s]: receivers report fixes 0-0.3 s late.
constexpr double kFallbackLatencySigmaS = 0.1;

/// GNSS latency: "auto" estimates it from the sensors (GNSS positions against odometer speed and
/// the gyro), otherwise the configured value and sigma.
void gnss_latency(const io::YamlReader& r, const YAML::Node& gnss, const std::string& latency, const GnssStream& fixes,
                  const tj::ScalarSeries& odometer, TrajectoryConfig& c) {
  tj::InsOptions& o = c.options;
  if (latency == "auto") {
    if (odometer.empty()) r.fail(gnss["latency_s"], "gnss.latency_s", "auto needs an odometer stream (GNSS positions against odometer speed)");
    // calibrate_sensors takes a clockwise (course-like) rate: minus the body-up gyro.
    tj::ScalarSeries yaw_rate;
    yaw_rate.name = "gyro_down";
    for (const auto& s : c.inputs.imu) yaw_rate.push_back(s.t_s, Eigen::Matrix<double, 1, 1>(-s.gyro.z()));
    const SensorCalibration cal = calibrate_sensors(fixes, yaw_rate, odometer);
    c.calibration = cal;
    for (const std::string& w : cal.warnings) c.warnings.push_back("gnss.latency_s auto: " + w);
    if (cal.latency_estimated) {
      o.gnss_latency_s = cal.gnss_position_latency_s;
      o.initial_gnss_latency_sigma_s = cal.gnss_position_latency_s_sigma;
      c.latency_source = "sensors (calibrate_sensors)";
    } else {
      // The prior the filter starts from instead; it still estimates the latency as a state.
      o.gnss_latency_s = 0.0;
      o.initial_gnss_latency_sigma_s = r.number(gnss, "gnss", "latency_sigma_s", kFallbackLatencySigmaS);
      c.latency_source = "prior (auto failed)";
      c.warnings.push_back(format("gnss.latency_s auto: no estimate from the sensors; the filter starts from 0 s "
                                  "+- %.3g s (gnss.latency_sigma_s) and estimates it",
                                  o.initial_gnss_latency_sigma_s));
    }
  } else {
    o.gnss_latency_s = r.as_number(gnss["latency_s"] ? gnss["latency_s"] : YAML::Node(0.0), "gnss.latency_s");
    o.initial_gnss_latency_sigma_s = r.number(gnss, "gnss", "latency_sigma_s", 0.0);
    c.latency_source = "config";
  }
}

/// The GNSS fixes, in the tangent frame at the first fix (which becomes c.origin), with their
/// lever arm, latency and outage window (relative to the first IMU sample at t_first).
void read_gnss(const StreamFiles& f, const YAML::Node& gnss, const tj::ScalarSeries& odometer, double t_first,
               TrajectoryConfig& c) {
  const io::YamlReader& r = f.r;
  tj::InsOptions& o = c.options;
  const std::string latency = r.text(gnss, "gnss", "latency_s", false, "0");
  const GnssStream fixes = read_gnss_stream(f.data_file(gnss, "gnss"), f.map_file(gnss, "gnss"), latency == "auto");
  if (fixes.t_s.empty()) r.fail(gnss, "gnss.file", "no fixes");
  const Eigen::Vector3d sigma = r.vector3(gnss, "gnss", "sigma_m", true);
  if (!(sigma.minCoeff() > 0.0)) r.fail(gnss["sigma_m"], "gnss.sigma_m", "sigmas must be > 0");
  o.gnss_lever_arm_m = r.vector3(gnss, "gnss", "lever_arm_m", true);
  o.initial_lever_arm_sigma_m = r.number(gnss, "gnss", "lever_arm_sigma_m", 0.0);
  c.origin = tj::Geodetic::from_degrees(fixes.lat_deg[0], fixes.lon_deg[0], fixes.h_m[0]);
  const tj::TangentFrame frame(c.origin);
  for (std::size_t i = 0; i < fixes.t_s.size(); ++i)
    c.inputs.gnss.push_back(
        {fixes.t_s[i], frame.from_geodetic(tj::Geodetic::from_degrees(fixes.lat_deg[i], fixes.lon_deg[i], fixes.h_m[i])), sigma});
  c.gnss_fixes = fixes.t_s.size();
  gnss_latency(r, gnss, latency, fixes, odometer, c);
  if (const YAML::Node out = gnss["outage_s"]) {
    if (!out.IsSequence() || out.size() != 2) r.fail(out, "gnss.outage_s", "expected [start, end] in seconds after the first IMU sample");
    o.gnss_outage_start_s = t_first + r.as_number(out[0], "gnss.outage_s");
    o.gnss_outage_end_s = t_first + r.as_number(out[1], "gnss.outage_s");
  }
}

/// The statistical test levels and the variance component estimation (tests.variance_components).
void read_tests(const io::YamlReader& r, YAML::Node& root, tj::InsOptions& o) {
  if (const YAML::Node t = root["tests"]) {
    o.tests.alpha_global = r.number(t, "tests", "alpha_global", o.tests.alpha_global);
    o.tests.alpha_local = r.number(t, "tests", "alpha_local", o.tests.alpha_local);
    o.tests.power = r.number(t, "tests", "power", o.tests.power);
    o.tests.snooping = r.flag(t, "tests", "snooping", o.tests.snooping);
    o.system_noise_inflation = r.number(t, "tests", "system_noise_inflation", o.system_noise_inflation);
    if (const YAML::Node v = t["variance_components"]) {
      const char* key = "tests.variance_components";
      auto& vc = o.variance_components;
      vc.enabled = true;
      vc.window_s = r.number(v, key, "window_s", vc.window_s);
      vc.adapt = r.flag(v, key, "adapt", vc.adapt);
      vc.min_redundancy = r.number(v, key, "min_redundancy", vc.min_redundancy);
      vc.alpha = r.number(v, key, "alpha", vc.alpha);
      vc.max_factor = r.number(v, key, "max_factor", vc.max_factor);
    }
  }
}

}  // namespace

TrajectoryConfig load_trajectory_config(const std::string& yaml_path, const std::vector<std::string>& overrides) {
  const io::YamlReader r(yaml_path);
  YAML::Node root = r.load("a trajectory configuration (YAML)");
  if (!root.IsMap()) throw io::InputError(yaml_path, "", "expected a mapping at the top level");
  for (const std::string& o : overrides) apply_override(root, o, yaml_path);
  check_keys(r, root);
  const YAML::Node imu = root["imu"];
  const YAML::Node gnss = root["gnss"];

  TrajectoryConfig c;
  c.path = yaml_path;
  c.model = r.text(root, "", "model", false, "ins");
  if (c.model != "ins" && c.model != "planar-straight" && c.model != "planar-circle" && c.model != "planar-kinematic")
    r.fail(root["model"], "model",
           "unknown model '" + c.model + "' (expected ins, planar-straight, planar-circle or planar-kinematic)");
  c.time_scale = parse_time_scale(r.text(root, "", "time_scale", false, "relative"), r, root);
  const fs::path yaml_dir = fs::absolute(yaml_path).parent_path();
  const fs::path data_root = root["data_root"] ? fs::path(expand_env(r.text(root, "", "data_root", true), yaml_path)) : yaml_dir;
  const StreamFiles files{r, yaml_path, yaml_dir, data_root};

  read_imu(files, imu, c);
  const double t_first = c.inputs.imu.front().t_s;
  const tj::ScalarSeries odometer = read_odometer(files, root, c);
  read_gnss(files, gnss, odometer, t_first, c);
  read_tests(r, root, c.options);
  try {
    c.options.validate();
  } catch (const std::invalid_argument& e) {
    throw io::InputError(yaml_path, "", e.what());
  }
  return c;
}

}  // namespace georeg::pipeline
