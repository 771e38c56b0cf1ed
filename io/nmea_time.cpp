#include "io/nmea_time.hpp"

namespace georeg::io {

std::int64_t days_from_civil(int year, int month, int day) {
  // H. Hinnant, "chrono-Compatible Low-Level Date Algorithms", days_from_civil: eras of 400 years
  // with March as the first month, so February's leap day falls at the end of the year.
  const std::int64_t y = static_cast<std::int64_t>(year) - (month <= 2 ? 1 : 0);
  const std::int64_t era = (y >= 0 ? y : y - 399) / 400;
  const std::int64_t yoe = y - era * 400;
  const std::int64_t mp = (month + 9) % 12;
  const std::int64_t doy = (153 * mp + 2) / 5 + day - 1;
  const std::int64_t doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  return era * 146097 + doe - 719468;
}

double utc_unix_to_gps_s(double t_unix_s, double gps_minus_utc_s) {
  return t_unix_s - kGpsEpochUnix_s + gps_minus_utc_s;
}

double gps_s_to_utc_unix(double t_gps_s, double gps_minus_utc_s) {
  return t_gps_s + kGpsEpochUnix_s - gps_minus_utc_s;
}

}  // namespace georeg::io
