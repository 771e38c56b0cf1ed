#include "io/xyz_text.hpp"

#include "io/cloud_fields.hpp"
#include "io/error.hpp"
#include "io/file_buffer.hpp"
#include "io/text_parse.hpp"

#include <algorithm>
#include <vector>

namespace georeg::io {

namespace {

bool is_comment(std::string_view line) {
  const std::size_t first = line.find_first_not_of(" \t");
  if (first == std::string_view::npos) return true;  // blank
  return line[first] == '#' || line.compare(first, 2, "//") == 0;
}

// Column targets from a header line; unknown names and repeated targets become Skip.
std::vector<FieldTarget> columns_from_header(const std::string& path, std::size_t line_number,
                                             const std::vector<std::string_view>& names) {
  std::vector<FieldTarget> columns;
  for (std::string_view name : names) {
    FieldTarget t = field_target_from_name(name);
    if (std::find(columns.begin(), columns.end(), t) != columns.end()) t = FieldTarget::Skip;
    columns.push_back(t);
  }
  for (FieldTarget t : {FieldTarget::X, FieldTarget::Y, FieldTarget::Z}) {
    if (std::find(columns.begin(), columns.end(), t) == columns.end()) {
      throw InputError(path, "line " + std::to_string(line_number),
                       std::string("header has no column '") + field_name(t) + "'; x, y and z are required");
    }
  }
  return columns;
}

// The text names (PLY-style red/green/blue read too, but r g b is the common CSV spelling).
const char* text_name(FieldTarget t) {
  switch (t) {
    case FieldTarget::Red: return "r";
    case FieldTarget::Green: return "g";
    case FieldTarget::Blue: return "b";
    default: return field_name(t);
  }
}

constexpr const char* kXyzExpected = "lines of 'x y z [intensity]'";

}  // namespace

PointCloud read_xyz_text(const std::string& path) {
  return read_xyz_text_bytes(read_file_bytes(path, kXyzExpected), path);
}

PointCloud read_xyz_text_bytes(std::string_view bytes, const std::string& name) {
  require_non_empty(bytes, name, kXyzExpected);
  std::vector<FieldTarget> columns;  // empty until the first non-comment line
  std::size_t needed = 0;            // values a line must have: up to the last kept column
  PointCloud cloud;
  const std::size_t max_points = count_lines(bytes);
  std::size_t n = 0;
  LineReader lines(bytes);
  std::string_view line;
  std::vector<std::string_view> tok;
  while (lines.next(line)) {
    if (is_comment(line)) continue;
    split_tokens(line, tok, /*commas=*/true);
    if (tok.empty()) continue;  // a line of separators only
    const auto record = [&lines] { return "line " + std::to_string(lines.line_number()); };
    if (columns.empty()) {
      double probe = 0.0;
      const bool header = !parse_double(tok[0], probe);
      if (header) {
        columns = columns_from_header(name, lines.line_number(), tok);
      } else {
        columns = {FieldTarget::X, FieldTarget::Y, FieldTarget::Z};
        if (tok.size() >= 4) columns.push_back(FieldTarget::Intensity);
      }
      for (std::size_t k = 0; k < columns.size(); ++k) {
        if (columns[k] != FieldTarget::Skip) needed = k + 1;
      }
      allocate_fields(cloud, max_points, columns);
      if (header) continue;
    }
    if (tok.size() < needed) {
      throw InputError(name, record(),
                       "found " + std::to_string(tok.size()) + " values, expected at least " + std::to_string(needed));
    }
    for (std::size_t k = 0; k < needed; ++k) {
      if (columns[k] == FieldTarget::Skip) continue;
      double v = 0.0;
      if (!parse_double(tok[k], v)) {
        throw InputError(name, record(),
                         "column " + std::to_string(k + 1) + " ('" + field_name(columns[k]) + "') is " + quoted(tok[k]) +
                             ", expected a number");
      }
      store_field(cloud, n, columns[k], v);
    }
    ++n;
  }
  truncate_fields(cloud, n);
  return cloud;
}

void write_xyz_text(const std::string& path, const PointCloud& cloud) {
  require_consistent(cloud, path);
  const std::vector<FieldTarget> targets = output_targets(cloud, /*packed_rgb=*/false);
  std::string out;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    if (k > 0) out += ',';
    out += text_name(targets[k]);
  }
  out += '\n';
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (std::size_t k = 0; k < targets.size(); ++k) {
      if (k > 0) out += ',';
      append_field_text(out, cloud, i, targets[k], storage_type(targets[k], /*float32_coordinates=*/false));
    }
    out += '\n';
  }
  write_file_bytes(path, out);
}

}  // namespace georeg::io
