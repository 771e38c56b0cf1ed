#pragma once
// NMEA 0183 reader: GGA, RMC, GNS, GLL, ZDA, GST, GSA and VTG sentences from any talker (GP, GN,
// GL, GA, GB, BD, IN, ...) assembled into one GnssFix per epoch. Real logs are messy, so a bad
// sentence is counted and skipped with a `file:line: reason` warning and never stops the read.
//
// Time scale: NMEA carries UTC. A fix has its UTC time of day always and, once a date is known
// (RMC or ZDA), `t_unix_s` = UNIX seconds on the UTC scale (POSIX days of 86400 s). Convert to GPS
// time with utc_unix_to_gps_s (nmea_time.hpp), whose GPS − UTC offset is a parameter (18 s since
// 2017). Dates follow the sentences: no week-rollover re-dating of old receivers' dates (gpsd does
// that; we report what the receiver said, and the receiver's date is visible in the fix).
//
// Units: latitude/longitude stay in degrees at this edge (a fix is an edge record, named *_deg),
// heights and sigmas in metres, speed in m/s, course in degrees from true north.

#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/nmea_time.hpp"

namespace georeg::io {

/// One epoch: every decoded sentence with the same UTC time of day, merged. Optional members are
/// empty when no sentence of the epoch carried the value (NMEA leaves unknown fields blank).
struct GnssFix {
  /// UTC UNIX seconds; NaN while no date is known (no RMC/ZDA yet). Check `date_known`.
  double t_unix_s = std::numeric_limits<double>::quiet_NaN();
  /// UTC seconds since midnight, as in the sentences (fraction kept).
  double time_of_day_s = 0.0;
  bool date_known = false;

  /// WGS 84 geodetic position in degrees, full sentence precision (dd + mm.mmmm / 60). Position
  /// priority within an epoch: GGA/GNS, then RMC, then GLL (GGA carries the height with it).
  double lat_deg = 0.0;
  double lon_deg = 0.0;
  /// Height above mean sea level (the geoid) from GGA/GNS, metres.
  std::optional<double> alt_msl_m;
  /// Geoid separation N (ellipsoid − geoid) from GGA/GNS, metres.
  std::optional<double> geoid_sep_m;
  /// Ellipsoidal height = alt_msl_m + geoid_sep_m, present only when both are.
  std::optional<double> alt_hae_m;

  /// GGA fix quality: 0 invalid, 1 GPS, 2 DGPS, 3 PPS, 4 RTK fixed, 5 RTK float, 6 dead
  /// reckoning, 7 manual, 8 simulation.
  std::optional<int> quality;
  /// Satellites used (GGA/GNS).
  std::optional<int> num_sats;
  /// Dilutions of precision: HDOP from GGA/GNS (else GSA), PDOP and VDOP from GSA.
  std::optional<double> hdop;
  std::optional<double> vdop;
  std::optional<double> pdop;
  /// GSA fix type: 1 no fix, 2 2-D, 3 3-D.
  std::optional<int> fix_type;

  /// GST: 1-sigma errors in metres of latitude, longitude and altitude, the RMS of the range
  /// residuals, and the error ellipse (semi-major / semi-minor axis in metres, orientation of the
  /// semi-major axis in degrees from true north).
  std::optional<double> sigma_lat_m;
  std::optional<double> sigma_lon_m;
  std::optional<double> sigma_alt_m;
  std::optional<double> range_rms_m;
  std::optional<double> ellipse_major_m;
  std::optional<double> ellipse_minor_m;
  std::optional<double> ellipse_orient_deg;

  /// Speed over ground (m/s) and course over ground (degrees from true north), RMC or VTG.
  std::optional<double> speed_mps;
  std::optional<double> course_deg;

