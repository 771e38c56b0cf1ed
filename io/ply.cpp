#include "io/ply.hpp"

#include "io/binary_field.hpp"
#include "io/cloud_fields.hpp"
#include "io/coordinate_precision.hpp"
#include "io/error.hpp"
#include "io/file_buffer.hpp"
#include "io/text_parse.hpp"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string_view>
#include <vector>

namespace georeg::io {

namespace {

enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

struct PlyProperty {
  std::string name;
  ScalarType type = ScalarType::Float32;  // the item type for a list
  bool is_list = false;
  ScalarType count_type = ScalarType::UInt8;
  FieldTarget target = FieldTarget::Skip;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::size_t line = 0;
  std::vector<PlyProperty> props;

  bool has_list() const {
    for (const PlyProperty& p : props) {
      if (p.is_list) return true;
    }
    return false;
  }
  // Bytes of one record, counting a list as its length prefix only (the minimum it can take).
  std::size_t min_record_bytes() const {
    std::size_t n = 0;
    for (const PlyProperty& p : props) n += scalar_size(p.is_list ? p.count_type : p.type);
    return n;
  }
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  std::size_t vertex = 0;  // index of the vertex element
  std::size_t data_offset = 0;
  std::size_t end_line = 0;
};

std::string header_line(std::size_t n) { return "header line " + std::to_string(n); }
std::string point_record(std::uint64_t i) { return "point " + std::to_string(i); }

std::optional<ScalarType> ply_type(std::string_view name) {
  struct Name {
    const char* a;
    const char* b;
    ScalarType type;
  };
  static constexpr Name kNames[] = {
      {"char", "int8", ScalarType::Int8},     {"uchar", "uint8", ScalarType::UInt8},
      {"short", "int16", ScalarType::Int16},  {"ushort", "uint16", ScalarType::UInt16},
      {"int", "int32", ScalarType::Int32},    {"uint", "uint32", ScalarType::UInt32},
      {"float", "float32", ScalarType::Float32}, {"double", "float64", ScalarType::Float64},
  };
  for (const Name& n : kNames) {
    if (name == n.a || name == n.b) return n.type;
  }
  return std::nullopt;
}

const char* ply_type_name(ScalarType t) {
  switch (t) {
    case ScalarType::Int8: return "char";
    case ScalarType::UInt8: return "uchar";
    case ScalarType::Int16: return "short";
    case ScalarType::UInt16: return "ushort";
    case ScalarType::Int32: return "int";
    case ScalarType::UInt32: return "uint";
    case ScalarType::Float32: return "float";
    case ScalarType::Float64: return "double";
    default: return "double";  // 64-bit integers have no PLY name; storage_type never asks for them
  }
}

ScalarType require_type(const std::string& path, std::size_t line, std::string_view name) {
  const auto t = ply_type(name);
  if (!t) {
    throw InputError(path, header_line(line),
                     "unsupported property type " + quoted(name) +
                         " (expected char uchar short ushort int uint float double or int8 ... float64)");
  }
  return *t;
}

PlyFormat parse_format_line(const std::string& path, std::size_t ln, std::string_view line,
                            const std::vector<std::string_view>& tok) {
  const std::string_view fmt = tok.size() == 3 && tok[2] == "1.0" ? tok[1] : std::string_view();
  if (fmt == "ascii") return PlyFormat::Ascii;
  if (fmt == "binary_little_endian") return PlyFormat::BinaryLittle;
  if (fmt == "binary_big_endian") return PlyFormat::BinaryBig;
  throw InputError(path, header_line(ln),
                   "bad format line " + quoted(line) +
                       ", expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
}

PlyElement parse_element_line(const std::string& path, std::size_t ln, std::string_view line,
                              const std::vector<std::string_view>& tok) {
  PlyElement e;
  if (tok.size() != 3 || !parse_uint64(tok[2], e.count)) {
    throw InputError(path, header_line(ln), "bad element line " + quoted(line) + ", expected 'element <name> <count>'");
  }
  e.name = std::string(tok[1]);
  e.line = ln;
  return e;
}

PlyProperty parse_property_line(const std::string& path, std::size_t ln, std::string_view line,
                                const std::vector<std::string_view>& tok) {
  PlyProperty p;
  if (tok.size() == 5 && tok[1] == "list") {
    p.is_list = true;
    p.count_type = require_type(path, ln, tok[2]);
    p.type = require_type(path, ln, tok[3]);
    p.name = std::string(tok[4]);
    if (is_floating(p.count_type)) {
      throw InputError(path, header_line(ln), "list length type must be an integer type, found " + quoted(tok[2]));
    }
  } else if (tok.size() == 3 && tok[1] != "list") {
    p.type = require_type(path, ln, tok[1]);
    p.name = std::string(tok[2]);
  } else {
    throw InputError(path, header_line(ln),
                     "bad property line " + quoted(line) +
                         ", expected 'property <type> <name>' or 'property list <type> <type> <name>'");
  }
  return p;
}

/// Index of the vertex element; the elements up to it must describe their records (they are
/// read or skipped before the points).
std::size_t find_vertex_element(const std::string& path, const std::vector<PlyElement>& elements) {
  std::size_t vertex = elements.size();
  for (std::size_t k = 0; k < elements.size(); ++k) {
    if (elements[k].name == "vertex") {
      vertex = k;
      break;
    }
  }
  if (vertex == elements.size()) throw InputError(path, "header", "no 'element vertex': no points to read");
  for (std::size_t k = 0; k <= vertex; ++k) {
    const PlyElement& e = elements[k];
    if (e.count > 0 && e.props.empty()) {
      throw InputError(path, header_line(e.line), "element '" + e.name + "' has records but no properties");
    }
  }
  return vertex;
}

/// Maps the vertex properties to cloud fields by name (the first property of each target wins);
/// x, y and z are required.
void assign_vertex_targets(const std::string& path, PlyElement& v) {
  bool used[16] = {};
  for (PlyProperty& p : v.props) {
    FieldTarget t = p.is_list ? FieldTarget::Skip : field_target_from_name(p.name);
    if (t == FieldTarget::PackedRgb && scalar_size(p.type) != 4) t = FieldTarget::Skip;
    bool& seen = used[static_cast<std::size_t>(t)];
    if (t != FieldTarget::Skip && !seen) {
      p.target = t;
      seen = true;
    }
  }
  for (FieldTarget t : {FieldTarget::X, FieldTarget::Y, FieldTarget::Z}) {
    if (!used[static_cast<std::size_t>(t)]) {
      throw InputError(path, header_line(v.line),
                       std::string("element vertex has no property '") + field_name(t) + "'; x, y and z are required");
    }
  }
}

PlyHeader parse_header(const std::string& path, std::string_view bytes) {
  PlyHeader h;
  LineReader lines(bytes);
  std::string_view line;
  if (!lines.next(line) || line != "ply") {
    throw InputError(path, header_line(1), "expected the magic word 'ply', found " + quoted(line) + ": not a PLY file");
  }
  std::vector<std::string_view> tok;
  bool have_format = false;
  bool ended = false;
  while (!ended && lines.next(line)) {
    const std::size_t ln = lines.line_number();
    split_tokens(line, tok);
    if (tok.empty()) continue;
    const std::string_view kw = tok[0];
    if (kw == "comment" || kw == "obj_info") continue;
    if (kw == "format") {
      h.format = parse_format_line(path, ln, line, tok);
      have_format = true;
    } else if (kw == "element") {
      h.elements.push_back(parse_element_line(path, ln, line, tok));
    } else if (kw == "property") {
      if (h.elements.empty()) throw InputError(path, header_line(ln), "property before any element line");
      h.elements.back().props.push_back(parse_property_line(path, ln, line, tok));
    } else if (kw == "end_header") {
      ended = true;
      h.data_offset = lines.offset();
      h.end_line = ln;
    } else {
      throw InputError(path, header_line(ln),
                       "unknown header keyword " + quoted(kw) +
                           " (expected format, comment, obj_info, element, property or end_header)");
    }
  }
  if (!ended) throw InputError(path, "header", "no end_header line: the header is cut short");
  if (!have_format) throw InputError(path, "header", "no format line");

  h.vertex = find_vertex_element(path, h.elements);
  assign_vertex_targets(path, h.elements[h.vertex]);
  return h;
}

std::vector<FieldTarget> targets_of(const PlyElement& e) {
  std::vector<FieldTarget> t;
  for (const PlyProperty& p : e.props) t.push_back(p.target);
  return t;
}

// ---- ascii: one record per line -----------------------------------------------------------------

void read_ascii(const std::string& path, std::string_view bytes, const PlyHeader& h, PointCloud& cloud) {
  const std::string_view data = bytes.substr(h.data_offset);
  LineReader lines(data, h.end_line + 1);
  std::string_view line;
  std::vector<std::string_view> tok;

  for (std::size_t k = 0; k < h.vertex; ++k) {  // records before the vertices: one line each
    const PlyElement& e = h.elements[k];
    for (std::uint64_t r = 0; r < e.count;) {
      if (!lines.next(line)) {
        throw InputError(path, "line " + std::to_string(lines.line_number() + 1),
                         "file ends in element '" + e.name + "' after " + std::to_string(r) + " of " +
                             std::to_string(e.count) + " records");
      }
      split_tokens(line, tok);
      if (!tok.empty()) ++r;
    }
  }

  const PlyElement& v = h.elements[h.vertex];
  const std::size_t min_values = v.props.size();
  const std::size_t rest = data.size() - lines.offset();
  // A record of m values takes at least 2m bytes ("0 0 0\n"): the data bounds the point count, so
  // an absurd count allocates little and fails below with the line where the data ends.
  const std::size_t fits = (rest + 1) / (2 * min_values);
  const auto n = static_cast<std::size_t>(v.count);
  allocate_fields(cloud, std::min<std::size_t>(n, fits), targets_of(v));
  std::size_t i = 0;
  while (i < n && lines.next(line)) {
    split_tokens(line, tok);
    if (tok.empty()) continue;
    const auto record = [&lines] { return "line " + std::to_string(lines.line_number()); };
    if (i == cloud.size()) throw InputError(path, record(), "more points than the data can hold");  // defensive
    std::size_t t = 0;
    for (const PlyProperty& p : v.props) {
      if (t >= tok.size()) {
        throw InputError(path, record(),
                         point_record(i) + " has " + std::to_string(tok.size()) + " values, property '" + p.name +
                             "' is missing");
      }
      double value = 0.0;
      if (!parse_double(tok[t], value)) {
        throw InputError(path, record(),
                         "property '" + p.name + "' of " + point_record(i) + " is " + quoted(tok[t]) +
                             ", expected a number");
      }
      ++t;
      if (p.is_list) {
        if (!(value >= 0.0) || value > static_cast<double>(tok.size() - t)) {
          throw InputError(path, record(),
                           "list '" + p.name + "' of " + point_record(i) + " has length " + quoted(tok[t - 1]) +
                               " but the line has " + std::to_string(tok.size() - t) + " more values");
        }
        t += static_cast<std::size_t>(value);
      } else {
        store_field(cloud, i, p.target, as_declared(value, p.type));
      }
    }
    if (t != tok.size()) {
      throw InputError(path, record(),
                       point_record(i) + " has " + std::to_string(tok.size()) + " values, expected " + std::to_string(t));
    }
    ++i;
  }
  if (i < n) {
    throw InputError(path, "line " + std::to_string(lines.line_number() + 1),
                     "file ends after " + std::to_string(i) + " of " + std::to_string(n) + " points");
  }
}

// ---- binary -------------------------------------------------------------------------------------

// Where a binary read is, for error messages built only when one is thrown.
struct Where {
  const PlyElement* element;
  std::uint64_t record;
  const PlyProperty* property;  // null: a run of whole records

  std::string record_name() const {
    return element->name == "vertex" ? point_record(record)
                                     : "element '" + element->name + "' record " + std::to_string(record);
  }
};

// A read position in the file that refuses to move past its end.
class ByteCursor {
 public:
  ByteCursor(const std::string& path, std::string_view bytes, std::size_t pos, Endian endian)
      : path_(path), bytes_(bytes), pos_(pos), endian_(endian) {}

  std::size_t remaining() const { return bytes_.size() - pos_; }
  const char* here() const { return bytes_.data() + pos_; }

  // Moves past `count` items of `size` bytes (overflow-safe), or throws.
  void skip(std::uint64_t count, std::size_t size, const Where& where) {
    if (count > remaining() / size) {
      const std::string what = where.property ? "property '" + where.property->name + "'"
                                              : std::to_string(count) + " records of " + std::to_string(size) + " bytes";
      Where at = where;
      if (!at.property) at.record += remaining() / size;  // the first incomplete record of the run
      throw InputError(path_, at.record_name(),
                       "file ends inside " + what + " (" + std::to_string(remaining()) + " bytes left): truncated");
    }
    pos_ += static_cast<std::size_t>(count) * size;
  }

  // Moves past a list property: its length, then its items.
  void skip_list(const Where& where) {
    const PlyProperty& p = *where.property;
    const char* len_at = here();
    skip(1, scalar_size(p.count_type), where);
    const double len = load_as_double(len_at, p.count_type, endian_);  // count types are at most 32-bit
    if (len < 0) {
      throw InputError(path_, where.record_name(), "list '" + p.name + "' has negative length " + std::to_string(len));
    }
    skip(static_cast<std::uint64_t>(len), scalar_size(p.type), where);
  }

 private:
  const std::string& path_;
  std::string_view bytes_;
  std::size_t pos_;
  Endian endian_;
};

void skip_binary_element(const PlyElement& e, ByteCursor& cur) {
  // No records, no bytes. Such an element may also have no properties (a record size of 0, which
  // the jump below would divide by): found by tests/fuzz, see test_bad_input.cpp.
  if (e.count == 0) return;
  if (!e.has_list()) {  // fixed-size records: one jump
    cur.skip(e.count, e.min_record_bytes(), Where{&e, 0, nullptr});
    return;
  }
  // Each record takes at least one byte, so this loop ends at the end of the file at the latest.
  for (std::uint64_t r = 0; r < e.count; ++r) {
    for (const PlyProperty& p : e.props) {
      const Where where{&e, r, &p};
      if (p.is_list) {
        cur.skip_list(where);
      } else {
        cur.skip(1, scalar_size(p.type), where);
      }
    }
  }
}

/// The elements after the vertices (faces) are not read, but with them the header must account for
/// every byte: bytes left over mean its types do not describe the data. Named, not fatal.
void warn_about_unread_bytes(const std::string& path, const PlyHeader& h, ByteCursor& cur, PointCloud& cloud) {
  try {
    for (std::size_t k = h.vertex + 1; k < h.elements.size(); ++k) skip_binary_element(h.elements[k], cur);
  } catch (const InputError& e) {
    cloud.warnings.push_back(path + ": the elements after the vertices do not fit the file (" + e.what() + ")");
    return;
  }
  if (cur.remaining() > 0) {
    cloud.warnings.push_back(path + ": " + std::to_string(cur.remaining()) +
                             " bytes after the last element are not described by the header's types");
  }
}

void read_binary(const std::string& path, std::string_view bytes, const PlyHeader& h, PointCloud& cloud) {
  const Endian endian = h.format == PlyFormat::BinaryBig ? Endian::Big : Endian::Little;
  ByteCursor cur(path, bytes, h.data_offset, endian);
  for (std::size_t k = 0; k < h.vertex; ++k) skip_binary_element(h.elements[k], cur);

  const PlyElement& v = h.elements[h.vertex];
  // Scalar properties at fixed offsets of a (compacted, if the vertex has lists) record.
  std::vector<BinaryField> layout;
  std::size_t stride = 0;
  for (const PlyProperty& p : v.props) {
    if (p.is_list) continue;
    layout.push_back({p.target, p.type, stride});
    stride += scalar_size(p.type);
  }
  const std::size_t min_bytes = v.min_record_bytes();
  if (v.count > cur.remaining() / min_bytes) {
    const std::size_t whole = cur.remaining() / min_bytes;
    throw InputError(path, point_record(whole),
                     "file ends inside point " + std::to_string(whole) + " of " + std::to_string(v.count) + " (" +
                         std::to_string(min_bytes) + " bytes per point; " + std::to_string(cur.remaining()) +
                         " bytes of vertex data present): truncated");
  }
  const auto n = static_cast<std::size_t>(v.count);
  allocate_fields(cloud, n, targets_of(v));
  if (!v.has_list()) {
    decode_records(cur.here(), stride, n, layout, endian, cloud);
    cur.skip(n, stride, Where{&v, 0, nullptr});
    warn_about_unread_bytes(path, h, cur, cloud);
    return;
  }
  // Rare: lists inside vertices. Copy each record's scalars into a compact buffer, then decode it.
  std::string compact(n * stride, '\0');
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t out = i * stride;
    for (const PlyProperty& p : v.props) {
      const Where where{&v, i, &p};
      if (p.is_list) {
        cur.skip_list(where);
        continue;
      }
      const char* at = cur.here();
      cur.skip(1, scalar_size(p.type), where);
      std::memcpy(&compact[out], at, scalar_size(p.type));
      out += scalar_size(p.type);
    }
  }
  decode_records(compact.data(), stride, n, layout, endian, cloud);
  warn_about_unread_bytes(path, h, cur, cloud);
}

constexpr const char* kPlyExpected = "a PLY header";

}  // namespace

PointCloud read_ply(const std::string& path) { return read_ply_bytes(read_file_bytes(path, kPlyExpected), path); }

PointCloud read_ply_bytes(std::string_view bytes, const std::string& name) {
  require_non_empty(bytes, name, kPlyExpected);
  const PlyHeader h = parse_header(name, bytes);
  PointCloud cloud;
  if (h.format == PlyFormat::Ascii) {
    read_ascii(name, bytes, h, cloud);
  } else {
    read_binary(name, bytes, h, cloud);
  }
  return cloud;
}

void write_ply(const std::string& path, const PointCloud& cloud, const WriteOptions& options) {
  require_consistent(cloud, path);
  const bool f32 = use_float32_coordinates(cloud, options.precision, path);
  std::size_t stride = 0;
  const std::vector<BinaryField> fields = layout_fields(
      output_targets(cloud, /*packed_rgb=*/false), [f32](FieldTarget t) { return storage_type(t, f32); }, stride);

  std::string out = "ply\nformat ";
  out += options.binary ? "binary_little_endian" : "ascii";
  out += " 1.0\ncomment written by georeg\nelement vertex " + std::to_string(cloud.size()) + "\n";
  for (const BinaryField& f : fields) {
    out += std::string("property ") + ply_type_name(f.type) + " " + field_name(f.target) + "\n";
  }
  out += "end_header\n";
  append_data_section(out, cloud, fields, stride, options.binary);
  write_file_bytes(path, out);
}

}  // namespace georeg::io
