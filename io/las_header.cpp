#include "io/las_header.hpp"

#include "io/binary_field.hpp"
#include "io/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace georeg::io {

namespace {

// Byte offsets of the public header block fields (§2.4, table 3).
constexpr std::size_t kVersionMajor = 24, kSystemId = 26, kSoftware = 58, kDay = 90, kHeaderSize = 94,
                      kPointOffset = 96, kVlrCount = 100, kFormat = 104, kRecordLength = 105, kLegacyCount = 107,
                      kLegacyByReturn = 111, kScale = 131, kOffset = 155, kBounds = 179, kWaveform = 227,
                      kEvlrStart = 235, kEvlrCount = 243, kCount64 = 247, kByReturn64 = 255;
constexpr std::size_t kVlrHeader = 54, kEvlrHeader = 60;

template <typename T>
T get(std::string_view b, std::size_t at) {
  return load_scalar<T>(b.data() + at, Endian::Little);
}

// Host order is little-endian (static_assert in las.cpp too): LAS is little-endian throughout.
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the LAS writer stores host-order scalars");
template <typename T>
void put(std::string& b, std::size_t at, T v) {
  std::memcpy(b.data() + at, &v, sizeof(T));
}

// Fixed-width text fields are NUL padded; a full-width field has no terminator.
std::string get_text(std::string_view b, std::size_t at, std::size_t width) {
  std::string_view s = b.substr(at, width);
  return std::string(s.substr(0, s.find('\0')));
}
void put_text(std::string& b, std::size_t at, std::size_t width, const std::string& s) {
  std::memcpy(b.data() + at, s.data(), std::min(width, s.size()));
}

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

[[noreturn]] void bad_field(const std::string& name, const std::string& field, const std::string& value,
                            const std::string& problem) {
  throw InputError(name, "", "header field '" + field + "' = " + value + " " + problem);
}

[[noreturn]] void laz_error(const std::string& name, const std::string& why) {
  throw InputError(name, "", "LAZ not supported yet (" + why +
                                 "); decompress it first, e.g. with 'pdal translate in.laz out.las' or 'laszip'");
}

bool is_laszip_vlr(const LasVlr& v) { return v.user_id == "laszip encoded" && v.record_id == 22204; }

LasVlr parse_record(std::string_view b, std::size_t at, bool extended, std::uint64_t& payload_length) {
  LasVlr v;
  v.reserved = get<std::uint16_t>(b, at);
  v.user_id = get_text(b, at + 2, 16);
  v.record_id = get<std::uint16_t>(b, at + 18);
  payload_length = extended ? get<std::uint64_t>(b, at + 20) : get<std::uint16_t>(b, at + 20);
  v.description = get_text(b, at + (extended ? 28 : 22), 32);
  return v;
}

void put_record_header(std::string& b, std::size_t at, const LasVlr& v, bool extended) {
  put(b, at, v.reserved);
  put_text(b, at + 2, 16, v.user_id);
  put(b, at + 18, v.record_id);
  if (extended) {
    put(b, at + 20, static_cast<std::uint64_t>(v.payload.size()));
  } else {
    put(b, at + 20, static_cast<std::uint16_t>(v.payload.size()));
  }
  put_text(b, at + (extended ? 28 : 22), 32, v.description);
}

const LasVlr* find_vlr(const LasHeader& h, const char* user_id, std::uint16_t record_id) {
  for (const auto* list : {&h.vlrs, &h.evlrs}) {
    for (const LasVlr& v : *list) {
      if (v.user_id == user_id && v.record_id == record_id) return &v;
    }
  }
  return nullptr;
}

}  // namespace

std::uint16_t las_header_size(int version_minor) { return version_minor >= 4 ? 375 : version_minor == 3 ? 235 : 227; }

std::uint16_t las_point_record_min_length(int format) {
  static constexpr std::uint16_t kLength[] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  return format >= 0 && format <= 10 ? kLength[format] : 0;
}

bool las_format_allowed(int format, int version_minor) {
  if (format <= 1) return true;
  if (format <= 3) return version_minor >= 2;
  if (format <= 5) return version_minor >= 3;
  return format <= 10 && version_minor >= 4;
}

