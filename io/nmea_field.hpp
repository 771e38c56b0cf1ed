#pragma once
// Decoding single NMEA 0183 fields: decimal numbers, ddmm.mmmm angles with their hemisphere,
// hhmmss.ss times and ddmmyy dates. Numbers go through std::from_chars on the buffer (no
// iostreams, no locale); every decoder tells "empty" (field absent) apart from "malformed".

#include <string_view>

namespace georeg::io {

/// Result of decoding one field. `empty` is not an error: NMEA leaves unknown values blank.
enum class NmeaField { ok, empty, bad_number, out_of_range };

/// Plain decimal ("12.5", "-3", "+00", ".5"); no exponent, no "nan"/"inf", nothing trailing.
NmeaField parse_nmea_decimal(std::string_view field, double& value);
/// Non-negative integer ("07", "12").
NmeaField parse_nmea_uint(std::string_view field, int& value);

/// Latitude from "ddmm.mmmm" + 'N'/'S', in degrees: dd + mm.mmmm / 60, the minutes parsed as one
/// double so no precision is lost beyond that one division. Both fields empty gives `empty`; one
/// empty, a hemisphere other than N/S, or a non-number gives `bad_number`; minutes >= 60 or
/// |lat| > 90 gives `out_of_range`.
NmeaField parse_nmea_latitude(std::string_view value, std::string_view hemisphere, double& lat_deg);
/// Longitude from "dddmm.mmmm" + 'E'/'W' (same rules, |lon| <= 180).
NmeaField parse_nmea_longitude(std::string_view value, std::string_view hemisphere, double& lon_deg);

/// UTC time of day from "hhmmss" or "hhmmss.s..." in seconds since midnight (ss may be 60 in a
/// leap second).
NmeaField parse_nmea_time_of_day(std::string_view field, double& seconds);

/// Date from RMC's "ddmmyy". NMEA has no century: yy < 80 is 20yy, else 19yy (GPS began in 1980).
NmeaField parse_nmea_ddmmyy(std::string_view field, int& year, int& month, int& day);

/// True for a valid Gregorian calendar date (ZDA gives day, month and year as separate fields).
bool is_valid_civil_date(int year, int month, int day);

}  // namespace georeg::io
