#include "io/las.hpp"

#include "io/atomic_file.hpp"
#include "io/binary_field.hpp"
#include "io/error.hpp"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <limits>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace georeg::io {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "LAS records are decoded with host-order memcpy");

namespace {

// Where each optional field sits in the record (§2.6, tables 7–17); -1 = absent. Formats 0–5 share
// the 20-byte legacy core, 6–10 the 30-byte extended core (GPS time always present).
struct Layout {
  bool extended;
  int gps, rgb, nir, wave;
};
constexpr Layout kLayouts[11] = {
    {false, -1, -1, -1, -1}, {false, 20, -1, -1, -1}, {false, -1, 20, -1, -1}, {false, 20, 28, -1, -1},
    {false, 20, -1, -1, 28}, {false, 20, 28, -1, 34}, {true, 22, -1, -1, -1},  {true, 22, 30, -1, -1},
    {true, 22, 30, 36, -1},  {true, 22, -1, -1, 30},  {true, 22, 30, 36, 38},
};

template <typename T>
inline T ld(const char* p) {
  return load_scalar<T>(p, Endian::Little);  // a plain memcpy on little-endian hosts
}
template <typename T>
inline void st(char* p, T v) {
  std::memcpy(p, &v, sizeof(T));
}

// One loop per format, the layout known at compile time: no per-point branches on the format and
// no per-point calls, so the compiler turns each field into a load and a store.
template <int F>
void decode_format(const char* src, std::size_t stride, std::size_t n, LasPoint* out) {
  constexpr Layout L = kLayouts[F];
  for (std::size_t i = 0; i < n; ++i, src += stride) {
    LasPoint& p = out[i];
    p = kBlankLasPoint;  // absent fields: see kBlankLasPoint
    p.x = ld<std::int32_t>(src);
    p.y = ld<std::int32_t>(src + 4);
    p.z = ld<std::int32_t>(src + 8);
    p.intensity = ld<std::uint16_t>(src + 12);
    const auto b14 = static_cast<std::uint8_t>(src[14]), b15 = static_cast<std::uint8_t>(src[15]);
    if constexpr (!L.extended) {
      p.return_number = b14 & 7;
      p.number_of_returns = (b14 >> 3) & 7;
      p.scan_direction = (b14 >> 6) & 1;
      p.edge_of_flight_line = b14 >> 7;
      p.classification = b15 & 31;
      p.classification_flags = b15 >> 5;
      p.scan_angle = static_cast<std::int8_t>(src[16]);
      p.user_data = static_cast<std::uint8_t>(src[17]);
      p.point_source_id = ld<std::uint16_t>(src + 18);
    } else {
      p.return_number = b14 & 15;
      p.number_of_returns = b14 >> 4;
      p.classification_flags = b15 & 15;
      p.scanner_channel = (b15 >> 4) & 3;
      p.scan_direction = (b15 >> 6) & 1;
      p.edge_of_flight_line = b15 >> 7;
      p.classification = static_cast<std::uint8_t>(src[16]);
      p.user_data = static_cast<std::uint8_t>(src[17]);
      p.scan_angle = ld<std::int16_t>(src + 18);
      p.point_source_id = ld<std::uint16_t>(src + 20);
    }
    if constexpr (L.gps >= 0) p.gps_time = ld<double>(src + L.gps);
    if constexpr (L.rgb >= 0) {
      p.red = ld<std::uint16_t>(src + L.rgb);
      p.green = ld<std::uint16_t>(src + L.rgb + 2);
      p.blue = ld<std::uint16_t>(src + L.rgb + 4);
    }
    if constexpr (L.nir >= 0) p.nir = ld<std::uint16_t>(src + L.nir);
    if constexpr (L.wave >= 0) {
      p.wave_descriptor_index = static_cast<std::uint8_t>(src[L.wave]);
      p.wave_offset = ld<std::uint64_t>(src + L.wave + 1);
      p.wave_size = ld<std::uint32_t>(src + L.wave + 9);
      p.wave_return_location = ld<float>(src + L.wave + 13);
      p.wave_dx = ld<float>(src + L.wave + 17);
      p.wave_dy = ld<float>(src + L.wave + 21);
      p.wave_dz = ld<float>(src + L.wave + 25);
    }
  }
}

// Inverse of decode_format. Fields wider than the format's bits are masked (the writer checks
// return numbers and classes beforehand, so masking never hides data it was asked to keep).
template <int F>
void encode_format(const LasPoint* in, std::size_t n, std::size_t stride, char* dst) {
  constexpr Layout L = kLayouts[F];
  for (std::size_t i = 0; i < n; ++i, dst += stride) {
    const LasPoint& p = in[i];
    st(dst, p.x);
    st(dst + 4, p.y);
    st(dst + 8, p.z);
    st(dst + 12, p.intensity);
    if constexpr (!L.extended) {
      dst[14] = static_cast<char>((p.return_number & 7) | (p.number_of_returns & 7) << 3 | p.scan_direction << 6 |
                                  p.edge_of_flight_line << 7);
      dst[15] = static_cast<char>((p.classification & 31) | (p.classification_flags & 7) << 5);
      dst[16] = static_cast<char>(static_cast<std::int8_t>(p.scan_angle));
      dst[17] = static_cast<char>(p.user_data);
      st(dst + 18, p.point_source_id);
    } else {
      dst[14] = static_cast<char>((p.return_number & 15) | (p.number_of_returns & 15) << 4);
      dst[15] = static_cast<char>((p.classification_flags & 15) | (p.scanner_channel & 3) << 4 |
                                  p.scan_direction << 6 | p.edge_of_flight_line << 7);
      dst[16] = static_cast<char>(p.classification);
      dst[17] = static_cast<char>(p.user_data);
      st(dst + 18, p.scan_angle);
      st(dst + 20, p.point_source_id);
    }
    if constexpr (L.gps >= 0) st(dst + L.gps, p.gps_time);
    if constexpr (L.rgb >= 0) {
      st(dst + L.rgb, p.red);
      st(dst + L.rgb + 2, p.green);
      st(dst + L.rgb + 4, p.blue);
    }
    if constexpr (L.nir >= 0) st(dst + L.nir, p.nir);
    if constexpr (L.wave >= 0) {
      dst[L.wave] = static_cast<char>(p.wave_descriptor_index);
      st(dst + L.wave + 1, p.wave_offset);
      st(dst + L.wave + 9, p.wave_size);
      st(dst + L.wave + 13, p.wave_return_location);
      st(dst + L.wave + 17, p.wave_dx);
      st(dst + L.wave + 21, p.wave_dy);
      st(dst + L.wave + 25, p.wave_dz);
    }
  }
}

using DecodeFn = void (*)(const char*, std::size_t, std::size_t, LasPoint*);
using EncodeFn = void (*)(const LasPoint*, std::size_t, std::size_t, char*);
constexpr DecodeFn kDecode[11] = {decode_format<0>, decode_format<1>, decode_format<2>, decode_format<3>,
                                  decode_format<4>, decode_format<5>, decode_format<6>, decode_format<7>,
                                  decode_format<8>, decode_format<9>, decode_format<10>};
constexpr EncodeFn kEncode[11] = {encode_format<0>, encode_format<1>, encode_format<2>, encode_format<3>,
                                  encode_format<4>, encode_format<5>, encode_format<6>, encode_format<7>,
                                  encode_format<8>, encode_format<9>, encode_format<10>};

// Decodes n records and splits off their extra bytes.
void decode_chunk(const LasHeader& h, const char* src, std::size_t n, LasPoints& out) {
  const std::size_t stride = h.point_record_length;
  const std::size_t core = las_point_record_min_length(h.point_format);
  out.records.resize(n);
  kDecode[h.point_format](src, stride, n, out.records.data());
  out.extra_bytes_per_point = stride - core;
  out.extra_bytes.resize(n * out.extra_bytes_per_point);
  if (out.extra_bytes_per_point > 0) {
    for (std::size_t i = 0; i < n; ++i) {
      std::memcpy(out.extra_bytes.data() + i * out.extra_bytes_per_point, src + i * stride + core,
                  out.extra_bytes_per_point);
    }
  }
}

constexpr std::size_t kChunk = 1 << 16;  // points per chunk in the whole-file helpers (~5 MB of records)

}  // namespace