namespace {

/// The fields of the 1.0 public header block (the first 227 bytes, which `b` must hold), and the
/// version check (the size of the rest depends on it). The point data format is left to
/// set_point_format.
LasHeader read_public_header_fields(std::string_view b, const std::string& name) {
  LasHeader h;
  h.file_source_id = get<std::uint16_t>(b, 4);
  h.global_encoding = get<std::uint16_t>(b, 6);
  std::memcpy(h.project_guid.data(), b.data() + 8, 16);
  h.version_major = static_cast<std::uint8_t>(b[kVersionMajor]);
  h.version_minor = static_cast<std::uint8_t>(b[kVersionMajor + 1]);
  if (h.version_major != 1 || h.version_minor > 4) {
    bad_field(name, "version", h.version(), "is unsupported; georeg reads LAS 1.0–1.4");
  }
  h.system_identifier = get_text(b, kSystemId, 32);
  h.generating_software = get_text(b, kSoftware, 32);
  h.creation_day = get<std::uint16_t>(b, kDay);
  h.creation_year = get<std::uint16_t>(b, kDay + 2);
  h.header_size = get<std::uint16_t>(b, kHeaderSize);
  h.point_data_offset = get<std::uint32_t>(b, kPointOffset);
  h.vlr_count = get<std::uint32_t>(b, kVlrCount);
  h.point_record_length = get<std::uint16_t>(b, kRecordLength);
  h.legacy_point_count = get<std::uint32_t>(b, kLegacyCount);
  for (int r = 0; r < 5; ++r) h.legacy_points_by_return[r] = get<std::uint32_t>(b, kLegacyByReturn + 4 * r);
  for (int a = 0; a < 3; ++a) {
    h.scale[a] = get<double>(b, kScale + 8 * a);
    h.offset[a] = get<double>(b, kOffset + 8 * a);
    h.max[a] = get<double>(b, kBounds + 16 * a);
    h.min[a] = get<double>(b, kBounds + 16 * a + 8);
  }
  return h;
}

/// Header size and point data offset against the version's header block, the bytes read and the
/// file size.
void check_header_extent(const LasHeader& h, std::size_t bytes_read, std::uint64_t file_size, const std::string& name) {
  const std::uint16_t min_header = las_header_size(h.version_minor);
  if (h.header_size < min_header) {
    bad_field(name, "header size", std::to_string(h.header_size),
              "is smaller than the LAS " + h.version() + " public header block (" + std::to_string(min_header) + " bytes)");
  }
  if (h.header_size > file_size) {
    bad_field(name, "header size", std::to_string(h.header_size),
              "is beyond the end of the file (" + std::to_string(file_size) + " bytes)");
  }
  if (bytes_read < min_header) {
    throw InputError(name, "", "truncated public header block: " + std::to_string(bytes_read) + " of " +
                                   std::to_string(min_header) + " bytes");
  }
  if (h.point_data_offset < h.header_size) {
    bad_field(name, "point data offset", std::to_string(h.point_data_offset),
              "is smaller than the header size " + std::to_string(h.header_size));
  }
  if (h.point_data_offset > file_size) {
    bad_field(name, "point data offset", std::to_string(h.point_data_offset),
              "is beyond the end of the file (" + std::to_string(file_size) + " bytes)");
  }
}

/// Sets the point data format from its raw byte, refusing LAZ, unknown formats, formats the
/// version does not have and records shorter than the format's minimum.
void set_point_format(LasHeader& h, std::uint8_t raw_format, const std::string& name) {
  // Bits 7 and 6 of the format byte mark LASzip-compressed point data (LASzip spec; not in R15).
  if (raw_format & 0xC0) laz_error(name, "point data format byte " + std::to_string(raw_format) + " has the compression bit set");
  h.point_format = raw_format;
  if (h.point_format > 10) {
    bad_field(name, "point data format", std::to_string(h.point_format), "is unknown; LAS 1.4 defines formats 0–10");
  }
  if (!las_format_allowed(h.point_format, h.version_minor)) {
    bad_field(name, "point data format", std::to_string(h.point_format), "does not exist in LAS " + h.version());
  }
  const std::uint16_t min_length = las_point_record_min_length(h.point_format);
  if (h.point_record_length < min_length) {
    bad_field(name, "point data record length", std::to_string(h.point_record_length),
              "is smaller than the minimum " + std::to_string(min_length) + " for point data format " +
                  std::to_string(h.point_format));
  }
}

/// A negative scale mirrors the axis; a denormal one cannot encode a coordinate (every integer
/// maps to ~0). Both parse, and both are named.
void warn_about_scales(LasHeader& h, const std::string& name) {
  const char* axis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (h.scale[a] < 0.0) {
      h.warnings.push_back(name + ": " + axis[a] + " scale factor " + num(h.scale[a]) + " is negative: the axis is mirrored");
    } else if (std::fpclassify(h.scale[a]) == FP_SUBNORMAL) {
      h.warnings.push_back(name + ": " + axis[a] + " scale factor " + num(h.scale[a]) +
                           " is denormal: coordinates collapse to zero");
    }
  }
}

