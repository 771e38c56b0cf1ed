#include "apps/commands.hpp"

#include "io/error.hpp"
#include "io/gins_gnss.hpp"
#include "io/gnss_fix_csv.hpp"
#include "io/nmea.hpp"
#include "io/sensor_csv.hpp"
#include "pipeline/navigation/sensor_calibration.hpp"
#include "pipeline/navigation/sensor_streams.hpp"
#include "trajectory/time/time_checks.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

namespace georeg::apps {

namespace {

enum class GnssFormat { Nmea, FixesCsv, KfGins, ObGins };

/// By `--format`, else by extension: .csv = fixes CSV, anything else (.nmea .log .txt ...) = NMEA.
/// KF-GINS / OB_GINS position files only by --format (their .txt / .pos say nothing).
GnssFormat gnss_format(const std::string& path, const std::string& forced) {
  if (forced == "nmea") return GnssFormat::Nmea;
  if (forced == "csv") return GnssFormat::FixesCsv;
  if (forced == "kfgins") return GnssFormat::KfGins;
  if (forced == "obgins") return GnssFormat::ObGins;
  if (!forced.empty()) {
    throw std::invalid_argument("--format: unknown format '" + forced + "' (expected nmea, csv, kfgins or obgins)");
  }
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".csv" ? GnssFormat::FixesCsv : GnssFormat::Nmea;
}

struct GnssInput {
  std::vector<io::GnssFix> fixes;
  std::unique_ptr<io::NmeaReadResult> nmea;  // counters and warnings, for NMEA input
};

/// `gps_week`: the week of KF-GINS / OB_GINS seconds of week (the files do not hold it); without
/// it their fixes keep the UTC time of day but no date.
GnssInput read_gnss(const std::string& path, GnssFormat format, std::optional<int> gps_week = std::nullopt) {
  GnssInput in;
  if (format == GnssFormat::FixesCsv) {
    in.fixes = io::read_fixes_csv(path);
  } else if (format == GnssFormat::KfGins || format == GnssFormat::ObGins) {
    const auto f = format == GnssFormat::KfGins ? io::GinsGnssFormat::kKfGins : io::GinsGnssFormat::kObGins;
    in.fixes = io::to_gnss_fixes(io::read_gins_gnss(path, f, gps_week));
  } else {
    in.nmea = std::make_unique<io::NmeaReadResult>(io::read_nmea(path));
    in.fixes = in.nmea->fixes;
  }
  return in;
}

void print_nmea_faults(const io::NmeaCounters& c) {
  std::printf("  records: %zu lines, %zu sentences, %zu used; skipped: %zu bad checksum, %zu interrupted, "
              "%zu bad syntax, %zu bad field count, %zu bad number, %zu out of range, %zu without time; "
              "%zu without checksum (accepted), %zu proprietary and %zu unsupported (ignored), %zu non-NMEA lines, "
              "%zu NUL bytes, %zu invalid fixes dropped\n",
              c.lines, c.sentences, c.used, c.bad_checksum, c.interrupted, c.bad_syntax, c.bad_field_count,
              c.bad_number, c.out_of_range, c.no_time, c.missing_checksum, c.proprietary, c.unsupported,
              c.non_nmea_lines, c.nul_bytes, c.invalid_fixes_dropped);
}

/// A sensor CSV read through its column map: per stream, samples, rate, span, gaps, NaN dropped.
void inspect_mapped_csv(const std::string& path, const std::string& map) {
  const io::SensorCsvData data = io::read_sensor_csv(path, io::load_sensor_csv_map(map));
  std::printf("%s: %zu rows, time scale %s, %zu NaN samples dropped (map %s)\n", path.c_str(), data.rows,
              data.time_scale.c_str(), data.nan_dropped, map.c_str());
  for (const io::SensorStream& s : data.streams) {
    const trajectory::TimeCheckReport r = trajectory::check_times(s.t_s, s.name);
    std::printf("  %s [%s]: %s\n", s.name.c_str(), s.unit.c_str(), r.brief_report().c_str());
  }
}

int inspect(const std::vector<std::string>& files, const std::string& forced, const std::string& map) {
  for (const std::string& path : files) {
    if (!map.empty()) {
      inspect_mapped_csv(path, map);
      continue;
    }
    const GnssFormat format = gnss_format(path, forced);
    const GnssInput in = read_gnss(path, format);
    static const char* kNames[] = {"NMEA 0183", "fixes CSV", "KF-GINS GNSS", "OB_GINS GNSS"};
    std::printf("%s: GNSS fixes (%s), units: latitude/longitude deg WGS 84, heights m, time UTC\n", path.c_str(),
                kNames[static_cast<int>(format)]);
    // Dated fixes are checked on UTC UNIX time; a log without dates (no RMC/ZDA, or seconds of
    // week without the week) on its UTC time of day.
    std::vector<double> t, time_of_day;
    std::size_t undated = 0;
    for (const io::GnssFix& f : in.fixes) {
      time_of_day.push_back(f.time_of_day_s);
      if (f.date_known) {
        t.push_back(f.t_unix_s);
      } else {
        ++undated;
      }
    }
    const bool dated = !t.empty();
    const trajectory::TimeCheckReport report =
        dated ? trajectory::check_times(t, "fixes", trajectory::TimeScale::Unix)
              : trajectory::check_times(time_of_day, "fixes (UTC time of day)", trajectory::TimeScale::Relative);
    std::printf("  %zu fixes (%zu without a date)\n", in.fixes.size(), undated);
    if (!in.fixes.empty()) std::printf("  %s\n", report.brief_report().c_str());
    for (const trajectory::TimeGap& g : report.gaps) {
      std::printf("  gap after fix %zu: %.3f s (%.3f .. %.3f)\n", g.index, g.length_s, g.start_s, g.end_s);
    }
    if (in.nmea) {
      print_nmea_faults(in.nmea->counters);
      // The first few say what kind of damage the file has; the counters above say how much.
      constexpr std::size_t kShown = 10;
      const auto& w = in.nmea->warnings;
      for (std::size_t k = 0; k < std::min(w.size(), kShown); ++k) std::printf("  warning: %s\n", w[k].c_str());
      const std::size_t more = w.size() + in.nmea->counters.warnings_dropped - std::min(w.size(), kShown);
      if (more > 0) std::printf("  (%zu more warnings)\n", more);
    }
  }
  return 0;
}

int convert(const std::string& input, const std::string& out, const std::string& forced, int gps_week) {
  const GnssInput in =
      read_gnss(input, gnss_format(input, forced), gps_week >= 0 ? std::optional<int>(gps_week) : std::nullopt);
  if (in.fixes.empty()) throw io::InputError(input, "", "no GNSS fix with a position to convert");
  io::write_fixes_csv(out, in.fixes);
  std::printf("georeg sensors convert: %zu fixes from %s to %s\n", in.fixes.size(), input.c_str(), out.c_str());
  if (in.nmea) {
    const io::NmeaCounters& c = in.nmea->counters;
    const std::size_t skipped = c.bad_checksum + c.interrupted + c.bad_syntax + c.bad_field_count + c.bad_number +
                                c.out_of_range + c.no_time;
    if (skipped > 0) std::printf("  %zu malformed sentences skipped (georeg sensors inspect lists them)\n", skipped);
  }
  return 0;
}

struct CalibrateArgs {
  std::string gnss, imu, odo, out, format = "comma2k19";
  std::string gnss_map, imu_map, odo_map;  // --format csv: column maps (examples/comma2k19_*.yaml)
  std::string gyro_stream = "gyro_z", odo_stream = "odo_speed";
  std::size_t gyro_column = 2;  // comma2k19 device frame forward-right-down: the down axis
  std::size_t odo_column = 0;
};

/// The stream `name` of a mapped CSV as a scalar series (SI units, as the map converted them).
int calibrate(const CalibrateArgs& a) {
  pipeline::GnssStream gnss;
  trajectory::ScalarSeries gyro, odo;
  if (a.format == "comma2k19") {
    gnss = pipeline::read_comma2k19_gnss(a.gnss);
    gyro = pipeline::read_comma2k19_scalar(a.imu, a.gyro_column, "gyro_z");
    odo = pipeline::read_comma2k19_scalar(a.odo, a.odo_column, "odometer_speed");
  } else if (a.format == "csv") {
    if (a.gnss_map.empty() || a.imu_map.empty() || a.odo_map.empty()) {
      throw std::invalid_argument("--format csv needs --gnss-map, --imu-map and --odo-map (see examples/)");
    }
    gnss = pipeline::read_gnss_stream(a.gnss, a.gnss_map, true);
    gyro = pipeline::read_scalar_stream(a.imu, a.imu_map, a.gyro_stream);
    odo = pipeline::read_scalar_stream(a.odo, a.odo_map, a.odo_stream);
  } else {
    throw std::invalid_argument("--format: unknown format '" + a.format + "' (expected comma2k19 or csv)");
  }
  const pipeline::SensorCalibration c = pipeline::calibrate_sensors(gnss, gyro, odo);
  pipeline::write_calibration_yaml(a.out, c);
  std::printf("georeg sensors calibrate: odometer_scale %.5f +- %.5f (%zu baselines), gyro_z_offset %.5f +- %.5f rad/s,\n"
              "  GNSS speed latency %.3f +- %.3f s, GNSS position latency %.3f +- %.3f s; wrote %s\n",
              c.odometer_scale, c.odometer_scale_sigma, c.odometer_baselines, c.gyro_z_offset_rad_per_s,
              c.gyro_z_offset_rad_per_s_sigma, c.gnss_speed_latency_s, c.gnss_speed_latency_s_sigma,
              c.gnss_position_latency_s, c.gnss_position_latency_s_sigma, a.out.c_str());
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
  ins->add_option("files", *inspect_files, "Log files")->required();
  ins->add_option("--format", *inspect_format, "nmea | csv | kfgins | obgins (default: by extension, .csv = fixes CSV)");
  ins->add_option("--map", *inspect_map, "Column map (YAML) of an IMU / odometer CSV: report its streams");
  ins->callback([&run, inspect_files, inspect_format, inspect_map]() {
    run = [inspect_files, inspect_format, inspect_map]() { return inspect(*inspect_files, *inspect_format, *inspect_map); };
  });

  auto in = std::make_shared<std::string>(), out = std::make_shared<std::string>(), format = std::make_shared<std::string>();
  auto week = std::make_shared<int>(-1);
  CLI::App* conv = cmd->add_subcommand("convert", "GNSS fixes to CSV: t_unix_s,lat_deg,lon_deg,alt_msl_m,alt_hae_m,quality,num_sats,hdop");
  conv->add_option("input", *in, "NMEA log or fixes CSV")->required();
  conv->add_option("--out", *out, "Fixes CSV to write")->required();
  conv->add_option("--format", *format, "nmea | csv | kfgins | obgins (default: by extension)");
  conv->add_option("--week", *week, "GPS week of kfgins / obgins seconds of week (else no date: t_unix_s empty)");
  conv->callback([&run, in, out, format, week]() {
    run = [in, out, format, week]() { return convert(*in, *out, *format, *week); };
  });

  auto cal = std::make_shared<CalibrateArgs>();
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
  calc->callback([&run, cal]() { run = [cal]() { return calibrate(*cal); }; });
}

}  // namespace georeg::apps