bool LasPoint::operator==(const LasPoint& o) const {
  return x == o.x && y == o.y && z == o.z && intensity == o.intensity && return_number == o.return_number &&
         number_of_returns == o.number_of_returns && classification == o.classification &&
         classification_flags == o.classification_flags && scanner_channel == o.scanner_channel &&
         scan_direction == o.scan_direction && edge_of_flight_line == o.edge_of_flight_line &&
         user_data == o.user_data && scan_angle == o.scan_angle && point_source_id == o.point_source_id &&
         std::memcmp(&gps_time, &o.gps_time, sizeof(double)) == 0 && red == o.red && green == o.green &&
         blue == o.blue && nir == o.nir && wave_descriptor_index == o.wave_descriptor_index &&
         wave_offset == o.wave_offset && wave_size == o.wave_size &&
         std::memcmp(&wave_return_location, &o.wave_return_location, 4) == 0 &&
         std::memcmp(&wave_dx, &o.wave_dx, 4) == 0 && std::memcmp(&wave_dy, &o.wave_dy, 4) == 0 &&
         std::memcmp(&wave_dz, &o.wave_dz, 4) == 0;
}

bool las_format_has_gps_time(int format) { return format >= 0 && format <= 10 && kLayouts[format].gps >= 0; }
bool las_format_has_rgb(int format) { return format >= 0 && format <= 10 && kLayouts[format].rgb >= 0; }

