#include "pipeline/las_info.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string_view>

namespace georeg::pipeline {

namespace {

/// Length of the well-formed UTF-8 sequence starting at s[i] (RFC 3629: no overlong forms, no
/// surrogates, nothing above U+10FFFF), 0 if none starts there.
std::size_t utf8_sequence_length(std::string_view s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = byte(i);
  if (c < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (c >= 0xC2 && c <= 0xDF) {
    n = 2;
  } else if (c >= 0xE0 && c <= 0xEF) {
    n = 3;
    if (c == 0xE0) lo = 0xA0;
    if (c == 0xED) hi = 0x9F;
  } else if (c >= 0xF0 && c <= 0xF4) {
    n = 4;
    if (c == 0xF0) lo = 0x90;
    if (c == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + n > s.size() || byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (byte(i + k) < 0x80 || byte(i + k) > 0xBF) return 0;
  }
  return n;
}

/// `s` with every byte that starts no well-formed UTF-8 sequence replaced by U+FFFD (as
/// nlohmann::json's error_handler_t::replace does); `first_bad` = index of the first such byte.
std::string valid_utf8(std::string_view s, std::size_t* first_bad = nullptr) {
  std::string out;
  out.reserve(s.size());
  bool bad = false;
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8_sequence_length(s, i);
    if (n == 0) {
      if (!bad && first_bad) *first_bad = i;
      bad = true;
      out += "\xEF\xBF\xBD";
      ++i;
    } else {
      out.append(s.substr(i, n));
      i += n;
    }
  }
  return out;
}

void check_utf8(const std::string& field, std::string_view text, std::vector<std::string>& warnings) {
  std::size_t first_bad = text.size();
  valid_utf8(text, &first_bad);
  if (first_bad < text.size()) {
    warnings.push_back(field + " is not valid UTF-8 (first bad byte at index " + std::to_string(first_bad) +
                       "): shown as stored in text, with U+FFFD for each bad byte in JSON");
  }
}

void check_vlr_texts(const char* list_name, const std::vector<io::LasVlr>& list, std::vector<std::string>& warnings) {
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string field = std::string(list_name) + "[" + std::to_string(k) + "].";
    check_utf8(field + "user_id", list[k].user_id, warnings);
    check_utf8(field + "description", list[k].description, warnings);
  }
}

std::string fmt(double v, int digits = 3) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string fmt_g(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

nlohmann::json vlr_json(const std::vector<io::LasVlr>& list) {
  nlohmann::json a = nlohmann::json::array();
  for (const io::LasVlr& v : list) {
    a.push_back({{"user_id", valid_utf8(v.user_id)}, {"record_id", v.record_id},
                 {"description", valid_utf8(v.description)}, {"length", v.payload.size()}});
  }
  return a;
}

void vlrs_text(std::ostream& out, const char* title, const std::vector<io::LasVlr>& list) {
  out << title << " (" << list.size() << ")\n";
  for (const io::LasVlr& v : list) {
    out << "  " << v.user_id << " " << v.record_id << "  '" << v.description << "'  " << v.payload.size() << " bytes\n";
  }
}

}  // namespace

LasPointStats scan_las_points(io::LasReader& reader) {
  const io::LasHeader& h = reader.header();
  LasPointStats s;
  std::array<std::int32_t, 3> lo{std::numeric_limits<std::int32_t>::max(), std::numeric_limits<std::int32_t>::max(),
                                 std::numeric_limits<std::int32_t>::max()};
  std::array<std::int32_t, 3> hi{std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::min(),
                                 std::numeric_limits<std::int32_t>::min()};
  io::LasPoints chunk;
  while (reader.read_chunk(1 << 16, chunk) > 0) {
    for (const io::LasPoint& p : chunk.records) {
      ++s.by_return[std::min<int>(p.return_number, 15)];
      ++s.by_class[p.classification];
      const std::int32_t v[3] = {p.x, p.y, p.z};
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
    }
    s.count += chunk.size();
  }
  for (int a = 0; a < 3; ++a) {
    s.min[a] = s.count ? lo[a] * h.scale[a] + h.offset[a] : 0.0;
    s.max[a] = s.count ? hi[a] * h.scale[a] + h.offset[a] : 0.0;
  }
  return s;
}

LasInfo read_las_info(const std::string& path) {
  io::LasReader reader(path);
  LasInfo info;
  info.file = path;
  info.points = scan_las_points(reader);
  info.header = reader.header();
  const io::LasHeader& h = info.header;
  info.warnings.insert(info.warnings.end(), h.warnings.begin(), h.warnings.end());
  check_utf8("system_identifier", h.system_identifier, info.warnings);
  check_utf8("generating_software", h.generating_software, info.warnings);
  check_vlr_texts("vlrs", h.vlrs, info.warnings);
  check_vlr_texts("evlrs", h.evlrs, info.warnings);
  if (auto wkt = io::las_wkt(h)) check_utf8("wkt", *wkt, info.warnings);
  return info;
}

nlohmann::json las_info_json(const LasInfo& info) {
  const io::LasHeader& h = info.header;
  const LasPointStats& s = info.points;
  nlohmann::json j;
  j["version"] = h.version();
  j["point_format"] = h.point_format;
  j["point_record_length"] = h.point_record_length;
  j["point_count"] = h.point_count;
  j["points_by_return"] = std::vector<std::uint64_t>(h.points_by_return.begin(), h.points_by_return.end());
  j["scale"] = h.scale;
  j["offset"] = h.offset;
  j["min"] = h.min;
  j["max"] = h.max;
  j["header_size"] = h.header_size;
  j["point_data_offset"] = h.point_data_offset;
  j["system_identifier"] = valid_utf8(h.system_identifier);
  j["generating_software"] = valid_utf8(h.generating_software);
  j["creation_day"] = h.creation_day;
  j["creation_year"] = h.creation_year;
  j["global_encoding"] = h.global_encoding;
  j["adjusted_standard_gps_time"] = h.adjusted_standard_gps_time();
  j["file_source_id"] = h.file_source_id;
  j["vlrs"] = vlr_json(h.vlrs);
  j["evlrs"] = vlr_json(h.evlrs);
  if (auto wkt = io::las_wkt(h)) j["wkt"] = valid_utf8(*wkt);
  nlohmann::json pts;
  pts["count"] = s.count;
  nlohmann::json by_return = nlohmann::json::object();
  for (int r = 0; r < 16; ++r) {
    if (s.by_return[r]) by_return[std::to_string(r)] = s.by_return[r];
  }
  pts["by_return"] = by_return;
  nlohmann::json by_class = nlohmann::json::object();
  for (const auto& [c, n] : s.by_class) by_class[std::to_string(c)] = n;
  pts["by_classification"] = by_class;
  pts["min"] = s.min;
  pts["max"] = s.max;
  j["points"] = pts;
  // Only when there are any, so the JSON of a clean file is what it has always been.
  if (!info.warnings.empty()) j["warnings"] = info.warnings;
  return j;
}

std::string las_info_text(const LasInfo& info) {
  const io::LasHeader& h = info.header;
  const LasPointStats& s = info.points;
  std::ostringstream out;
  out << info.file << "\n"
      << "  LAS version           " << h.version() << "\n"
      << "  point data format     " << int(h.point_format) << " (record length " << h.point_record_length << ")\n"
      << "  point count           " << h.point_count << "\n"
      << "  points by return      ";
  const int returns = h.point_format >= 6 ? 15 : 5;
  for (int r = 0; r < returns; ++r) out << h.points_by_return[r] << (r + 1 < returns ? " " : "\n");
  out << "  scale                 " << fmt_g(h.scale[0]) << " " << fmt_g(h.scale[1]) << " " << fmt_g(h.scale[2])
      << "\n"
      << "  offset                " << fmt_g(h.offset[0]) << " " << fmt_g(h.offset[1]) << " " << fmt_g(h.offset[2])
      << "\n"
      << "  header min            " << fmt(h.min[0]) << " " << fmt(h.min[1]) << " " << fmt(h.min[2]) << "\n"
      << "  header max            " << fmt(h.max[0]) << " " << fmt(h.max[1]) << " " << fmt(h.max[2]) << "\n"
      << "  system identifier     '" << h.system_identifier << "'\n"
      << "  generating software   '" << h.generating_software << "'\n"
      << "  creation date         day " << h.creation_day << " of " << h.creation_year << "\n"
      << "  global encoding       " << h.global_encoding
      << (h.adjusted_standard_gps_time() ? " (adjusted standard GPS time)" : " (GPS week time)") << "\n"
      << "  header size / offset  " << h.header_size << " / " << h.point_data_offset << "\n";
  vlrs_text(out, "VLRs", h.vlrs);
  vlrs_text(out, "EVLRs", h.evlrs);
  out << "points read             " << s.count << "\n  by return            ";
  for (int r = 0; r < 16; ++r) {
    if (s.by_return[r]) out << " " << r << ":" << s.by_return[r];
  }
  out << "\n  by classification    ";
  for (const auto& [c, n] : s.by_class) out << " " << c << ":" << n;
  out << "\n  points min            " << fmt(s.min[0]) << " " << fmt(s.min[1]) << " " << fmt(s.min[2]) << "\n"
      << "  points max            " << fmt(s.max[0]) << " " << fmt(s.max[1]) << " " << fmt(s.max[2]) << "\n";
  // Bounds agree if within one scale step (header values may be rounded by the writer).
  bool agree = true;
  for (int a = 0; a < 3; ++a) {
    agree = agree && std::abs(s.min[a] - h.min[a]) <= h.scale[a] && std::abs(s.max[a] - h.max[a]) <= h.scale[a];
  }
  out << "  bounds vs header      " << (agree ? "agree" : "DIFFER (header min/max do not match the points)") << "\n";
  for (const std::string& w : info.warnings) out << "warning: " << w << "\n";
  return out.str();
}

}  // namespace georeg::pipeline
