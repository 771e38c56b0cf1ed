#pragma once
// Time scales for GNSS fixes. NMEA 0183 carries UTC (time of day, and a date in RMC/ZDA); fixes
// are stamped in UNIX seconds on the UTC scale (POSIX: every day has 86400 s, leap seconds are not
// counted). GPS time has no leap seconds and runs ahead of UTC by the leap seconds inserted since
// 1980-01-06, which only a table or the receiver knows: it is a parameter here.

#include <cstdint>

namespace georeg::io {

/// GPS − UTC in seconds since 2017-01-01 (the last leap second so far, 18 s).
inline constexpr double kGpsMinusUtcSince2017_s = 18.0;

/// UNIX seconds of the GPS epoch 1980-01-06T00:00:00 UTC.
inline constexpr double kGpsEpochUnix_s = 315964800.0;

/// Days since 1970-01-01 of a proleptic Gregorian date (month 1..12, day 1..31), negative before.
std::int64_t days_from_civil(int year, int month, int day);

/// GPS seconds since the GPS epoch for a UTC UNIX time, with GPS − UTC = `gps_minus_utc_s`
/// (18 s for times since 2017-01-01; pass the right value for older data).
double utc_unix_to_gps_s(double t_unix_s, double gps_minus_utc_s = kGpsMinusUtcSince2017_s);

/// The inverse of utc_unix_to_gps_s with the same offset.
double gps_s_to_utc_unix(double t_gps_s, double gps_minus_utc_s = kGpsMinusUtcSince2017_s);

}  // namespace georeg::io