  /// RMC/GLL status 'A' (valid) or 'V' (receiver warning).
  std::optional<char> status;
  /// NMEA 2.3+ mode indicator of RMC/GLL/VTG ('A' autonomous, 'D' differential, 'E' dead
  /// reckoning, 'F'/'R' RTK float/fixed, 'N' not valid, ...), or GNS's first (GPS) mode letter.
  std::optional<char> mode;
  /// The receiver's own verdict: GGA/GNS quality > 0 when given, else RMC/GLL status 'A'.
  bool valid = false;

  /// Talker of the sentence that gave the position ("GP", "GN", ...).
  std::string talker;
  /// 1-based line of the first sentence of the epoch, for messages.
  std::size_t line = 0;
};

/// Reader options. Defaults suit georeferencing: invalid fixes dropped, checksums optional.
struct NmeaReadOptions {
  /// Reject sentences without "*hh" (counted as missing_checksum either way).
  bool require_checksum = false;
  /// Keep epochs whose receiver said the position is invalid (GGA quality 0, RMC status 'V');
  /// their `valid` is false. Off by default: such positions are often 0/0 or stale.
  bool keep_invalid_fixes = false;
  /// At most this many warnings are kept; the rest are only counted (warnings_dropped).
  std::size_t max_warnings = 100;
};

/// What happened to every line and sentence. Each skipped sentence lands in exactly one
/// fault counter.
struct NmeaCounters {
  std::size_t lines = 0;             ///< physical lines (LF, CRLF or lone CR)
  std::size_t sentences = 0;         ///< sentence candidates (text from a '$' or '!')
  std::size_t used = 0;              ///< sentences decoded into an epoch
  std::size_t missing_checksum = 0;  ///< no "*hh"; accepted unless require_checksum
  std::size_t bad_checksum = 0;      ///< "*hh" wrong: skipped
  std::size_t interrupted = 0;       ///< cut off by another sentence (packet collision): skipped
  std::size_t bad_syntax = 0;        ///< non-printable byte, bad "*hh" syntax or bad address: skipped
  std::size_t bad_field_count = 0;   ///< field count outside the type's known versions: skipped
  std::size_t bad_number = 0;        ///< non-numeric field, bad hemisphere letter, bad time/date: skipped
  std::size_t out_of_range = 0;      ///< |lat| > 90, |lon| > 180, minutes >= 60, bad clock/calendar: skipped
  std::size_t no_time = 0;           ///< timed sentence with empty time, or GSA/VTG before any epoch: skipped
  std::size_t proprietary = 0;       ///< $P... sentences: ignored
  std::size_t unsupported = 0;       ///< other well-formed types (GSV, HDT, TXT, ...): ignored
  std::size_t non_nmea_lines = 0;    ///< lines without any sentence (junk, '#' comments, blank)
  std::size_t nul_bytes = 0;         ///< NUL bytes anywhere in the input
  std::size_t android_wrapped = 0;   ///< lines unwrapped from Android's "NMEA,<sentence>,<ms>"
  std::size_t day_rollovers = 0;     ///< midnight crossings that advanced the date
  std::size_t epochs_without_position = 0;  ///< epochs (e.g. ZDA only, empty GGA) not emitted
  std::size_t invalid_fixes_dropped = 0;    ///< epochs the receiver marked invalid, not emitted
  std::size_t warnings_dropped = 0;  ///< warnings beyond max_warnings
};

struct NmeaReadResult {
  std::vector<GnssFix> fixes;  ///< in file order
  NmeaCounters counters;
  std::vector<std::string> warnings;  ///< "file:line: reason", the first max_warnings
};

/// Parses a whole NMEA byte stream; `name` labels warnings and errors. Never throws for a bad
/// sentence; throws InputError only when `bytes` holds no usable NMEA sentence at all.
NmeaReadResult parse_nmea_bytes(std::string_view bytes, const std::string& name,
                                const NmeaReadOptions& options = {});

/// Reads and parses a file (InputError if it cannot be read, is empty or holds no NMEA).
NmeaReadResult read_nmea(const std::string& path, const NmeaReadOptions& options = {});

}  // namespace georeg::io
