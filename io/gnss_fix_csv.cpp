#include "io/gnss_fix_csv.hpp"

#include "io/atomic_file.hpp"
#include "io/error.hpp"
#include "io/file_buffer.hpp"
#include "io/text_parse.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <map>

namespace georeg::io {

namespace {

constexpr const char* kHeader = "t_unix_s,lat_deg,lon_deg,alt_msl_m,alt_hae_m,quality,num_sats,hdop";

template <typename T>
void append_optional(std::string& out, const std::optional<T>& v) {
  out += ',';
  if (v) append_number(out, static_cast<double>(*v));
}

}  // namespace

void write_fixes_csv(const std::string& path, const std::vector<GnssFix>& fixes) {
  std::string out = std::string(kHeader) + "\n";
  for (const GnssFix& f : fixes) {
    if (f.date_known) append_number(out, f.t_unix_s);
    out += ',';
    append_number(out, f.lat_deg);
    out += ',';
    append_number(out, f.lon_deg);
    append_optional(out, f.alt_msl_m);
    append_optional(out, f.alt_hae_m);
    append_optional(out, f.quality);
    append_optional(out, f.num_sats);
    append_optional(out, f.hdop);
    out += '\n';
  }
  AtomicFile file(path);
  file.stream() << out;
  file.commit();
}

std::vector<GnssFix> read_fixes_csv(const std::string& path) {
  const std::string bytes = read_file_bytes(path, "a GNSS fixes CSV (header t_unix_s,lat_deg,lon_deg,...)");
  LineReader lines(bytes);
  std::string_view line;
  std::size_t line_no = 0;
  std::map<std::string, std::size_t> column;
  while (lines.next(line)) {  // header: first non-empty, non-comment line
    line_no = lines.line_number();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string_view> names;
    split_fields(line, names);
    for (std::size_t c = 0; c < names.size(); ++c) column[std::string(names[c])] = c;
    break;
  }
  for (const char* required : {"t_unix_s", "lat_deg", "lon_deg"}) {
    if (!column.count(required)) {
      throw InputError(path, "header (line " + std::to_string(line_no) + ")",
                       std::string("missing column '") + required + "'; expected " + kHeader);
    }
  }
  std::vector<GnssFix> fixes;
  while (lines.next(line)) {
    line_no = lines.line_number();
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string_view> fields;
    split_fields(line, fields);
    auto number = [&](const char* name, bool required) -> std::optional<double> {
      const auto it = column.find(name);
      if (it == column.end() || it->second >= fields.size() || fields[it->second].empty()) {
        if (required) throw InputError(path, "line " + std::to_string(line_no), std::string("empty ") + name);
        return std::nullopt;
      }
      const std::string_view f = fields[it->second];
      double v = 0.0;
      const auto r = std::from_chars(f.data(), f.data() + f.size(), v);
      if (r.ec != std::errc() || r.ptr != f.data() + f.size() || !std::isfinite(v)) {
        throw InputError(path, "line " + std::to_string(line_no),
                         std::string("column ") + name + ": expected a number, found '" + std::string(f) + "'");
      }
      return v;
    };
    GnssFix fix;
    fix.line = line_no;
    if (const auto t = number("t_unix_s", false)) {
      fix.t_unix_s = *t;
      fix.date_known = true;
      fix.time_of_day_s = std::fmod(*t, 86400.0);
    }
    fix.lat_deg = *number("lat_deg", true);
    fix.lon_deg = *number("lon_deg", true);
    if (std::abs(fix.lat_deg) > 90.0 || std::abs(fix.lon_deg) > 180.0) {
      throw InputError(path, "line " + std::to_string(line_no), "latitude must be within +-90 and longitude +-180 deg");
    }
    fix.alt_msl_m = number("alt_msl_m", false);
    fix.alt_hae_m = number("alt_hae_m", false);
    if (const auto q = number("quality", false)) fix.quality = static_cast<int>(*q);
    if (const auto n = number("num_sats", false)) fix.num_sats = static_cast<int>(*n);
    fix.hdop = number("hdop", false);
    fix.valid = !fix.quality || *fix.quality > 0;
    if (!fixes.empty() && fix.date_known && fixes.back().date_known && fix.t_unix_s < fixes.back().t_unix_s) {
      throw InputError(path, "line " + std::to_string(line_no), "time goes backwards (t_unix_s " +
                                                                    std::to_string(fix.t_unix_s) + " after " +
                                                                    std::to_string(fixes.back().t_unix_s) + ")");
    }
    fixes.push_back(fix);
  }
  return fixes;
}

}  // namespace georeg::io