void check_scales_and_offsets(const LasHeader& h, const std::string& name) {
  const char* axis[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(h.scale[a]) || h.scale[a] == 0.0) {
      bad_field(name, std::string(axis[a]) + " scale factor", num(h.scale[a]), "must be finite and non-zero");
    }
    if (!std::isfinite(h.offset[a])) bad_field(name, std::string(axis[a]) + " offset", num(h.offset[a]), "must be finite");
  }
}

/// The point counts (the 64-bit ones of 1.4 where filled) and the 1.3/1.4 EVLR fields.
void read_point_counts(LasHeader& h, std::string_view b) {
  h.point_count = h.legacy_point_count;
  for (int r = 0; r < 5; ++r) h.points_by_return[r] = h.legacy_points_by_return[r];
  if (h.version_minor >= 3) h.waveform_start = get<std::uint64_t>(b, kWaveform);
  if (h.version_minor >= 4) {
    h.evlr_start = get<std::uint64_t>(b, kEvlrStart);
    h.evlr_count = get<std::uint32_t>(b, kEvlrCount);
    const std::uint64_t count64 = get<std::uint64_t>(b, kCount64);
    // §2.4: the 64-bit fields hold the counts in 1.4; a few writers fill only the legacy ones.
    if (count64 != 0 || h.legacy_point_count == 0) {
      h.point_count = count64;
      for (int r = 0; r < 15; ++r) h.points_by_return[r] = get<std::uint64_t>(b, kByReturn64 + 8 * r);
    }
  }
}

}  // namespace

LasHeader parse_las_header(std::string_view b, std::uint64_t file_size, const std::string& name) {
  if (b.size() < 227) {
    throw InputError(name, "", "file is " + std::to_string(b.size()) +
                                   " bytes, smaller than the 227-byte LAS public header block (§2.4)");
  }
  if (b.substr(0, 4) != "LASF") {
    bad_field(name, "file signature", "'" + std::string(b.substr(0, 4)) + "'", "is not 'LASF': not a LAS file");
  }
  LasHeader h = read_public_header_fields(b, name);
  const std::uint8_t raw_format = static_cast<std::uint8_t>(b[kFormat]);
  check_header_extent(h, b.size(), file_size, name);
  set_point_format(h, raw_format, name);
  check_scales_and_offsets(h, name);
  warn_about_scales(h, name);
  read_point_counts(h, b);
  return h;
}

void check_las_point_data(const LasHeader& h, std::uint64_t file_size, const std::string& name) {
  // Division, not multiplication: an absurd count must not overflow into a plausible size.
  const std::uint64_t room = (file_size - h.point_data_offset) / h.point_record_length;
  if (h.point_count > room) {
    bad_field(name, "number of point records", std::to_string(h.point_count),
              "needs " + std::to_string(h.point_record_length) + " bytes each but only " +
                  std::to_string(file_size - h.point_data_offset) + " bytes follow the point data offset (room for " +
                  std::to_string(room) + ")");
  }
  if (h.evlr_count > 0) {
    const std::uint64_t points_end = h.point_data_offset + h.point_count * h.point_record_length;
    if (h.evlr_start < points_end || h.evlr_start > file_size) {
      bad_field(name, "start of first extended variable length record", std::to_string(h.evlr_start),
                "does not lie between the end of the point data (" + std::to_string(points_end) +
                    ") and the end of the file (" + std::to_string(file_size) + ")");
    }
  }
}