// ---- reader -------------------------------------------------------------------------------------

LasReader::LasReader(const std::string& path) : name_(path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw InputError(path, "", std::string("cannot open file: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd_);
    throw InputError(path, "", "not a regular file");
  }
  try {
    open_common(static_cast<std::uint64_t>(st.st_size));
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

LasReader::LasReader(std::string_view bytes, const std::string& name) : name_(name), memory_(bytes) {
  open_common(bytes.size());
}

LasReader::~LasReader() {
  if (fd_ >= 0) ::close(fd_);
}

void LasReader::read_at(std::uint64_t offset, std::size_t n, std::string& dst) const {
  dst.resize(n);
  if (fd_ < 0) {
    std::memcpy(dst.data(), memory_.data() + offset, n);  // callers stay within the checked size
    return;
  }
  std::size_t done = 0;
  while (done < n) {
    const ssize_t got = ::pread(fd_, dst.data() + done, n - done, static_cast<off_t>(offset + done));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) {
      throw InputError(name_, "byte " + std::to_string(offset + done),
                       got == 0 ? "unexpected end of file (did it shrink while reading?)"
                                : std::string("read failed: ") + std::strerror(errno));
    }
    done += static_cast<std::size_t>(got);
  }
}

void LasReader::open_common(std::uint64_t file_size) {
  if (file_size == 0) throw InputError(name_, "", "file is empty, expected a LAS file");
  std::string bytes;
  read_at(0, static_cast<std::size_t>(std::min<std::uint64_t>(file_size, 375)), bytes);
  header_ = parse_las_header(bytes, file_size, name_);
  read_at(0, header_.point_data_offset, bytes);
  parse_las_vlrs(bytes, header_, name_);
  check_las_point_data(header_, file_size, name_);
  const std::uint64_t evlr_at = las_evlr_offset(header_);
  if (evlr_at != 0) {
    const std::uint64_t points_end =
        header_.point_data_offset + header_.point_count * header_.point_record_length;
    if (evlr_at < points_end || evlr_at > file_size) {
      throw InputError(name_, "",
                       "header field 'start of waveform data packet record' = " + std::to_string(evlr_at) +
                           " does not lie between the end of the point data (" + std::to_string(points_end) +
                           ") and the end of the file (" + std::to_string(file_size) + ")");
    }
    read_at(evlr_at, static_cast<std::size_t>(file_size - evlr_at), bytes);
    parse_las_evlrs(bytes, evlr_at, header_, name_);
  }
}

std::size_t LasReader::read_chunk(std::size_t max_points, LasPoints& out) {
  const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(max_points, points_left()));
  const std::uint64_t at = header_.point_data_offset + next_ * header_.point_record_length;
  const std::size_t bytes = n * header_.point_record_length;
  const char* src = nullptr;
  if (fd_ < 0) {
    src = memory_.data() + at;  // decode in place: the header checks proved the points are there
  } else {
    read_at(at, bytes, buffer_);
    src = buffer_.data();
  }
  decode_chunk(header_, src, n, out);
  next_ += n;
  return n;
}

// ---- writer -------------------------------------------------------------------------------------

struct LasWriter::Impl {
  explicit Impl(const std::string& path) : file(path) {}
  AtomicFile file;
  std::string buffer;
  std::int32_t lo[3] = {INT32_MAX, INT32_MAX, INT32_MAX};
  std::int32_t hi[3] = {INT32_MIN, INT32_MIN, INT32_MIN};
  std::uint64_t count = 0;
  std::array<std::uint64_t, 15> by_return{};
  bool closed = false;
};

LasWriter::LasWriter(const std::string& path, const LasHeader& header) : path_(path), header_(header) {
  LasHeader& h = header_;
  const auto bad = [&](const std::string& field, const std::string& value, const std::string& problem) {
    throw InputError(path, "", "header field '" + field + "' = " + value + " " + problem);
  };
  if (h.version_major != 1 || h.version_minor > 4) bad("version", h.version(), "cannot be written; expected 1.0–1.4");
  if (h.point_format > 10 || !las_format_allowed(h.point_format, h.version_minor)) {
    bad("point data format", std::to_string(h.point_format), "cannot be written in LAS " + h.version());
  }
  if (h.point_record_length < las_point_record_min_length(h.point_format)) {
    bad("point data record length", std::to_string(h.point_record_length),
        "is smaller than the minimum " + std::to_string(las_point_record_min_length(h.point_format)) +
            " for point data format " + std::to_string(h.point_format));
  }
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(h.scale[a]) || h.scale[a] == 0.0 || !std::isfinite(h.offset[a])) {
      bad("scale/offset", std::to_string(h.scale[a]) + "/" + std::to_string(h.offset[a]), "is not finite with a non-zero scale");
    }
  }
  if (h.version_minor < 4 && h.evlrs.size() > 1) {
    bad("number of EVLRs", std::to_string(h.evlrs.size()), "is more than LAS " + h.version() + " holds (one: the waveform record)");
  }
  h.header_size = las_header_size(h.version_minor);
  std::uint64_t offset = h.header_size;
  for (const LasVlr& v : h.vlrs) {
    if (v.payload.size() > 65535) bad("VLR '" + v.user_id + "' length", std::to_string(v.payload.size()), "exceeds 65535 bytes; use an EVLR");
    offset += 54 + v.payload.size();
  }
  if (offset > UINT32_MAX) bad("point data offset", std::to_string(offset), "exceeds 32 bits");
  h.point_data_offset = static_cast<std::uint32_t>(offset);
  h.vlr_count = static_cast<std::uint32_t>(h.vlrs.size());
  impl_ = std::make_unique<Impl>(path);
  // Placeholder header: close() rewrites it with the counts and bounds.
  const std::string head = encode_las_header(h);
  impl_->file.stream().write(head.data(), static_cast<std::streamsize>(head.size()));
}

