#pragma once
// JSON files for machines (result.json, metrics.json, report.json): written pretty-printed
// through a temporary file, so a failed write leaves nothing behind.

#include <nlohmann/json.hpp>

#include <string>

namespace georeg::io {

/// Writes `j` with two-space indentation and a final newline; throws InputError naming the path
/// on failure. Strings must be valid UTF-8 (nlohmann::json throws otherwise).
void write_json_file(const std::string& path, const nlohmann::json& j);

}  // namespace georeg::io