void parse_las_vlrs(std::string_view b, LasHeader& h, const std::string& name) {
  std::size_t at = h.header_size;
  h.vlrs.clear();
  for (std::uint32_t i = 0; i < h.vlr_count; ++i) {
    const std::string where = "VLR " + std::to_string(i) + " at byte " + std::to_string(at);
    if (at + kVlrHeader > h.point_data_offset || at + kVlrHeader > b.size()) {
      throw InputError(name, where, "its 54-byte header runs past the point data offset " +
                                        std::to_string(h.point_data_offset) + " (header field 'number of variable length records' = " +
                                        std::to_string(h.vlr_count) + ")");
    }
    std::uint64_t length = 0;
    LasVlr v = parse_record(b, at, false, length);
    at += kVlrHeader;
    if (at + length > h.point_data_offset || at + length > b.size()) {
      throw InputError(name, where, "record length after header " + std::to_string(length) +
                                        " runs past the point data offset " + std::to_string(h.point_data_offset));
    }
    v.payload.assign(b.data() + at, length);
    at += length;
    if (is_laszip_vlr(v)) laz_error(name, "laszip encoded VLR 22204");
    h.vlrs.push_back(std::move(v));
  }
}

std::uint64_t las_evlr_offset(const LasHeader& h) {
  if (h.version_minor >= 4) return h.evlr_count > 0 ? h.evlr_start : 0;
  return h.version_minor == 3 ? h.waveform_start : 0;
}

void parse_las_evlrs(std::string_view tail, std::uint64_t tail_start, LasHeader& h, const std::string& name) {
  h.evlrs.clear();
  // A 1.3 file has at most one EVLR: the waveform data packet record at waveform_start.
  const std::uint32_t count = h.version_minor >= 4 ? h.evlr_count : (h.waveform_start != 0 ? 1 : 0);
  std::uint64_t at = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::string where = "EVLR " + std::to_string(i) + " at byte " + std::to_string(tail_start + at);
    if (at + kEvlrHeader > tail.size()) throw InputError(name, where, "its 60-byte header runs past the end of the file");
    std::uint64_t length = 0;
    LasVlr v = parse_record(tail, at, true, length);
    at += kEvlrHeader;
    if (length > tail.size() - at) {
      throw InputError(name, where, "record length after header " + std::to_string(length) + " runs past the end of the file");
    }
    v.payload.assign(tail.data() + at, length);
    at += length;
    if (is_laszip_vlr(v)) laz_error(name, "laszip encoded EVLR 22204");
    h.evlrs.push_back(std::move(v));
  }
}

std::string encode_las_header(const LasHeader& h) {
  std::string b(h.header_size, '\0');
  std::memcpy(b.data(), "LASF", 4);
  put(b, 4, h.file_source_id);
  put(b, 6, h.global_encoding);
  std::memcpy(b.data() + 8, h.project_guid.data(), 16);
  b[kVersionMajor] = static_cast<char>(h.version_major);
  b[kVersionMajor + 1] = static_cast<char>(h.version_minor);
  put_text(b, kSystemId, 32, h.system_identifier);
  put_text(b, kSoftware, 32, h.generating_software);
  put(b, kDay, h.creation_day);
  put(b, kDay + 2, h.creation_year);
  put(b, kHeaderSize, h.header_size);
  put(b, kPointOffset, h.point_data_offset);
  put(b, kVlrCount, static_cast<std::uint32_t>(h.vlrs.size()));
  b[kFormat] = static_cast<char>(h.point_format);
  put(b, kRecordLength, h.point_record_length);
  put(b, kLegacyCount, h.legacy_point_count);
  for (int r = 0; r < 5; ++r) put(b, kLegacyByReturn + 4 * r, h.legacy_points_by_return[r]);
  for (int a = 0; a < 3; ++a) {
    put(b, kScale + 8 * a, h.scale[a]);
    put(b, kOffset + 8 * a, h.offset[a]);
    put(b, kBounds + 16 * a, h.max[a]);
    put(b, kBounds + 16 * a + 8, h.min[a]);
  }
  if (h.version_minor >= 3) put(b, kWaveform, h.waveform_start);
  if (h.version_minor >= 4) {
    put(b, kEvlrStart, h.evlr_start);
    put(b, kEvlrCount, h.evlr_count);
    put(b, kCount64, h.point_count);
    for (int r = 0; r < 15; ++r) put(b, kByReturn64 + 8 * r, h.points_by_return[r]);
  }
  for (const LasVlr& v : h.vlrs) {
    const std::size_t at = b.size();
    b.resize(at + kVlrHeader);
    put_record_header(b, at, v, false);
    b += v.payload;
  }
  return b;
}

std::string encode_las_evlr(const LasVlr& v) {
  std::string b(kEvlrHeader, '\0');
  put_record_header(b, 0, v, true);
  return b + v.payload;
}

