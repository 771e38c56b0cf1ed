#include "io/gins_gnss.hpp"

#include "io/error.hpp"
#include "io/file_buffer.hpp"
#include "io/text_parse.hpp"

#include <array>
#include <cmath>

namespace georeg::io {

namespace {

// One table for both formats: their layouts are identical, so a second copy could only drift.
constexpr std::size_t kColumns = 7;
constexpr std::array<const char*, kColumns> kColumnNames = {
    "t_gps_sow_s", "lat_deg", "lon_deg", "h_m", "sigma_north_m", "sigma_east_m", "sigma_down_m"};

const char* format_label(GinsGnssFormat format) {
  switch (format) {
    case GinsGnssFormat::kKfGins: return "a KF-GINS GNSS file";
    case GinsGnssFormat::kObGins: return "an OB_GINS GNSS file";
  }
  return "a GINS GNSS file";
}

std::string expected_text(GinsGnssFormat format) {
  std::string s = std::string(format_label(format)) + " (7 whitespace-separated columns:";
  for (const char* c : kColumnNames) s += std::string(" ") + c;
  return s + ")";
}

std::string column_label(std::size_t index) {
  return "column " + std::to_string(index + 1) + " (" + kColumnNames[index] + ")";
}

std::string line_label(std::size_t line) { return "line " + std::to_string(line); }

// Skipped without complaint: the demo files have none, but '#'/'%' are the comment marks of the
// neighbouring formats (RTKLIB .pos, KF-GINS outputs) and a hand-added note must not break a read.
bool is_comment_or_blank(std::string_view line) {
  const std::size_t first = line.find_first_not_of(" \t");
  return first == std::string_view::npos || line[first] == '#' || line[first] == '%';
}

}  // namespace

std::vector<GinsGnssRecord> read_gins_gnss_bytes(std::string_view bytes, const std::string& name,
                                                 GinsGnssFormat format, std::optional<int> gps_week) {
  require_non_empty(bytes, name, format_label(format));
  if (gps_week && *gps_week < 0) {
    throw InputError(name, "", "GPS week must be >= 0, got " + std::to_string(*gps_week));
  }
  std::vector<GinsGnssRecord> records;
  records.reserve(count_lines(bytes));
  LineReader lines(bytes);
  std::string_view line;
  std::vector<std::string_view> tokens;
  std::array<double, kColumns> v{};
  while (lines.next(line)) {
    if (is_comment_or_blank(line)) continue;
    const std::size_t line_no = lines.line_number();
    split_tokens(line, tokens);
    if (tokens.size() < kColumns) {
      throw InputError(name, line_label(line_no),
                       "missing " + column_label(tokens.size()) + "; expected " + expected_text(format) +
                           ", found " + std::to_string(tokens.size()) + " columns");
    }
    if (tokens.size() > kColumns) {
      throw InputError(name, line_label(line_no),
                       "unexpected column " + std::to_string(kColumns + 1) + " " + quoted(tokens[kColumns]) +
                           "; expected " + expected_text(format));
    }
    for (std::size_t c = 0; c < kColumns; ++c) {
      // NaN/inf are refused too: no writer of these files emits them, so they mean corruption.
      if (!parse_double(tokens[c], v[c]) || !std::isfinite(v[c])) {
        throw InputError(name, line_label(line_no),
                         column_label(c) + ": expected a finite number, found " + quoted(tokens[c]));
      }
    }
    GinsGnssRecord r;
    r.t_gps_sow_s = v[0];
    r.gps_week = gps_week;
    r.lat_deg = v[1];
    r.lon_deg = v[2];
    r.h_m = v[3];
    r.sigma_north_m = v[4];
    r.sigma_east_m = v[5];
    r.sigma_down_m = v[6];
    r.line = line_no;
    if (!(r.t_gps_sow_s >= 0.0 && r.t_gps_sow_s < kGpsWeek_s)) {
      throw InputError(name, line_label(line_no), column_label(0) + ": expected seconds of week in [0, 604800)");
    }
    if (std::abs(r.lat_deg) > 90.0) throw InputError(name, line_label(line_no), column_label(1) + ": expected |latitude| <= 90 deg");
    if (std::abs(r.lon_deg) > 180.0) throw InputError(name, line_label(line_no), column_label(2) + ": expected |longitude| <= 180 deg");
    for (std::size_t c = 4; c < kColumns; ++c) {
      if (v[c] < 0.0) throw InputError(name, line_label(line_no), column_label(c) + ": expected a sigma >= 0 m");
    }
    if (!records.empty() && r.t_gps_sow_s < records.back().t_gps_sow_s) {
      std::string previous;
      append_number(previous, records.back().t_gps_sow_s);  // shortest text, as the file wrote it
      throw InputError(name, line_label(line_no),
                       "time goes backwards: " + column_label(0) + " " + std::string(tokens[0]) + " < " + previous +
                           " of line " + std::to_string(records.back().line) +
                           " (a week rollover inside one file is not supported)");
    }
    records.push_back(r);
  }
  if (records.empty()) {
    throw InputError(name, "", "no records (only blank or comment lines); expected " + expected_text(format));
  }
  return records;
}

std::vector<GinsGnssRecord> read_gins_gnss(const std::string& path, GinsGnssFormat format,
                                           std::optional<int> gps_week) {
  const std::string bytes = read_file_bytes(path, format_label(format));
  return read_gins_gnss_bytes(bytes, path, format, gps_week);
}

GnssFix to_gnss_fix(const GinsGnssRecord& record, double gps_minus_utc_s) {
  GnssFix fix;
  // GPS weeks begin at 00:00 GPS time on a Sunday, so the UTC time of day follows from the
  // seconds of week and the leap seconds alone; the +86400 keeps fmod's result non-negative.
  fix.time_of_day_s = std::fmod(std::fmod(record.t_gps_sow_s - gps_minus_utc_s, 86400.0) + 86400.0, 86400.0);
  if (record.gps_week) {
    fix.t_unix_s = gps_s_to_utc_unix(*record.gps_week * kGpsWeek_s + record.t_gps_sow_s, gps_minus_utc_s);
    fix.date_known = true;
  }
  fix.lat_deg = record.lat_deg;
  fix.lon_deg = record.lon_deg;
  fix.alt_hae_m = record.h_m;
  fix.sigma_lat_m = record.sigma_north_m;
  fix.sigma_lon_m = record.sigma_east_m;
  fix.sigma_alt_m = record.sigma_down_m;
  fix.valid = true;
  fix.line = record.line;
  return fix;
}

std::vector<GnssFix> to_gnss_fixes(const std::vector<GinsGnssRecord>& records, double gps_minus_utc_s) {
  std::vector<GnssFix> fixes;
  fixes.reserve(records.size());
  for (const GinsGnssRecord& r : records) fixes.push_back(to_gnss_fix(r, gps_minus_utc_s));
  return fixes;
}

}  // namespace georeg::io