LasWriter::~LasWriter() = default;  // an unclosed AtomicFile removes its temporary file

void LasWriter::write(const LasPoints& points) {
  if (impl_->closed) throw std::logic_error("LasWriter::write after close");
  const std::size_t stride = header_.point_record_length;
  const std::size_t core = las_point_record_min_length(header_.point_format);
  if (points.extra_bytes_per_point != stride - core || points.extra_bytes.size() != points.size() * (stride - core)) {
    throw InputError(path_, "", "points carry " + std::to_string(points.extra_bytes_per_point) +
                                    " extra bytes each, the header's record length " + std::to_string(stride) +
                                    " asks for " + std::to_string(stride - core));
  }
  const std::size_t n = points.size();
  const bool extended = header_.point_format >= 6;
  const unsigned max_return = extended ? 15 : 5;
  for (std::size_t i = 0; i < n; ++i) {
    const LasPoint& p = points.records[i];
    impl_->lo[0] = std::min(impl_->lo[0], p.x), impl_->hi[0] = std::max(impl_->hi[0], p.x);
    impl_->lo[1] = std::min(impl_->lo[1], p.y), impl_->hi[1] = std::max(impl_->hi[1], p.y);
    impl_->lo[2] = std::min(impl_->lo[2], p.z), impl_->hi[2] = std::max(impl_->hi[2], p.z);
    if (p.return_number >= 1 && p.return_number <= max_return) ++impl_->by_return[p.return_number - 1];
    if (!extended && (p.classification > 31 || p.return_number > 7 || p.number_of_returns > 7)) {
      throw InputError(path_, "point " + std::to_string(impl_->count + i),
                       "classification " + std::to_string(p.classification) + " / return " +
                           std::to_string(p.return_number) + " of " + std::to_string(p.number_of_returns) +
                           " does not fit point data format " + std::to_string(header_.point_format) +
                           " (5-bit class, 3-bit returns); use format 6–10");
    }
  }
  std::string& buf = impl_->buffer;
  buf.assign(n * stride, '\0');
  kEncode[header_.point_format](points.records.data(), n, stride, buf.data());
  for (std::size_t i = 0; i < n && core < stride; ++i) {
    std::memcpy(buf.data() + i * stride + core, points.extra_bytes.data() + i * (stride - core), stride - core);
  }
  impl_->file.stream().write(buf.data(), static_cast<std::streamsize>(buf.size()));
  impl_->count += n;
}

