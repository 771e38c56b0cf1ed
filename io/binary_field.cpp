#include "io/binary_field.hpp"

#include <string>

namespace georeg::io {

namespace {

template <typename T>
void decode_column(const char* base, std::size_t stride, std::size_t n, FieldTarget target, Endian endian,
                   PointCloud& cloud) {
  for (std::size_t i = 0; i < n; ++i) {
    store_field(cloud, i, target, static_cast<double>(load_scalar<T>(base + i * stride, endian)));
  }
}

template <typename T>
void encode_column(const PointCloud& cloud, FieldTarget target, char* base, std::size_t stride) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const T v = static_cast<T>(field_value(cloud, i, target));
    std::memcpy(base + i * stride, &v, sizeof(T));
  }
}

}  // namespace

double load_as_double(const char* p, ScalarType type, Endian endian) {
  switch (type) {
    case ScalarType::Int8: return load_scalar<std::int8_t>(p, endian);
    case ScalarType::UInt8: return load_scalar<std::uint8_t>(p, endian);
    case ScalarType::Int16: return load_scalar<std::int16_t>(p, endian);
    case ScalarType::UInt16: return load_scalar<std::uint16_t>(p, endian);
    case ScalarType::Int32: return load_scalar<std::int32_t>(p, endian);
    case ScalarType::UInt32: return load_scalar<std::uint32_t>(p, endian);
    case ScalarType::Int64: return static_cast<double>(load_scalar<std::int64_t>(p, endian));
    case ScalarType::UInt64: return static_cast<double>(load_scalar<std::uint64_t>(p, endian));
    case ScalarType::Float32: return load_scalar<float>(p, endian);
    case ScalarType::Float64: return load_scalar<double>(p, endian);
  }
  return 0.0;
}

void decode_records(const char* data, std::size_t stride, std::size_t n, const std::vector<BinaryField>& fields,
                    Endian endian, PointCloud& cloud) {
  for (const BinaryField& f : fields) {
    const char* base = data + f.offset;
    if (f.target == FieldTarget::Skip) continue;
    if (f.target == FieldTarget::PackedRgb) {  // the bits are the colour, whatever the declared type
      for (std::size_t i = 0; i < n; ++i) store_packed_rgb(cloud, i, load_scalar<std::uint32_t>(base + i * stride, endian));
      continue;
    }
    switch (f.type) {
      case ScalarType::Int8: decode_column<std::int8_t>(base, stride, n, f.target, endian, cloud); break;
      case ScalarType::UInt8: decode_column<std::uint8_t>(base, stride, n, f.target, endian, cloud); break;
      case ScalarType::Int16: decode_column<std::int16_t>(base, stride, n, f.target, endian, cloud); break;
      case ScalarType::UInt16: decode_column<std::uint16_t>(base, stride, n, f.target, endian, cloud); break;
      case ScalarType::Int32: decode_column<std::int32_t>(base, stride, n, f.target, endian, cloud); break;
      case ScalarType::UInt32: decode_column<std::uint32_t>(base, stride, n, f.target, endian, cloud); break;
      case ScalarType::Int64: decode_column<std::int64_t>(base, stride, n, f.target, endian, cloud); break;
      case ScalarType::UInt64: decode_column<std::uint64_t>(base, stride, n, f.target, endian, cloud); break;
      case ScalarType::Float32: decode_column<float>(base, stride, n, f.target, endian, cloud); break;
      case ScalarType::Float64: decode_column<double>(base, stride, n, f.target, endian, cloud); break;
    }
  }
}

void encode_records(const PointCloud& cloud, const std::vector<BinaryField>& fields, std::size_t stride,
                    std::string& out) {
  static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "writers emit host-order records: add swapping here");
  out.assign(cloud.size() * stride, '\0');
  for (const BinaryField& f : fields) {
    char* base = out.data() + f.offset;
    if (f.target == FieldTarget::PackedRgb) {
      for (std::size_t i = 0; i < cloud.size(); ++i) {
        const std::uint32_t word = packed_rgb(cloud, i);
        std::memcpy(base + i * stride, &word, 4);
      }
      continue;
    }
    switch (f.type) {
      case ScalarType::Int8: encode_column<std::int8_t>(cloud, f.target, base, stride); break;
      case ScalarType::UInt8: encode_column<std::uint8_t>(cloud, f.target, base, stride); break;
      case ScalarType::Int16: encode_column<std::int16_t>(cloud, f.target, base, stride); break;
      case ScalarType::UInt16: encode_column<std::uint16_t>(cloud, f.target, base, stride); break;
      case ScalarType::Int32: encode_column<std::int32_t>(cloud, f.target, base, stride); break;
      case ScalarType::UInt32: encode_column<std::uint32_t>(cloud, f.target, base, stride); break;
      case ScalarType::Int64: encode_column<std::int64_t>(cloud, f.target, base, stride); break;
      case ScalarType::UInt64: encode_column<std::uint64_t>(cloud, f.target, base, stride); break;
      case ScalarType::Float32: encode_column<float>(cloud, f.target, base, stride); break;
      case ScalarType::Float64: encode_column<double>(cloud, f.target, base, stride); break;
    }
  }
}

void append_data_section(std::string& out, const PointCloud& cloud, const std::vector<BinaryField>& fields,
                         std::size_t stride, bool binary) {
  if (binary) {
    std::string body;
    encode_records(cloud, fields, stride, body);
    out += body;
    return;
  }
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (std::size_t k = 0; k < fields.size(); ++k) {
      if (k > 0) out += ' ';
      append_field_text(out, cloud, i, fields[k].target, fields[k].type);
    }
    out += '\n';
  }
}

}  // namespace georeg::io
