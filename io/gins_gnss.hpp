#pragma once
// GNSS position files of the i2Nav (Wuhan University) INS/GNSS demo datasets: KF-GINS
// `GNSS-RTK.txt` and OB_GINS `GNSS_RTK.pos`. Both are machine-written, whitespace-separated text,
// one position per line, 7 columns:
//   1 GPS seconds of week [s]  2 latitude [deg]  3 longitude [deg]  4 ellipsoidal height [m]
//   5-7 1-sigma position error north, east, down [m]
// (awesome-gins-datasets calls OB_GINS' columns 5/6 "latitude/longitude std"; the values are metres,
// i.e. the same north/east sigmas.) Blank lines and lines starting with '#' or '%' are skipped.
//
// Because the files are written by programs, a malformed line means a bad file: unlike NMEA, the
// reader throws InputError naming file, line and the column it expected, instead of skipping.
//
// Time scale: GPS time of week. The files do not carry the GPS week (KF-GINS's truth.nav does);
// pass it when known, so records (and the GnssFix conversion) get absolute time. Neither tool
// handles a week rollover inside a file, so seconds of week must not decrease (equal epochs are
// accepted here; duplicate detection belongs to the time-series stage).
//
// Units: latitude/longitude stay in degrees at this edge (named *_deg, as GnssFix does); heights
// and sigmas are metres.

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/nmea.hpp"
#include "io/nmea_time.hpp"

namespace georeg::io {

/// Seconds in a GPS week.
inline constexpr double kGpsWeek_s = 604800.0;

/// One GNSS position record of a KF-GINS / OB_GINS GNSS file.
struct GinsGnssRecord {
  /// GPS seconds of week (GPS time scale, no leap seconds), in [0, 604800).
  double t_gps_sow_s = 0.0;
  /// GPS week (continuous count since 1980-01-06, no 1024 rollover) when the caller knew it.
  std::optional<int> gps_week;
  /// WGS 84 geodetic latitude/longitude in degrees, as in the file.
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  /// Ellipsoidal height (not above the geoid), metres.
  double h_m = 0.0;
  /// 1-sigma position errors along north, east and down, metres (>= 0).
  double sigma_north_m = 0.0;
  double sigma_east_m = 0.0;
  double sigma_down_m = 0.0;
  /// 1-based line in the file, for messages.
  std::size_t line = 0;
};

/// Which dataset's file: the column layout is the same today; the format labels messages and is
/// the place where a layout difference would go (and what a CLI `--format` maps onto).
enum class GinsGnssFormat { kKfGins, kObGins };

/// Parses a whole file's bytes; `name` labels errors. `gps_week` (>= 0), when given, is stored in
/// every record. Throws InputError for an empty buffer, no records, a line without exactly 7
/// numeric columns, a non-finite or out-of-range value, or seconds of week going backwards.
std::vector<GinsGnssRecord> read_gins_gnss_bytes(std::string_view bytes, const std::string& name,
                                                 GinsGnssFormat format,
                                                 std::optional<int> gps_week = std::nullopt);

/// Reads and parses a file (InputError also if it is missing or unreadable).
std::vector<GinsGnssRecord> read_gins_gnss(const std::string& path, GinsGnssFormat format,
                                           std::optional<int> gps_week = std::nullopt);

/// KF-GINS `GNSS-RTK.txt`.
inline std::vector<GinsGnssRecord> read_kfgins_gnss(const std::string& path,
                                                    std::optional<int> gps_week = std::nullopt) {
  return read_gins_gnss(path, GinsGnssFormat::kKfGins, gps_week);
}
inline std::vector<GinsGnssRecord> read_kfgins_gnss_bytes(std::string_view bytes, const std::string& name,
                                                          std::optional<int> gps_week = std::nullopt) {
  return read_gins_gnss_bytes(bytes, name, GinsGnssFormat::kKfGins, gps_week);
}

/// OB_GINS `GNSS_RTK.pos`.
inline std::vector<GinsGnssRecord> read_obgins_gnss(const std::string& path,
                                                    std::optional<int> gps_week = std::nullopt) {
  return read_gins_gnss(path, GinsGnssFormat::kObGins, gps_week);
}
inline std::vector<GinsGnssRecord> read_obgins_gnss_bytes(std::string_view bytes, const std::string& name,
                                                          std::optional<int> gps_week = std::nullopt) {
  return read_gins_gnss_bytes(bytes, name, GinsGnssFormat::kObGins, gps_week);
}

/// The record as a GnssFix (for `georeg sensors convert`): alt_hae_m = h_m, sigma_lat/lon/alt_m
/// = sigma north/east/down, valid = true (the files hold solutions only; RTK status is not in
/// them, so quality stays empty). time_of_day_s is the UTC time of day (GPS weeks start at a
/// midnight, so it needs no week). With a week, t_unix_s = gps_s_to_utc_unix(week * 604800 +
/// sow, gps_minus_utc_s) and date_known = true; without one t_unix_s stays NaN.
GnssFix to_gnss_fix(const GinsGnssRecord& record, double gps_minus_utc_s = kGpsMinusUtcSince2017_s);

/// to_gnss_fix over a series, in order.
std::vector<GnssFix> to_gnss_fixes(const std::vector<GinsGnssRecord>& records,
                                   double gps_minus_utc_s = kGpsMinusUtcSince2017_s);

}  // namespace georeg::io