void LasWriter::close() {
  if (impl_->closed) return;
  LasHeader& h = header_;
  std::ostream& out = impl_->file.stream();
  h.point_count = impl_->count;
  h.points_by_return = impl_->by_return;
  // §2.4: legacy counts stay 0 for formats 6–10 and when the counts exceed 32 bits or 5 returns.
  const bool legacy_ok = h.point_format < 6 && h.point_count <= UINT32_MAX;
  h.legacy_point_count = legacy_ok ? static_cast<std::uint32_t>(h.point_count) : 0;
  for (int r = 0; r < 5; ++r) h.legacy_points_by_return[r] = legacy_ok ? static_cast<std::uint32_t>(h.points_by_return[r]) : 0;
  if (h.version_minor < 4 && !legacy_ok) {
    throw InputError(path_, "", std::to_string(h.point_count) + " points exceed the 32-bit count of LAS " + h.version() + "; write LAS 1.4");
  }
  for (int a = 0; a < 3; ++a) {
    const bool any = impl_->count > 0;
    h.min[a] = any ? impl_->lo[a] * h.scale[a] + h.offset[a] : 0.0;
    h.max[a] = any ? impl_->hi[a] * h.scale[a] + h.offset[a] : 0.0;
  }
  // EVLRs follow the points (§2.7); the 1.3 waveform record is found through waveform_start.
  const std::uint64_t evlr_at = h.point_data_offset + h.point_count * h.point_record_length;
  h.evlr_count = h.version_minor >= 4 ? static_cast<std::uint32_t>(h.evlrs.size()) : 0;
  h.evlr_start = h.evlrs.empty() ? 0 : evlr_at;
  h.waveform_start = 0;
  std::uint64_t at = evlr_at;
  for (const LasVlr& v : h.evlrs) {
    if (v.record_id == 65535 && h.waveform_start == 0 && h.version_minor >= 3) h.waveform_start = at;
    const std::string bytes = encode_las_evlr(v);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    at += bytes.size();
  }
  if (h.version_minor == 3 && !h.evlrs.empty()) h.waveform_start = evlr_at;
  const std::string head = encode_las_header(h);
  out.seekp(0);
  out.write(head.data(), static_cast<std::streamsize>(head.size()));
  impl_->file.commit();
  impl_->closed = true;
}

// ---- whole files and PointCloud -----------------------------------------------------------------

LasFile read_las_file(const std::string& path) {
  LasReader reader(path);
  LasFile f;
  f.header = reader.header();
  // One read of the exact size: the count was checked against the file size.
  reader.read_chunk(static_cast<std::size_t>(reader.points_left()), f.points);
  return f;
}

void write_las_file(const std::string& path, const LasFile& file) {
  LasWriter writer(path, file.header);
  writer.write(file.points);
  writer.close();
}

void append_las_points(const LasHeader& h, const std::vector<LasPoint>& records, int rgb_shift, PointCloud& cloud) {
  const bool gps = las_format_has_gps_time(h.point_format), rgb = las_format_has_rgb(h.point_format);
  // Resize once and fill by index: push_back per attribute costs a capacity check per value.
  const std::size_t base = cloud.size(), n = records.size();
  cloud.points.resize(base + n);
  cloud.intensity.resize(base + n);
  if (gps) cloud.time.resize(base + n);
  if (rgb) cloud.rgb.resize(base + n);
  for (std::size_t i = 0; i < n; ++i) {
    const LasPoint& p = records[i];
    cloud.points[base + i] = Eigen::Vector3d(p.x * h.scale[0] + h.offset[0], p.y * h.scale[1] + h.offset[1],
                                             p.z * h.scale[2] + h.offset[2]);
    cloud.intensity[base + i] = p.intensity;
    if (gps) cloud.time[base + i] = p.gps_time;
    if (rgb) {
      cloud.rgb[base + i] = {static_cast<std::uint8_t>(p.red >> rgb_shift), static_cast<std::uint8_t>(p.green >> rgb_shift),
                             static_cast<std::uint8_t>(p.blue >> rgb_shift)};
    }
  }
}

