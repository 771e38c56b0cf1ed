#include "io/target_csv.hpp"

#include "io/error.hpp"
#include "io/file_buffer.hpp"
#include "io/text_parse.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

namespace georeg::io {

namespace {

constexpr const char* kExpected = "a target CSV (id,x,y,z[,sigma_x,sigma_y,sigma_z])";
constexpr const char* kColumns[] = {"id", "x", "y", "z", "sigma_x", "sigma_y", "sigma_z"};

}  // namespace

std::vector<TargetRecord> read_target_csv(const std::string& path) {
  const std::string bytes = read_file_bytes(path, kExpected);
  LineReader lines(bytes);
  std::string_view line;
  std::vector<std::string_view> fields;
  std::vector<TargetRecord> targets;
  std::set<int> ids;
  std::size_t header_fields = 0;  // 0: no header seen, lines may have 4 or 7 fields
  bool first = true;
  while (lines.next(line)) {
    const std::string where = "line " + std::to_string(lines.line_number());
    split_fields(line, fields);
    if (fields.empty() || (fields.size() == 1 && fields[0].empty()) || fields[0].substr(0, 1) == "#") continue;
    if (first && iequals(fields[0], "id")) {
      first = false;
      if (fields.size() != 4 && fields.size() != 7) {
        throw InputError(path, where, "header has " + std::to_string(fields.size()) + " columns, expected " + kExpected);
      }
      for (std::size_t c = 0; c < fields.size(); ++c) {
        if (!iequals(fields[c], kColumns[c])) {
          throw InputError(path, where, "header column " + std::to_string(c + 1) + " is " + quoted(fields[c]) +
                                            ", expected '" + kColumns[c] + "' (" + kExpected + ")");
        }
      }
      header_fields = fields.size();
      continue;
    }
    first = false;
    if (header_fields ? fields.size() != header_fields : (fields.size() != 4 && fields.size() != 7)) {
      throw InputError(path, where,
                       std::to_string(fields.size()) + " fields, expected " +
                           (header_fields ? std::to_string(header_fields) + " as in the header" : std::string("4 or 7")) +
                           " (" + kExpected + ")");
    }
    TargetRecord t;
    std::uint64_t id = 0;
    if (!parse_uint64(fields[0], id) || id > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
      throw InputError(path, where, "id " + quoted(fields[0]) + " is not a non-negative integer");
    }
    t.id = static_cast<int>(id);
    if (!ids.insert(t.id).second) throw InputError(path, where, "id " + std::to_string(t.id) + " repeated");
    for (int k = 0; k < 3; ++k) {
      if (!parse_double(fields[1 + k], t.position[k]) || !std::isfinite(t.position[k])) {
        throw InputError(path, where, std::string(kColumns[1 + k]) + " " + quoted(fields[1 + k]) +
                                          " is not a finite number [m]");
      }
    }
    if (fields.size() == 7) {
      t.has_sigma = true;
      for (int k = 0; k < 3; ++k) {
        if (!parse_double(fields[4 + k], t.sigma[k]) || !std::isfinite(t.sigma[k]) || t.sigma[k] <= 0.0) {
          throw InputError(path, where, std::string(kColumns[4 + k]) + " " + quoted(fields[4 + k]) +
                                            " is not a finite positive number [m]");
        }
      }
    }
    targets.push_back(t);
  }
  if (targets.empty()) throw InputError(path, "", std::string("no target lines, expected ") + kExpected);
  return targets;
}

void write_target_csv(const std::string& path, const std::vector<TargetRecord>& targets) {
  const bool sigma = !targets.empty() && targets.front().has_sigma;
  std::string out = sigma ? "id,x,y,z,sigma_x,sigma_y,sigma_z\n" : "id,x,y,z\n";
  for (const TargetRecord& t : targets) {
    if (t.has_sigma != sigma) {
      throw std::invalid_argument("write_target_csv: target " + std::to_string(t.id) +
                                  (sigma ? " lacks sigmas" : " has sigmas") + " unlike the first target");
    }
    append_number(out, static_cast<std::int64_t>(t.id));
    for (int k = 0; k < 3; ++k) {
      out += ',';
      append_number(out, t.position[k]);
    }
    for (int k = 0; sigma && k < 3; ++k) {
      out += ',';
      append_number(out, t.sigma[k]);
    }
    out += '\n';
  }
  write_file_bytes(path, out);
}

}  // namespace georeg::io
