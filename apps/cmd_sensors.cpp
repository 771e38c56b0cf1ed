// `georeg sensors inspect | convert | calibrate`: sensor logs through pipeline/navigation/sensor_logs.hpp
// and the sensors' own calibration through pipeline/navigation/sensor_calibration.hpp.

#include "apps/commands.hpp"

#include "io/stdin_file.hpp"
#include "pipeline/navigation/sensor_calibration.hpp"
#include "pipeline/navigation/sensor_logs.hpp"

#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace georeg::apps {

namespace {

/// "-" is standard input, which needs --format (a stream has no extension).
std::optional<io::StdinFile> stdin_if_dash(const std::string& path, const std::string& format) {
  if (path != "-") return std::nullopt;
  if (format.empty()) throw std::invalid_argument("--format: needed to read standard input ('-')");
  return std::make_optional<io::StdinFile>();
}

int inspect(const std::vector<std::string>& files, const std::string& format, const std::string& map) {
  // One file at a time: the reports of the files before a bad one are printed before its error.
  for (const std::string& path : files) {
    const auto in = stdin_if_dash(path, map.empty() ? format : "csv");
    const std::string file = in ? in->path() : path;
    std::fputs(pipeline::sensor_log_report_text(pipeline::inspect_sensor_log(file, format, map)).c_str(), stdout);
  }
  return 0;
}

int convert(const std::string& input, const std::string& out, const std::string& format, int gps_week) {
  const auto in = stdin_if_dash(input, format);
  const pipeline::GnssConversion r = pipeline::convert_gnss_log(
      in ? in->path() : input, out, format, gps_week >= 0 ? std::optional<int>(gps_week) : std::nullopt);
  std::printf("georeg sensors convert: %zu fixes from %s to %s\n", r.fixes, input.c_str(), out.c_str());
  if (r.malformed_skipped > 0) {
    std::printf("  %zu malformed sentences skipped (georeg sensors inspect lists them)\n", r.malformed_skipped);
  }
  return 0;
}

int calibrate(const pipeline::SensorCalibrationJob& job) {
  const pipeline::SensorCalibration c = pipeline::calibrate_sensors_from_files(job);
  std::printf("georeg sensors calibrate: odometer_scale %.5f +- %.5f (%zu baselines), gyro_z_offset %.5f +- %.5f rad/s,\n"
              "  GNSS speed latency %.3f +- %.3f s, GNSS position latency %.3f +- %.3f s; wrote %s\n",
              c.odometer_scale, c.odometer_scale_sigma, c.odometer_baselines, c.gyro_z_offset_rad_per_s,
              c.gyro_z_offset_rad_per_s_sigma, c.gnss_speed_latency_s, c.gnss_speed_latency_s_sigma,
              c.gnss_position_latency_s, c.gnss_position_latency_s_sigma, job.out.c_str());
  return 0;
}

}  // namespace

void add_sensors_command(CLI::App& app, Command& run) {
  CLI::App* cmd = app.add_subcommand("sensors", "Inspect and convert sensor logs (GNSS: NMEA 0183, fixes CSV)");
  cmd->require_subcommand(1);

  auto inspect_files = std::make_shared<std::vector<std::string>>();
  auto inspect_format = std::make_shared<std::string>();
  auto inspect_map = std::make_shared<std::string>();
  CLI::App* ins = cmd->add_subcommand("inspect", "Per file: rate, span, gaps, bad records, units");
  ins->add_option("files", *inspect_files, "Log files ('-': standard input, with --format or --map)")->required();
  ins->add_option("--format", *inspect_format, "nmea | csv | kfgins | obgins (default: by extension, .csv = fixes CSV)");
  ins->add_option("--map", *inspect_map, "Column map (YAML) of an IMU / odometer CSV: report its streams");
  ins->footer("Example:\n  georeg sensors inspect drive.nmea   # or: georeg sensors inspect imu.csv --map imu_map.yaml");
  ins->callback([&run, inspect_files, inspect_format, inspect_map]() {
    run = [inspect_files, inspect_format, inspect_map]() { return inspect(*inspect_files, *inspect_format, *inspect_map); };
  });

  auto in = std::make_shared<std::string>(), out = std::make_shared<std::string>(), format = std::make_shared<std::string>();
  auto week = std::make_shared<int>(-1);
  CLI::App* conv = cmd->add_subcommand("convert", "GNSS fixes to CSV: t_unix_s,lat_deg,lon_deg,alt_msl_m,alt_hae_m,quality,num_sats,hdop");
  conv->add_option("input", *in, "NMEA log or fixes CSV ('-': standard input, with --format)")->required();
  conv->add_option("--out", *out, "Fixes CSV to write")->required();
  conv->add_option("--format", *format, "nmea | csv | kfgins | obgins (default: by extension)");
  conv->add_option("--week", *week, "GPS week of kfgins / obgins seconds of week (else no date: t_unix_s empty)");
  conv->footer("Example:\n  georeg sensors convert drive.nmea --out fixes.csv");
  conv->callback([&run, in, out, format, week]() {
    run = [in, out, format, week]() { return convert(*in, *out, *format, *week); };
  });

  auto cal = std::make_shared<pipeline::SensorCalibrationJob>();
  CLI::App* calc = cmd->add_subcommand("calibrate", "Odometer scale, gyro z offset and GNSS latencies from the sensors, with sigmas");
  calc->add_option("--gnss", cal->gnss, "GNSS fix stream (comma2k19: .../GNSS/live_gnss_ublox)")->required();
  calc->add_option("--imu", cal->imu, "Gyro stream (comma2k19: .../IMU/gyro_uncalibrated or IMU/gyro)")->required();
  calc->add_option("--odo", cal->odo, "Odometer speed stream [m/s] (comma2k19: .../CAN/speed)")->required();
  calc->add_option("--out", cal->out, "calib.yaml to write")->required();
  calc->add_option("--format", cal->format, "comma2k19 (stream folders) | csv (files + column-map YAML)")->capture_default_str();
  calc->add_option("--gnss-map", cal->gnss_map, "csv: map with scalars lat, lon, height, speed, course");
  calc->add_option("--imu-map", cal->imu_map, "csv: IMU column map");
  calc->add_option("--odo-map", cal->odo_map, "csv: odometer column map");
  calc->add_option("--gyro-stream", cal->gyro_stream, "csv: yaw-rate stream of the IMU map")->capture_default_str();
  calc->add_option("--odo-stream", cal->odo_stream, "csv: speed stream of the odometer map")->capture_default_str();
  calc->add_option("--gyro-column", cal->gyro_column, "Column of the yaw-rate axis (positive clockwise from above)")->capture_default_str();
  calc->add_option("--odo-column", cal->odo_column, "Column of the speed")->capture_default_str();
  calc->footer("Example:\n  georeg sensors calibrate --gnss log/GNSS/live_gnss_ublox --imu log/IMU/gyro --odo log/CAN/speed --out calib.yaml");
  calc->callback([&run, cal]() { run = [cal]() { return calibrate(*cal); }; });
}

}  // namespace georeg::apps
