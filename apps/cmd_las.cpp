#include "apps/commands.hpp"

#include "io/las.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <string>

namespace georeg::apps {

namespace {

struct LasInfoArgs {
  std::string file;
  bool json = false;
};

// What only a pass over the points tells: the header's counts and bounds may be stale or, as in
// some real files, stored in the wrong units; showing both lets the user see the disagreement.
struct PointStats {
  std::array<std::uint64_t, 16> by_return{};  ///< index = return number (0 = invalid)
  std::map<int, std::uint64_t> by_class;
  std::array<double, 3> min{}, max{};
  std::uint64_t count = 0;
};

PointStats scan_points(io::LasReader& reader) {
  const io::LasHeader& h = reader.header();
  PointStats s;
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
    a.push_back({{"user_id", v.user_id}, {"record_id", v.record_id}, {"description", v.description},
                 {"length", v.payload.size()}});
  }
  return a;
}

void print_json(const io::LasHeader& h, const PointStats& s) {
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
  j["system_identifier"] = h.system_identifier;
  j["generating_software"] = h.generating_software;
  j["creation_day"] = h.creation_day;
  j["creation_year"] = h.creation_year;
  j["global_encoding"] = h.global_encoding;
  j["adjusted_standard_gps_time"] = h.adjusted_standard_gps_time();
  j["file_source_id"] = h.file_source_id;
  j["vlrs"] = vlr_json(h.vlrs);
  j["evlrs"] = vlr_json(h.evlrs);
  if (auto wkt = io::las_wkt(h)) j["wkt"] = *wkt;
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
  std::cout << j.dump(2) << "\n";
}

void print_vlrs(const char* title, const std::vector<io::LasVlr>& list) {
  std::cout << title << " (" << list.size() << ")\n";
  for (const io::LasVlr& v : list) {
    std::cout << "  " << v.user_id << " " << v.record_id << "  '" << v.description << "'  " << v.payload.size()
              << " bytes\n";
  }
}

void print_text(const std::string& file, const io::LasHeader& h, const PointStats& s) {
  std::cout << file << "\n"
            << "  LAS version           " << h.version() << "\n"
            << "  point data format     " << int(h.point_format) << " (record length " << h.point_record_length << ")\n"
            << "  point count           " << h.point_count << "\n"
            << "  points by return      ";
  const int returns = h.point_format >= 6 ? 15 : 5;
  for (int r = 0; r < returns; ++r) std::cout << h.points_by_return[r] << (r + 1 < returns ? " " : "\n");
  std::cout << "  scale                 " << fmt_g(h.scale[0]) << " " << fmt_g(h.scale[1]) << " " << fmt_g(h.scale[2]) << "\n"
            << "  offset                " << fmt_g(h.offset[0]) << " " << fmt_g(h.offset[1]) << " " << fmt_g(h.offset[2]) << "\n"
            << "  header min            " << fmt(h.min[0]) << " " << fmt(h.min[1]) << " " << fmt(h.min[2]) << "\n"
            << "  header max            " << fmt(h.max[0]) << " " << fmt(h.max[1]) << " " << fmt(h.max[2]) << "\n"
            << "  system identifier     '" << h.system_identifier << "'\n"
            << "  generating software   '" << h.generating_software << "'\n"
            << "  creation date         day " << h.creation_day << " of " << h.creation_year << "\n"
            << "  global encoding       " << h.global_encoding
            << (h.adjusted_standard_gps_time() ? " (adjusted standard GPS time)" : " (GPS week time)") << "\n"
            << "  header size / offset  " << h.header_size << " / " << h.point_data_offset << "\n";
  print_vlrs("VLRs", h.vlrs);
  print_vlrs("EVLRs", h.evlrs);
  std::cout << "points read             " << s.count << "\n  by return            ";
  for (int r = 0; r < 16; ++r) {
    if (s.by_return[r]) std::cout << " " << r << ":" << s.by_return[r];
  }
  std::cout << "\n  by classification    ";
  for (const auto& [c, n] : s.by_class) std::cout << " " << c << ":" << n;
  std::cout << "\n  points min            " << fmt(s.min[0]) << " " << fmt(s.min[1]) << " " << fmt(s.min[2]) << "\n"
            << "  points max            " << fmt(s.max[0]) << " " << fmt(s.max[1]) << " " << fmt(s.max[2]) << "\n";
  // Bounds agree if within one scale step (header values may be rounded by the writer).
  bool agree = true;
  for (int a = 0; a < 3; ++a) {
    agree = agree && std::abs(s.min[a] - h.min[a]) <= h.scale[a] && std::abs(s.max[a] - h.max[a]) <= h.scale[a];
  }
  std::cout << "  bounds vs header      " << (agree ? "agree" : "DIFFER (header min/max do not match the points)") << "\n";
}

}  // namespace

void add_las_command(CLI::App& app, Command& run) {
  CLI::App* las = app.add_subcommand("las", "Inspect LAS files");
  las->require_subcommand(1);
  auto args = std::make_shared<LasInfoArgs>();
  CLI::App* info = las->add_subcommand("info", "Print a LAS file's header, VLRs, counts by return and class, bounds");
  info->add_option("file", args->file, "LAS file (1.0–1.4)")->required();
  info->add_flag("--json", args->json, "Print JSON instead of text");
  info->callback([&run, args]() {
    run = [args]() {
      io::LasReader reader(args->file);
      const PointStats stats = scan_points(reader);
      if (args->json) {
        print_json(reader.header(), stats);
      } else {
        print_text(args->file, reader.header(), stats);
      }
      return 0;
    };
  });
}

}  // namespace georeg::apps
