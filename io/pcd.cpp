#include "io/pcd.hpp"

#include "io/binary_field.hpp"
#include "io/cloud_fields.hpp"
#include "io/coordinate_precision.hpp"
#include "io/error.hpp"
#include "io/file_buffer.hpp"
#include "io/lzf.hpp"
#include "io/text_parse.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

namespace georeg::io {

namespace {

enum class DataKind { Ascii, Binary, Compressed };

struct PcdField {
  std::string name;
  ScalarType type;
  std::size_t size;     // bytes of one element
  std::uint64_t count;  // elements per point
  FieldTarget target;   // Skip unless this field feeds an attribute
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::optional<Eigen::Isometry3d> viewpoint;  // absent when the header gives the default identity
  std::uint64_t points = 0;
  DataKind data = DataKind::Ascii;
  std::size_t data_offset = 0;  // first payload byte
  std::size_t data_line = 0;    // line number of the DATA line
};

// Header values kept as tokens until DATA, because SIZE/TYPE/COUNT can come in any order.
struct KeywordLine {
  std::vector<std::string_view> values;
  std::size_t line = 0;
  bool present() const { return line != 0; }
};

std::string header_line(std::size_t n) { return "header line " + std::to_string(n); }

/// VIEWPOINT tx ty tz qw qx qy qz as the sensor pose; the default "0 0 0 1 0 0 0", which writers
/// put in whatever the sensor was, states nothing and gives none.
std::optional<Eigen::Isometry3d> viewpoint_pose(const double (&v)[7], const std::string& path, std::size_t line) {
  const bool is_default = v[0] == 0 && v[1] == 0 && v[2] == 0 && v[3] == 1 && v[4] == 0 && v[5] == 0 && v[6] == 0;
  if (is_default) return std::nullopt;
  const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (!(std::abs(q.norm() - 1.0) < 1e-3)) {
    throw InputError(path, header_line(line), "VIEWPOINT quaternion (qw qx qy qz) is not of unit length");
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

std::optional<ScalarType> pcd_type(char letter, std::uint64_t size) {
  switch (letter) {
    case 'F':
      if (size == 4) return ScalarType::Float32;
      if (size == 8) return ScalarType::Float64;
      break;
    case 'I':
      if (size == 1) return ScalarType::Int8;
      if (size == 2) return ScalarType::Int16;
      if (size == 4) return ScalarType::Int32;
      if (size == 8) return ScalarType::Int64;
      break;
    case 'U':
      if (size == 1) return ScalarType::UInt8;
      if (size == 2) return ScalarType::UInt16;
      if (size == 4) return ScalarType::UInt32;
      if (size == 8) return ScalarType::UInt64;
      break;
  }
  return std::nullopt;
}

// PCL spells normals normal_x/y/z; every other name is the shared one.
std::string pcd_field_name(FieldTarget t) {
  switch (t) {
    case FieldTarget::NormalX: return "normal_x";
    case FieldTarget::NormalY: return "normal_y";
    case FieldTarget::NormalZ: return "normal_z";
    default: return field_name(t);
  }
}

char pcd_type_letter(ScalarType t) {
  if (is_floating(t)) return 'F';
  switch (t) {
    case ScalarType::Int8:
    case ScalarType::Int16:
    case ScalarType::Int32:
    case ScalarType::Int64: return 'I';
    default: return 'U';
  }
}

std::uint64_t single_uint(const std::string& path, const KeywordLine& kw, const char* name) {
  std::uint64_t v = 0;
  if (kw.values.size() != 1 || !parse_uint64(kw.values[0], v)) {
    throw InputError(path, header_line(kw.line),
                     std::string(name) + " expects one non-negative integer, found " +
                         (kw.values.empty() ? std::string("nothing") : quoted(kw.values[0])));
  }
  return v;
}

void build_fields(const std::string& path, const KeywordLine& fields, const KeywordLine& sizes,
                  const KeywordLine& types, const KeywordLine& counts, PcdHeader& h) {
  if (!fields.present()) throw InputError(path, "header", "no FIELDS line");
  if (!sizes.present()) throw InputError(path, "header", "no SIZE line");
  if (!types.present()) throw InputError(path, "header", "no TYPE line");
  const std::size_t n = fields.values.size();
  const auto same_length = [&](const KeywordLine& kw, const char* name) {
    if (kw.values.size() != n) {
      throw InputError(path, header_line(kw.line),
                       std::string(name) + " has " + std::to_string(kw.values.size()) + " values but FIELDS lists " +
                           std::to_string(n) + " fields");
    }
  };
  same_length(sizes, "SIZE");
  same_length(types, "TYPE");
  if (counts.present()) same_length(counts, "COUNT");

  bool used[16] = {};  // first field of each target wins; later duplicates are skipped
  for (std::size_t f = 0; f < n; ++f) {
    PcdField field;
    field.name = std::string(fields.values[f]);
    std::uint64_t size = 0;
    if (!parse_uint64(sizes.values[f], size)) {
      throw InputError(path, header_line(sizes.line),
                       "SIZE of field '" + field.name + "' is " + quoted(sizes.values[f]) + ", expected 1, 2, 4 or 8");
    }
    const std::string_view letter = types.values[f];
    const auto type = letter.size() == 1 ? pcd_type(letter[0], size) : std::nullopt;
    if (!type) {
      throw InputError(path, header_line(types.line),
                       "field '" + field.name + "' has TYPE " + quoted(letter) + " with SIZE " + std::to_string(size) +
                           ": unsupported (expected F 4/8, I 1/2/4/8 or U 1/2/4/8)");
    }
    field.type = *type;
    field.size = static_cast<std::size_t>(size);
    field.count = 1;
    // A count beyond 2^24 cannot describe a real point; it would only overflow the record size.
    if (counts.present() && (!parse_uint64(counts.values[f], field.count) || field.count == 0 ||
                             field.count > (std::uint64_t{1} << 24))) {
      throw InputError(path, header_line(counts.line),
                       "COUNT of field '" + field.name + "' is " + quoted(counts.values[f]) +
                           ", expected a positive integer");
    }
    field.target = field_target_from_name(field.name);
    const bool coordinate =
        field.target == FieldTarget::X || field.target == FieldTarget::Y || field.target == FieldTarget::Z;
    if (coordinate && field.count != 1) {
      throw InputError(path, header_line(counts.line),
                       "field '" + field.name + "' has COUNT " + std::to_string(field.count) + ", expected 1");
    }
    if (field.target == FieldTarget::PackedRgb && field.size != 4) {
      throw InputError(path, header_line(sizes.line),
                       "field '" + field.name + "' has SIZE " + std::to_string(field.size) +
                           ", expected 4 (packed 0x00RRGGBB colour)");
    }
    auto& seen = used[static_cast<std::size_t>(field.target)];
    if (field.count != 1 || seen) field.target = FieldTarget::Skip;
    if (field.target != FieldTarget::Skip) seen = true;
    h.fields.push_back(field);
  }
  for (FieldTarget t : {FieldTarget::X, FieldTarget::Y, FieldTarget::Z}) {
    if (!used[static_cast<std::size_t>(t)]) {
      std::string listed;
      for (std::string_view v : fields.values) listed += " " + std::string(v);
      throw InputError(path, header_line(fields.line),
                       std::string("no field '") + field_name(t) + "' (FIELDS" + listed + "); x, y and z are required");
    }
  }
}

PcdHeader parse_header(const std::string& path, std::string_view bytes) {
  PcdHeader h;
  KeywordLine fields, sizes, types, counts, width, height, points;
  LineReader lines(bytes);
  std::string_view line;
  std::vector<std::string_view> tok;
  bool have_data = false;
  while (!have_data && lines.next(line)) {
    split_tokens(line, tok);
    if (tok.empty() || tok[0][0] == '#') continue;
    const std::size_t ln = lines.line_number();
    const std::string_view kw = tok[0];
    KeywordLine entry{std::vector<std::string_view>(tok.begin() + 1, tok.end()), ln};
    if (iequals(kw, "VERSION")) {
      double version = 0.0;  // 0.5 ("VERSION .5"), 0.6 and 0.7 differ only in optional lines
      if (entry.values.size() != 1 || !parse_double(entry.values[0], version)) {
        throw InputError(path, header_line(ln), "VERSION expects a number such as 0.7");
      }
    } else if (iequals(kw, "FIELDS") || iequals(kw, "COLUMNS")) {
      if (entry.values.empty()) throw InputError(path, header_line(ln), "FIELDS lists no fields");
      fields = entry;
    } else if (iequals(kw, "SIZE")) {
      sizes = entry;
    } else if (iequals(kw, "TYPE")) {
      types = entry;
    } else if (iequals(kw, "COUNT")) {
      counts = entry;
    } else if (iequals(kw, "WIDTH")) {
      width = entry;
    } else if (iequals(kw, "HEIGHT")) {
      height = entry;
    } else if (iequals(kw, "POINTS")) {
      points = entry;
    } else if (iequals(kw, "VIEWPOINT")) {
      double v[7] = {};
      bool ok = entry.values.size() == 7;
      for (std::size_t k = 0; ok && k < 7; ++k) ok = parse_double(entry.values[k], v[k]) && std::isfinite(v[k]);
      if (!ok) throw InputError(path, header_line(ln), "VIEWPOINT expects 7 numbers (tx ty tz qw qx qy qz)");
      h.viewpoint = viewpoint_pose(v, path, ln);
    } else if (iequals(kw, "DATA")) {
      const std::string_view kind = entry.values.size() == 1 ? entry.values[0] : std::string_view();
      if (iequals(kind, "ascii")) {
        h.data = DataKind::Ascii;
      } else if (iequals(kind, "binary")) {
        h.data = DataKind::Binary;
      } else if (iequals(kind, "binary_compressed")) {
        h.data = DataKind::Compressed;
      } else {
        throw InputError(path, header_line(ln),
                         "DATA is " + (entry.values.empty() ? std::string("empty") : quoted(entry.values[0])) +
                             ", expected ascii, binary or binary_compressed");
      }
      h.data_offset = lines.offset();
      h.data_line = ln;
      have_data = true;
    } else {
      throw InputError(path, header_line(ln),
                       "unknown header keyword " + quoted(kw) +
                           " (expected VERSION, FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS or DATA)");
    }
  }
  if (!have_data) throw InputError(path, "header", "no DATA line: not a PCD file, or its header is cut short");

  build_fields(path, fields, sizes, types, counts, h);
  if (!width.present()) throw InputError(path, "header", "no WIDTH line");
  const std::uint64_t w = single_uint(path, width, "WIDTH");
  const std::uint64_t ht = height.present() ? single_uint(path, height, "HEIGHT") : 1;
  if (ht != 0 && w > std::numeric_limits<std::uint64_t>::max() / ht) {
    throw InputError(path, header_line(height.line), "WIDTH * HEIGHT overflows");
  }
  h.points = points.present() ? single_uint(path, points, "POINTS") : w * ht;
  if (h.points != w * ht) {
    throw InputError(path, header_line(points.line),
                     "POINTS " + std::to_string(h.points) + " but WIDTH * HEIGHT = " + std::to_string(w) + " * " +
                         std::to_string(ht) + " = " + std::to_string(w * ht));
  }
  return h;
}

std::vector<FieldTarget> targets_of(const PcdHeader& h) {
  std::vector<FieldTarget> t;
  for (const PcdField& f : h.fields) t.push_back(f.target);
  return t;
}

// ---- ascii --------------------------------------------------------------------------------------

// An ascii "rgb" value is either PCL's integer word (newer PCL) or the float its bits spell (older).
bool parse_packed_rgb(std::string_view token, double& word) {
  std::uint64_t u = 0;
  if (parse_uint64(token, u)) {
    word = static_cast<double>(u & 0xffffffffu);
    return true;
  }
  double v = 0.0;
  if (!parse_double(token, v)) return false;
  const float f = static_cast<float>(v);
  std::uint32_t bits = 0;
  std::memcpy(&bits, &f, 4);
  word = bits;
  return true;
}

void read_ascii(const std::string& path, std::string_view bytes, const PcdHeader& h, PointCloud& cloud) {
  const std::string_view data = bytes.substr(h.data_offset);
  std::uint64_t values = 0;
  for (const PcdField& f : h.fields) values += f.count;
  if (h.points == 0) return;
  if (values > (data.size() + 1) / 2) {  // the first point alone would not fit: refuse before the table below
    throw InputError(path, header_line(h.data_line),
                     "a point has " + std::to_string(values) + " values (sum of COUNT), more than the " +
                         std::to_string(data.size()) + "-byte ascii data section can hold");
  }
  // One entry per value on a line: the target (for COUNT > 1 fields: Skip) and the field.
  std::vector<FieldTarget> value_target;
  std::vector<const PcdField*> value_field;
  for (const PcdField& f : h.fields) {
    for (std::uint64_t k = 0; k < f.count; ++k) {
      value_target.push_back(f.target);
      value_field.push_back(&f);
    }
  }
  const std::size_t per_line = value_target.size();
  // A point line takes at least 2 bytes per value ("0 ... 0\n"): the payload bounds the point
  // count, so an absurd POINTS allocates little and fails below with the line where the data ends.
  const std::size_t fits = (data.size() + 1) / (2 * per_line);
  const auto n = static_cast<std::size_t>(h.points);
  allocate_fields(cloud, std::min<std::size_t>(n, fits), targets_of(h));

  LineReader lines(data, h.data_line + 1);
  std::string_view line;
  std::vector<std::string_view> tok;
  std::size_t i = 0;
  while (i < n && lines.next(line)) {
    split_tokens(line, tok);
    if (tok.empty()) continue;
    const auto record = [&lines] { return "line " + std::to_string(lines.line_number()); };
    if (i == cloud.size()) throw InputError(path, record(), "more points than the data section can hold");  // defensive
    if (tok.size() != per_line) {
      throw InputError(path, record(),
                       "point " + std::to_string(i) + " has " + std::to_string(tok.size()) + " values, expected " +
                           std::to_string(per_line) + " (one per FIELDS element)");
    }
    for (std::size_t k = 0; k < per_line; ++k) {
      double v = 0.0;
      const bool ok = value_target[k] == FieldTarget::PackedRgb ? parse_packed_rgb(tok[k], v) : parse_double(tok[k], v);
      if (!ok) {
        throw InputError(path, record(),
                         "value " + std::to_string(k + 1) + " (field '" + value_field[k]->name + "') is " +
                             quoted(tok[k]) + ", expected a number");
      }
      if (value_target[k] != FieldTarget::PackedRgb) v = as_declared(v, value_field[k]->type);
      store_field(cloud, i, value_target[k], v);
    }
    ++i;
  }
  if (i < n) {
    throw InputError(path, "line " + std::to_string(lines.line_number() + 1),
                     "file ends after " + std::to_string(i) + " of POINTS " + std::to_string(n) + " points");
  }
}

// ---- binary -------------------------------------------------------------------------------------

[[noreturn]] void throw_truncated(const std::string& path, std::uint64_t points, std::size_t record_bytes,
                                  std::size_t available, const char* what) {
  throw InputError(path, "point " + std::to_string(available / record_bytes),
                   std::string(what) + " ends inside point " + std::to_string(available / record_bytes) + " of POINTS " +
                       std::to_string(points) + " (" + std::to_string(record_bytes) + " bytes per point; " +
                       std::to_string(available) + " bytes present)");
}

void read_binary(const std::string& path, std::string_view bytes, const PcdHeader& h, PointCloud& cloud) {
  std::vector<BinaryField> layout;
  std::size_t stride = 0;
  for (const PcdField& f : h.fields) {
    layout.push_back({f.target, f.type, stride});
    stride += f.size * static_cast<std::size_t>(f.count);
  }
  const std::size_t available = bytes.size() - h.data_offset;
  if (h.points > available / stride) throw_truncated(path, h.points, stride, available, "binary data");
  const auto n = static_cast<std::size_t>(h.points);
  allocate_fields(cloud, n, targets_of(h));
  decode_records(bytes.data() + h.data_offset, stride, n, layout, Endian::Little, cloud);
}

void read_compressed(const std::string& path, std::string_view bytes, const PcdHeader& h, PointCloud& cloud) {
  const std::string record = "data after " + header_line(h.data_line);
  const std::size_t available = bytes.size() - h.data_offset;
  if (available < 8) throw InputError(path, record, "binary_compressed data lacks its 8-byte size header");
  const char* p = bytes.data() + h.data_offset;
  const std::uint32_t packed = load_scalar<std::uint32_t>(p, Endian::Little);
  const std::uint32_t unpacked = load_scalar<std::uint32_t>(p + 4, Endian::Little);
  if (packed > available - 8) {
    throw InputError(path, record,
                     "compressed size " + std::to_string(packed) + " bytes, but only " + std::to_string(available - 8) +
                         " bytes follow (file truncated)");
  }
  // Column layout: PCL stores each field's values for all points together, without "_" padding.
  std::size_t point_bytes = 0;
  for (const PcdField& f : h.fields) {
    if (f.name != "_") point_bytes += f.size * static_cast<std::size_t>(f.count);
  }
  if (h.points > unpacked / point_bytes || h.points * point_bytes != unpacked) {
    throw InputError(path, record,
                     "uncompressed size " + std::to_string(unpacked) + " bytes, expected POINTS " +
                         std::to_string(h.points) + " * " + std::to_string(point_bytes) + " bytes");
  }
  if (unpacked > std::uint64_t{packed} * kLzfMaxExpansion) {
    throw InputError(path, record,
                     std::to_string(packed) + " compressed bytes cannot expand to the declared " +
                         std::to_string(unpacked) + " bytes: corrupt size header");
  }
  // Uninitialised on purpose: lzf_decompress writes every byte or fails.
  const std::unique_ptr<unsigned char[]> raw(new unsigned char[unpacked]);
  if (!lzf_decompress(reinterpret_cast<const unsigned char*>(p + 8), packed, raw.get(), unpacked)) {
    throw InputError(path, record, "LZF-compressed data is corrupt (does not decompress to the declared size)");
  }
  const auto n = static_cast<std::size_t>(h.points);
  allocate_fields(cloud, n, targets_of(h));
  std::size_t column = 0;
  for (const PcdField& f : h.fields) {
    if (f.name == "_") continue;
    const std::size_t elem = f.size * static_cast<std::size_t>(f.count);
    const char* base = reinterpret_cast<const char*>(raw.get()) + column * n;
    decode_records(base, elem, n, {BinaryField{f.target, f.type, 0}}, Endian::Little, cloud);
    column += elem;
  }
}

constexpr const char* kPcdExpected = "a PCD header";

/// The VIEWPOINT values of a sensor pose, shortest exact digits; the default identity without one.
std::string viewpoint_text(const std::optional<Eigen::Isometry3d>& pose) {
  if (!pose) return "0 0 0 1 0 0 0";
  const Eigen::Quaterniond q(pose->linear());
  const Eigen::Vector3d t = pose->translation();
  std::string s;
  for (double v : {t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()}) {
    if (!s.empty()) s += ' ';
    append_number(s, v);
  }
  return s;
}

}  // namespace

PointCloud read_pcd(const std::string& path) { return read_pcd_bytes(read_file_bytes(path, kPcdExpected), path); }

PointCloud read_pcd_bytes(std::string_view bytes, const std::string& name) {
  require_non_empty(bytes, name, kPcdExpected);
  const PcdHeader h = parse_header(name, bytes);
  PointCloud cloud;
  switch (h.data) {
    case DataKind::Ascii: read_ascii(name, bytes, h, cloud); break;
    case DataKind::Binary: read_binary(name, bytes, h, cloud); break;
    case DataKind::Compressed: read_compressed(name, bytes, h, cloud); break;
  }
  cloud.sensor_pose = h.viewpoint;
  return cloud;
}

void write_pcd(const std::string& path, const PointCloud& cloud, const WriteOptions& options) {
  require_consistent(cloud, path);
  const bool f32 = use_float32_coordinates(cloud, options.precision, path);
  std::size_t stride = 0;
  const std::vector<BinaryField> fields = layout_fields(
      output_targets(cloud, /*packed_rgb=*/true), [f32](FieldTarget t) { return storage_type(t, f32); }, stride);

  std::string out = "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS";
  for (const BinaryField& f : fields) out += " " + pcd_field_name(f.target);
  out += "\nSIZE";
  for (const BinaryField& f : fields) out += " " + std::to_string(scalar_size(f.type));
  out += "\nTYPE";
  for (const BinaryField& f : fields) out += std::string(" ") + pcd_type_letter(f.type);
  out += "\nCOUNT";
  for (std::size_t k = 0; k < fields.size(); ++k) out += " 1";
  const std::string n = std::to_string(cloud.size());
  out += "\nWIDTH " + n + "\nHEIGHT 1\nVIEWPOINT " + viewpoint_text(cloud.sensor_pose) + "\nPOINTS " + n + "\nDATA ";
  out += options.binary ? "binary\n" : "ascii\n";
  append_data_section(out, cloud, fields, stride, options.binary);
  write_file_bytes(path, out);
}

}  // namespace georeg::io
