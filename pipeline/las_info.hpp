#pragma once
// `georeg las info` as one call: a LAS file's header facts (io/las_header.hpp) next to what a pass
// over its points says. The header's counts and bounds may be stale or, as in some real files,
// stored in the wrong units; the report shows both so the user sees the disagreement.
//
// Text fields (system identifier, generating software, VLR user ids and descriptions, the WKT) are
// whatever bytes the writer stored. JSON needs UTF-8, so bytes that are not valid UTF-8 become
// U+FFFD there, and the report says so with a warning naming the field; the text report shows them
// as stored.

#include "io/las.hpp"

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace georeg::pipeline {

/// What only a pass over the points tells.
struct LasPointStats {
  std::array<std::uint64_t, 16> by_return{};  ///< index = return number (0 = invalid, 15 = 15 or more)
  std::map<int, std::uint64_t> by_class;      ///< classification -> count
  std::array<double, 3> min{}, max{};         ///< of x, y, z = raw * scale + offset [file units]; 0 without points
  std::uint64_t count = 0;
};

/// Reads every remaining record of `reader` (chunk by chunk: memory bounded by a chunk).
LasPointStats scan_las_points(io::LasReader& reader);

struct LasInfo {
  std::string file;
  io::LasHeader header;  ///< with its VLRs and EVLRs
  LasPointStats points;
  /// One line per text field that is not valid UTF-8, naming it as the JSON does
  /// ("generating_software", "wkt", "vlrs[1].description", ...).
  std::vector<std::string> warnings;
};

/// Opens `path`, reads its header and scans its points. Throws io::InputError naming the file
/// (missing, not LAS, LAZ, truncated).
LasInfo read_las_info(const std::string& path);

/// The JSON form (`georeg las info --json`): the header's fields under their names, "vlrs" /
/// "evlrs" [{user_id, record_id, description, length}], "wkt" when present, "points" {count,
/// by_return, by_classification, min, max}, and "warnings" when there are any. Every string is
/// valid UTF-8, so dump() cannot throw.
nlohmann::json las_info_json(const LasInfo& info);

/// The text form (`georeg las info`): header, VLRs, EVLRs, the points' counts and bounds, whether
/// the bounds agree with the header's (within one scale step), then one "warning: ..." line per
/// warning. Ends with a newline.
std::string las_info_text(const LasInfo& info);

}  // namespace georeg::pipeline
