#include "pipeline/navigation/sensor_logs.hpp"

#include "core/enum_names.hpp"
#include "core/format.hpp"
#include "io/error.hpp"
#include "io/gins_gnss.hpp"
#include "io/gnss_fix_csv.hpp"
#include "io/sensor_csv.hpp"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

namespace georeg::pipeline {

namespace {

constexpr EnumName<GnssLogFormat> kGnssLogFormatNames[] = {
    {GnssLogFormat::Nmea, "nmea"},
    {GnssLogFormat::FixesCsv, "csv"},
    {GnssLogFormat::KfGins, "kfgins"},
    {GnssLogFormat::ObGins, "obgins"},
};

constexpr EnumName<GnssLogFormat> kGnssLogDisplayNames[] = {
    {GnssLogFormat::Nmea, "NMEA 0183"},
    {GnssLogFormat::FixesCsv, "fixes CSV"},
    {GnssLogFormat::KfGins, "KF-GINS GNSS"},
    {GnssLogFormat::ObGins, "OB_GINS GNSS"},
};

GnssLogInspection inspect_gnss(GnssLog log) {
  GnssLogInspection r;
  r.format = log.format;
  r.fixes = log.fixes.size();
  // Dated fixes are checked on UTC UNIX time; a log without dates (no RMC/ZDA, or seconds of
  // week without the week) on its UTC time of day.
  std::vector<double> t, time_of_day;
  for (const io::GnssFix& f : log.fixes) {
    time_of_day.push_back(f.time_of_day_s);
    if (f.date_known) {
      t.push_back(f.t_unix_s);
    } else {
      ++r.undated;
    }
  }
  r.times = !t.empty()
                ? trajectory::check_times(t, "fixes", trajectory::TimeScale::Unix)
                : trajectory::check_times(time_of_day, "fixes (UTC time of day)", trajectory::TimeScale::Relative);
  if (log.nmea) {
    r.nmea = log.nmea->counters;
    r.warnings = std::move(log.nmea->warnings);
  }
  return r;
}

SensorCsvInspection inspect_mapped_csv(const std::string& path, const std::string& map) {
  const io::SensorCsvData data = io::read_sensor_csv(path, io::load_sensor_csv_map(map));
  SensorCsvInspection r;
  r.map = map;
  r.time_scale = data.time_scale;
  r.rows = data.rows;
  r.nan_dropped = data.nan_dropped;
  for (const io::SensorStream& s : data.streams) {
    r.streams.push_back({s.name, s.unit, trajectory::check_times(s.t_s, s.name)});
  }
  return r;
}

void append_nmea_faults(std::string& out, const io::NmeaCounters& c) {
  out += format("  records: %zu lines, %zu sentences, %zu used; skipped: %zu bad checksum, %zu interrupted, "
          "%zu bad syntax, %zu bad field count, %zu bad number, %zu out of range, %zu without time; "
          "%zu without checksum (accepted), %zu proprietary and %zu unsupported (ignored), %zu non-NMEA lines, "
          "%zu NUL bytes, %zu invalid fixes dropped\n",
          c.lines, c.sentences, c.used, c.bad_checksum, c.interrupted, c.bad_syntax, c.bad_field_count, c.bad_number,
          c.out_of_range, c.no_time, c.missing_checksum, c.proprietary, c.unsupported, c.non_nmea_lines, c.nul_bytes,
          c.invalid_fixes_dropped);
}

}  // namespace

const char* to_string(GnssLogFormat format) { return enum_name(kGnssLogFormatNames, format); }
const char* display_name(GnssLogFormat format) { return enum_name(kGnssLogDisplayNames, format); }

GnssLogFormat gnss_log_format(const std::string& path, const std::string& forced) {
  if (!forced.empty()) {
    // Exact names, unlike parse_enum: the CLI has always been case-sensitive here.
    for (const EnumName<GnssLogFormat>& entry : kGnssLogFormatNames) {
      if (forced == entry.name) return entry.value;
    }
    throw std::invalid_argument("--format: unknown format '" + forced + "' (expected " +
                                enum_choices(kGnssLogFormatNames) + ")");
  }
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".csv" ? GnssLogFormat::FixesCsv : GnssLogFormat::Nmea;
}

GnssLog read_gnss_log(const std::string& path, GnssLogFormat format, std::optional<int> gps_week) {
  GnssLog log;
  log.format = format;
  if (format == GnssLogFormat::FixesCsv) {
    log.fixes = io::read_fixes_csv(path);
  } else if (format == GnssLogFormat::KfGins || format == GnssLogFormat::ObGins) {
    const auto f = format == GnssLogFormat::KfGins ? io::GinsGnssFormat::kKfGins : io::GinsGnssFormat::kObGins;
    log.fixes = io::to_gnss_fixes(io::read_gins_gnss(path, f, gps_week));
  } else {
    log.nmea = io::read_nmea(path);
    log.fixes = std::move(log.nmea->fixes);
    log.nmea->fixes.clear();
  }
  return log;
}

SensorLogReport inspect_sensor_log(const std::string& path, const std::string& format, const std::string& map) {
  SensorLogReport report;
  report.path = path;
  if (!map.empty()) {
    report.csv = inspect_mapped_csv(path, map);
  } else {
    report.gnss = inspect_gnss(read_gnss_log(path, gnss_log_format(path, format)));
  }
  return report;
}

std::string sensor_log_report_text(const SensorLogReport& report) {
  std::string out;
  const char* path = report.path.c_str();
  if (report.csv) {
    const SensorCsvInspection& c = *report.csv;
    out += format("%s: %zu rows, time scale %s, %zu NaN samples dropped (map %s)\n", path, c.rows,
            c.time_scale.c_str(), c.nan_dropped, c.map.c_str());
    for (const SensorCsvInspection::Stream& s : c.streams) {
      out += format("  %s [%s]: %s\n", s.name.c_str(), s.unit.c_str(), s.times.brief_report().c_str());
    }
    return out;
  }
  if (!report.gnss) return out;
  const GnssLogInspection& g = *report.gnss;
  out += format("%s: GNSS fixes (%s), units: latitude/longitude deg WGS 84, heights m, time UTC\n", path,
          display_name(g.format));
  out += format("  %zu fixes (%zu without a date)\n", g.fixes, g.undated);
  if (g.fixes > 0) out += format("  %s\n", g.times.brief_report().c_str());
  for (const trajectory::TimeGap& gap : g.times.gaps) {
    out += format("  gap after fix %zu: %.3f s (%.3f .. %.3f)\n", gap.index, gap.length_s, gap.start_s, gap.end_s);
  }
  if (g.nmea) {
    append_nmea_faults(out, *g.nmea);
    // The first few say what kind of damage the file has; the counters above say how much.
    constexpr std::size_t kShown = 10;
    const std::size_t shown = std::min(g.warnings.size(), kShown);
    for (std::size_t k = 0; k < shown; ++k) out += format("  warning: %s\n", g.warnings[k].c_str());
    const std::size_t more = g.warnings.size() + g.nmea->warnings_dropped - shown;
    if (more > 0) out += format("  (%zu more warnings)\n", more);
  }
  return out;
}

GnssConversion convert_gnss_log(const std::string& input, const std::string& out, const std::string& format,
                                std::optional<int> gps_week) {
  const GnssLog log = read_gnss_log(input, gnss_log_format(input, format), gps_week);
  if (log.fixes.empty()) throw io::InputError(input, "", "no GNSS fix with a position to convert");
  io::write_fixes_csv(out, log.fixes);
  GnssConversion r;
  r.fixes = log.fixes.size();
  if (log.nmea) {
    const io::NmeaCounters& c = log.nmea->counters;
    r.malformed_skipped =
        c.bad_checksum + c.interrupted + c.bad_syntax + c.bad_field_count + c.bad_number + c.out_of_range + c.no_time;
  }
  return r;
}

}  // namespace georeg::pipeline