namespace {
PointCloud read_cloud(LasReader& reader) {
  const LasHeader& h = reader.header();
  PointCloud cloud;
  cloud.warnings = h.warnings;
  const std::size_t n = static_cast<std::size_t>(h.point_count);
  // Whole-file capacity up front (the count was checked against the file size): growing by
  // doubling would copy and re-fault every vector several times.
  cloud.points.reserve(n);
  cloud.intensity.reserve(n);
  if (las_format_has_gps_time(h.point_format)) cloud.time.reserve(n);
  if (las_format_has_rgb(h.point_format)) cloud.rgb.reserve(n);
  LasPoints chunk;
  // Colour depth is a property of the whole file (8-bit writers store 0–255 unscaled), so decide
  // after the last point: keep the 16-bit values until then.
  std::vector<std::array<std::uint16_t, 3>> rgb16;
  if (las_format_has_rgb(h.point_format)) rgb16.reserve(n);
  std::uint16_t rgb_max = 0;
  while (reader.read_chunk(kChunk, chunk) > 0) {
    append_las_points(h, chunk.records, 0, cloud);
    if (las_format_has_rgb(h.point_format)) {
      for (const LasPoint& p : chunk.records) {
        rgb16.push_back({p.red, p.green, p.blue});
        rgb_max = std::max({rgb_max, p.red, p.green, p.blue});
      }
    }
  }
  const int shift = rgb_max < 256 ? 0 : 8;
  for (std::size_t i = 0; i < rgb16.size(); ++i) {
    for (int c = 0; c < 3; ++c) cloud.rgb[i][c] = static_cast<std::uint8_t>(rgb16[i][c] >> shift);
  }
  return cloud;
}
}  // namespace

PointCloud read_las(const std::string& path) {
  LasReader reader(path);
  return read_cloud(reader);
}

PointCloud read_las_bytes(std::string_view bytes, const std::string& name) {
  LasReader reader(bytes, name);
  return read_cloud(reader);
}

void LasWriteOptions::validate() const {
  if (version_minor < 2 || version_minor > 4) {
    throw std::invalid_argument("LasWriteOptions.version_minor = " + std::to_string(version_minor) + ": expected 2, 3 or 4 (LAS 1.2–1.4)");
  }
  if (point_format != -1 && (point_format < 0 || !las_format_allowed(point_format, version_minor))) {
    throw std::invalid_argument("LasWriteOptions.point_format = " + std::to_string(point_format) +
                                " does not exist in LAS 1." + std::to_string(version_minor));
  }
  if (!(resolution > 0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("LasWriteOptions.resolution = " + std::to_string(resolution) + ": expected a positive length [m]");
  }
}

namespace {

/// The header of a new file: version, point format (the smallest that holds the cloud's
/// attributes unless one is asked for), identification and the WKT VLR; scale and offset are
/// set later from the coordinates.
LasHeader new_las_header(const PointCloud& cloud, const LasWriteOptions& options) {
  LasHeader h;
  h.version_minor = static_cast<std::uint8_t>(options.version_minor);
  int format = options.point_format;
  if (format < 0) {
    format = options.version_minor >= 4 ? (cloud.has_rgb() ? 7 : 6)
                                        : (cloud.has_time() ? 1 : 0) + (cloud.has_rgb() ? 2 : 0);
  }
  h.point_format = static_cast<std::uint8_t>(format);
  h.point_record_length = las_point_record_min_length(format);
  h.system_identifier = options.system_identifier;
  h.generating_software = options.generating_software;
  if (options.adjusted_standard_gps_time) h.global_encoding |= kLasAdjustedStandardGpsTime;
  if (!options.wkt.empty()) {
    h.global_encoding |= kLasWkt;
    h.vlrs.push_back(make_las_wkt_vlr(options.wkt));
  }
  return h;
}

/// Per-axis minimum and maximum of the cloud's coordinates (zero for an empty cloud); refuses a
/// non-finite coordinate.
void coordinate_bounds(const std::string& path, const PointCloud& cloud, std::array<double, 3>& lo,
                       std::array<double, 3>& hi) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d& q = cloud.points[i];
    if (!q.allFinite()) throw InputError(path, "point " + std::to_string(i), "non-finite coordinate cannot be stored in LAS");
    for (int a = 0; a < 3; ++a) {
      lo[a] = i == 0 ? q[a] : std::min(lo[a], q[a]);
      hi[a] = i == 0 ? q[a] : std::max(hi[a], q[a]);
    }
  }
}

