#pragma once
// `georeg sensors inspect` and `georeg sensors convert` as calls: read a GNSS log (NMEA 0183, fixes
// CSV, KF-GINS / OB_GINS position files) or a sensor CSV through its column map, and report what
// its time stamps and records say (rate, span, gaps, skipped sentences), or convert its fixes to a
// fixes CSV (io/gnss_fix_csv.hpp). Faults are reported, never repaired (trajectory/time/time_checks.hpp).
//
// Units: latitude/longitude deg WGS 84, heights m, GNSS time UTC; sensor CSV streams in SI on the
// map's time scale.

#include "io/nmea.hpp"
#include "trajectory/time/time_checks.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace georeg::pipeline {

enum class GnssLogFormat { Nmea, FixesCsv, KfGins, ObGins };
const char* to_string(GnssLogFormat format);  ///< "nmea", "csv", "kfgins", "obgins"
/// What the report calls it: "NMEA 0183", "fixes CSV", "KF-GINS GNSS", "OB_GINS GNSS".
const char* display_name(GnssLogFormat format);

/// The format `forced` names exactly (to_string's names), else, when `forced` is empty, by the
/// extension of `path`: .csv (any case) = fixes CSV, anything else (.nmea .log .txt ...) = NMEA.
/// KF-GINS / OB_GINS files only by name, as their .txt / .pos say nothing. Throws
/// std::invalid_argument "--format: unknown format ..." for any other name.
GnssLogFormat gnss_log_format(const std::string& path, const std::string& forced);

/// The fixes of a GNSS log and, for NMEA, what the reader counted and warned about.
struct GnssLog {
  GnssLogFormat format = GnssLogFormat::Nmea;
  std::vector<io::GnssFix> fixes;
  std::optional<io::NmeaReadResult> nmea;  ///< NMEA only (its fixes are moved into `fixes`)
};

/// Reads `path` in `format`. `gps_week`: the week of KF-GINS / OB_GINS seconds of week (the files
/// do not hold it); without it their fixes keep the UTC time of day but no date. Throws
/// io::InputError naming the file when it cannot be read or holds no record of the format.
GnssLog read_gnss_log(const std::string& path, GnssLogFormat format, std::optional<int> gps_week = std::nullopt);

/// A GNSS log: its fixes' time checks and, for NMEA, the reader's fault counters and warnings.
struct GnssLogInspection {
  GnssLogFormat format = GnssLogFormat::Nmea;
  std::size_t fixes = 0;
  std::size_t undated = 0;  ///< fixes without a date (no RMC/ZDA yet, or seconds of week without the week)
  /// On UTC UNIX time when any fix is dated, else on the UTC time of day (stream "fixes (UTC time of day)").
  trajectory::TimeCheckReport times;
  std::optional<io::NmeaCounters> nmea;  ///< NMEA only
  std::vector<std::string> warnings;     ///< the NMEA reader's "file:line: reason", the first it kept
};

/// A sensor CSV read through its column map: rows, NaN samples dropped, and each stream's time checks.
struct SensorCsvInspection {
  std::string map;         ///< the column map (YAML) it was read with
  std::string time_scale;  ///< the map's label of the time scale
  std::size_t rows = 0, nan_dropped = 0;
  struct Stream {
    std::string name, unit;  ///< unit: SI, as the map converted the column
    trajectory::TimeCheckReport times;
  };
  std::vector<Stream> streams;
};

/// One file inspected: exactly one of `gnss` and `csv` is set.
struct SensorLogReport {
  std::string path;
  std::optional<GnssLogInspection> gnss;
  std::optional<SensorCsvInspection> csv;
};

/// Inspects one file: with a column map `map` (non-empty) as a sensor CSV, else as a GNSS log in
/// the format gnss_log_format(path, format) gives. Throws what gnss_log_format, read_gnss_log and
/// the sensor CSV reader throw (io::InputError naming the file, std::invalid_argument for a bad format).
SensorLogReport inspect_sensor_log(const std::string& path, const std::string& format, const std::string& map);

/// The report as `georeg sensors inspect` prints it: a title line, then indented detail lines
/// (at most 10 NMEA warnings, with a count of the rest); ends with a newline.
std::string sensor_log_report_text(const SensorLogReport& report);

struct GnssConversion {
  std::size_t fixes = 0;              ///< fixes written
  std::size_t malformed_skipped = 0;  ///< NMEA sentences skipped as damaged (0 for other formats)
};

/// Reads the GNSS log `input` (format as gnss_log_format(input, format); `gps_week` as
/// read_gnss_log) and writes its fixes to the fixes CSV `out`. Throws io::InputError naming
/// `input` when it holds no fix with a position (nothing is written then).
GnssConversion convert_gnss_log(const std::string& input, const std::string& out, const std::string& format,
                                std::optional<int> gps_week = std::nullopt);

}  // namespace georeg::pipeline
