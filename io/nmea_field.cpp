#include "io/nmea_field.hpp"

#include <charconv>

namespace georeg::io {
namespace {

bool is_digit(char c) { return c >= '0' && c <= '9'; }

bool all_digits(std::string_view s) {
  for (char c : s) {
    if (!is_digit(c)) return false;
  }
  return !s.empty();
}

// Unsigned decimal "123", "12.5", ".5", "5." -> value; anything else (sign, exponent) -> false.
bool parse_unsigned_decimal(std::string_view s, double& value) {
  bool digit = false;
  bool dot = false;
  for (char c : s) {
    if (is_digit(c)) {
      digit = true;
    } else if (c == '.' && !dot) {
      dot = true;
    } else {
      return false;
    }
  }
  if (!digit) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value, std::chars_format::fixed);
  return ec == std::errc() && ptr == s.data() + s.size();
}

int two_digits(std::string_view s, std::size_t at) { return (s[at] - '0') * 10 + (s[at + 1] - '0'); }

NmeaField parse_angle(std::string_view value, std::string_view hemisphere, char positive, char negative,
                      double max_deg, double& deg) {
  if (value.empty() && hemisphere.empty()) return NmeaField::empty;
  if (value.empty() || hemisphere.size() != 1) return NmeaField::bad_number;
  const char h = hemisphere[0];
  if (h != positive && h != negative) return NmeaField::bad_number;
  // The last two integer digits are the minutes; all integer digits before them the degrees.
  const std::size_t dot = value.find('.');
  const std::size_t int_len = dot == std::string_view::npos ? value.size() : dot;
  if (int_len < 3 || int_len > 5) return NmeaField::bad_number;
  const std::string_view degrees_text = value.substr(0, int_len - 2);
  if (!all_digits(degrees_text)) return NmeaField::bad_number;
  double minutes = 0.0;
  if (!parse_unsigned_decimal(value.substr(int_len - 2), minutes)) return NmeaField::bad_number;
  int degrees = 0;
  for (char c : degrees_text) degrees = degrees * 10 + (c - '0');
  if (minutes >= 60.0) return NmeaField::out_of_range;
  const double d = degrees + minutes / 60.0;
  if (d > max_deg) return NmeaField::out_of_range;
  deg = h == negative ? -d : d;
  return NmeaField::ok;
}

}  // namespace

NmeaField parse_nmea_decimal(std::string_view field, double& value) {
  if (field.empty()) return NmeaField::empty;
  bool negative = false;
  if (field[0] == '+' || field[0] == '-') {
    negative = field[0] == '-';
    field.remove_prefix(1);
  }
  if (!parse_unsigned_decimal(field, value)) return NmeaField::bad_number;
  if (negative) value = -value;
  return NmeaField::ok;
}

NmeaField parse_nmea_uint(std::string_view field, int& value) {
  if (field.empty()) return NmeaField::empty;
  if (!all_digits(field) || field.size() > 9) return NmeaField::bad_number;
  value = 0;
  for (char c : field) value = value * 10 + (c - '0');
  return NmeaField::ok;
}

NmeaField parse_nmea_latitude(std::string_view value, std::string_view hemisphere, double& lat_deg) {
  return parse_angle(value, hemisphere, 'N', 'S', 90.0, lat_deg);
}

NmeaField parse_nmea_longitude(std::string_view value, std::string_view hemisphere, double& lon_deg) {
  return parse_angle(value, hemisphere, 'E', 'W', 180.0, lon_deg);
}

NmeaField parse_nmea_time_of_day(std::string_view field, double& seconds) {
  if (field.empty()) return NmeaField::empty;
  if (field.size() < 6 || !all_digits(field.substr(0, 6))) return NmeaField::bad_number;
  double fraction = 0.0;
  if (field.size() > 6) {
    // ".sss": parsed on its own so that whole seconds stay exact integers in the sum.
    if (field[6] != '.' || (field.size() > 7 && !all_digits(field.substr(7)))) return NmeaField::bad_number;
    if (field.size() > 7 && !parse_unsigned_decimal(field.substr(6), fraction)) return NmeaField::bad_number;
  }
  const int hh = two_digits(field, 0);
  const int mm = two_digits(field, 2);
  const int ss = two_digits(field, 4);
  if (hh > 23 || mm > 59 || ss > 60) return NmeaField::out_of_range;
  seconds = hh * 3600.0 + mm * 60.0 + ss + fraction;
  return NmeaField::ok;
}

NmeaField parse_nmea_ddmmyy(std::string_view field, int& year, int& month, int& day) {
  if (field.empty()) return NmeaField::empty;
  if (field.size() != 6 || !all_digits(field)) return NmeaField::bad_number;
  const int dd = two_digits(field, 0);
  const int mo = two_digits(field, 2);
  const int yy = two_digits(field, 4);
  const int yyyy = yy < 80 ? 2000 + yy : 1900 + yy;
  if (!is_valid_civil_date(yyyy, mo, dd)) return NmeaField::out_of_range;
  year = yyyy;
  month = mo;
  day = dd;
  return NmeaField::ok;
}

bool is_valid_civil_date(int year, int month, int day) {
  if (month < 1 || month > 12 || day < 1) return false;
  static constexpr int kDays[12] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  const int limit = kDays[month - 1] + (month == 2 && leap ? 1 : 0);
  return day <= limit;
}

}  // namespace georeg::io