/// Scale = resolution r; offset = the minimum rounded down to a round value (a multiple of 1 km,
/// else 1 m, else 1000 resolutions) as far as int32 can still span the range from there, and
/// the rounded mid-range only if even that fails (§2.4: x = raw · scale + offset).
void set_scale_and_offset(LasHeader& h, const std::string& path, const std::array<double, 3>& lo,
                          const std::array<double, 3>& hi, double r) {
  const char* axis = "xyz";
  const auto fits = [r](double lo_v, double hi_v, double off) {
    return (hi_v - off) / r <= INT32_MAX - 1.0 && (lo_v - off) / r >= INT32_MIN + 1.0;
  };
  for (int a = 0; a < 3; ++a) {
    double off = 0;
    bool ok = false;
    for (double step : {1000.0, 1.0, 1000 * r}) {
      off = std::floor(lo[a] / step) * step;
      if ((ok = fits(lo[a], hi[a], off))) break;
    }
    if (!ok) {
      off = std::round((lo[a] + hi[a]) / 2 / (1000 * r)) * (1000 * r);
      ok = fits(lo[a], hi[a], off);
    }
    if (!ok) {
      throw InputError(path, "", std::string(1, axis[a]) + " range " + std::to_string(hi[a] - lo[a]) +
                                     " m needs more than the int32 coordinates of LAS at resolution " +
                                     std::to_string(r) + " m; choose a resolution >= " +
                                     std::to_string((hi[a] - lo[a]) / 4.0e9) + " m");
    }
    h.scale[a] = r;
    h.offset[a] = off;
  }
}

/// Point i of the cloud as a single-return LAS record at resolution r (GPS time and colour only
/// where the format has them).
void encode_record(const PointCloud& cloud, std::size_t i, const LasHeader& h, double r, bool gps, bool rgb,
                   LasPoint& p) {
  p.x = static_cast<std::int32_t>(std::llround((cloud.points[i].x() - h.offset[0]) / r));
  p.y = static_cast<std::int32_t>(std::llround((cloud.points[i].y() - h.offset[1]) / r));
  p.z = static_cast<std::int32_t>(std::llround((cloud.points[i].z() - h.offset[2]) / r));
  if (cloud.has_intensity()) {
    const float v = cloud.intensity[i];
    p.intensity = static_cast<std::uint16_t>(std::isfinite(v) ? std::clamp(std::lround(v), 0L, 65535L) : 0L);
  }
  p.return_number = 1;
  p.number_of_returns = 1;
  if (gps && cloud.has_time()) p.gps_time = cloud.time[i];
  if (rgb && cloud.has_rgb()) {
    p.red = static_cast<std::uint16_t>(cloud.rgb[i][0] * 257);
    p.green = static_cast<std::uint16_t>(cloud.rgb[i][1] * 257);
    p.blue = static_cast<std::uint16_t>(cloud.rgb[i][2] * 257);
  }
}

}  // namespace

void write_las(const std::string& path, const PointCloud& cloud, const LasWriteOptions& options) {
  options.validate();
  cloud.check_consistent(path);
  LasHeader h = new_las_header(cloud, options);
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
  coordinate_bounds(path, cloud, lo, hi);
  const double r = options.resolution;
  set_scale_and_offset(h, path, lo, hi, r);

  LasWriter writer(path, h);
  LasPoints chunk;
  const bool gps = las_format_has_gps_time(h.point_format), rgb = las_format_has_rgb(h.point_format);
  for (std::size_t begin = 0; begin < cloud.size(); begin += kChunk) {
    const std::size_t n = std::min(kChunk, cloud.size() - begin);
    chunk.records.assign(n, LasPoint{});
    for (std::size_t k = 0; k < n; ++k) encode_record(cloud, begin + k, h, r, gps, rgb, chunk.records[k]);
    writer.write(chunk);
  }
  writer.close();
}

}  // namespace georeg::io