std::optional<std::string> las_wkt(const LasHeader& h) {
  const LasVlr* v = find_vlr(h, "LASF_Projection", 2112);
  if (!v) return std::nullopt;
  return v->payload.substr(0, v->payload.find('\0'));
}

LasVlr make_las_wkt_vlr(const std::string& wkt) {
  LasVlr v;
  v.user_id = "LASF_Projection";
  v.record_id = 2112;
  v.description = "OGC WKT Coordinate System";
  v.payload = wkt + '\0';
  return v;
}

std::optional<GeoTiffKeys> las_geotiff_keys(const LasHeader& h, const std::string& name) {
  const LasVlr* dir = find_vlr(h, "LASF_Projection", 34735);
  if (!dir) return std::nullopt;
  const std::string_view p = dir->payload;
  if (p.size() < 8) throw InputError(name, "GeoKeyDirectoryTag record 34735", "shorter than its 8-byte header");
  GeoTiffKeys k;
  k.key_directory_version = get<std::uint16_t>(p, 0);
  k.key_revision = get<std::uint16_t>(p, 2);
  k.minor_revision = get<std::uint16_t>(p, 4);
  const std::uint16_t n = get<std::uint16_t>(p, 6);
  if (p.size() < 8 + 8u * n) {
    throw InputError(name, "GeoKeyDirectoryTag record 34735",
                     "number of keys " + std::to_string(n) + " needs " + std::to_string(8 + 8 * n) +
                         " bytes, the record has " + std::to_string(p.size()));
  }
  for (std::uint16_t i = 0; i < n; ++i) {
    const std::size_t at = 8 + 8u * i;
    k.keys.push_back({get<std::uint16_t>(p, at), get<std::uint16_t>(p, at + 2), get<std::uint16_t>(p, at + 4),
                      get<std::uint16_t>(p, at + 6)});
  }
  if (const LasVlr* d = find_vlr(h, "LASF_Projection", 34736)) {
    for (std::size_t at = 0; at + 8 <= d->payload.size(); at += 8) k.double_params.push_back(get<double>(d->payload, at));
  }
  if (const LasVlr* a = find_vlr(h, "LASF_Projection", 34737)) k.ascii_params = a->payload;
  return k;
}

std::vector<LasExtraBytes> las_extra_bytes(const LasHeader& h, const std::string& name) {
  std::vector<LasExtraBytes> out;
  const LasVlr* v = find_vlr(h, "LASF_Spec", 4);
  if (!v) return out;
  constexpr std::size_t kDescriptor = 192;  // §2.5.2.4, table 24
  if (v->payload.size() % kDescriptor != 0) {
    throw InputError(name, "extra bytes record (LASF_Spec 4)",
                     "length " + std::to_string(v->payload.size()) + " is not a multiple of the 192-byte descriptor");
  }
  static constexpr std::size_t kTypeSize[] = {0, 1, 1, 2, 2, 4, 4, 8, 8, 4, 8};
  for (std::size_t at = 0; at < v->payload.size(); at += kDescriptor) {
    const std::string_view d = std::string_view(v->payload).substr(at, kDescriptor);
    LasExtraBytes e;
    e.data_type = static_cast<std::uint8_t>(d[2]);
    e.options = static_cast<std::uint8_t>(d[3]);
    e.name = get_text(d, 4, 32);
    for (int k = 0; k < 3; ++k) {
      std::memcpy(e.no_data[k].data(), d.data() + 40 + 8 * k, 8);
      std::memcpy(e.min[k].data(), d.data() + 64 + 8 * k, 8);
      std::memcpy(e.max[k].data(), d.data() + 88 + 8 * k, 8);
      e.scale[k] = get<double>(d, 112 + 8 * k);
      e.offset[k] = get<double>(d, 136 + 8 * k);
    }
    e.description = get_text(d, 160, 32);
    // Types 11–30 are the deprecated 2- and 3-element arrays of types 1–10 (§2.5.2.4, table 25).
    if (e.data_type == 0) {
      e.size = e.options;
    } else if (e.data_type <= 30) {
      e.size = kTypeSize[(e.data_type - 1) % 10 + 1] * (e.data_type <= 10 ? 1 : e.data_type <= 20 ? 2 : 3);
    } else {
      throw InputError(name, "extra bytes descriptor '" + e.name + "'", "data type " + std::to_string(e.data_type) + " is unknown");
    }
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace georeg::io
