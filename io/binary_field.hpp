#pragma once
// Fixed-layout binary records shared by PCD and PLY (and KITTI .bin): each field has a type, a
// byte offset in the record and the attribute it feeds. Decoding walks one field at a time over
// all records with memcpy loads (no per-point stream calls, no unaligned access).

#include "io/cloud_fields.hpp"
#include "io/scalar_type.hpp"

#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

namespace georeg::io {

enum class Endian { Little, Big };

struct BinaryField {
  FieldTarget target;
  ScalarType type;
  std::size_t offset;  ///< byte offset inside the record
};

/// Assigns consecutive offsets to `targets` typed by `type_of(target)`; returns fields, sets stride.
template <typename TypeOf>
std::vector<BinaryField> layout_fields(const std::vector<FieldTarget>& targets, TypeOf type_of, std::size_t& stride) {
  std::vector<BinaryField> fields;
  stride = 0;
  for (FieldTarget t : targets) {
    const ScalarType type = type_of(t);
    fields.push_back({t, type, stride});
    stride += scalar_size(type);
  }
  return fields;
}

/// Reads a T stored at p in the given byte order.
template <typename T>
T load_scalar(const char* p, Endian endian) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, p, sizeof(T));
  const bool host_little = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
  if ((endian == Endian::Little) != host_little) {
    for (std::size_t k = 0; k < sizeof(T) / 2; ++k) std::swap(bytes[k], bytes[sizeof(T) - 1 - k]);
  }
  T v;
  std::memcpy(&v, bytes, sizeof(T));
  return v;
}

/// One scalar of any type as a double (64-bit integers beyond 2^53 round).
double load_as_double(const char* p, ScalarType type, Endian endian);

/// Decodes n records of `stride` bytes at `data` into points [0, n) of `cloud`, which
/// allocate_fields() has sized. A PackedRgb field must be 4 bytes: its bits are the colour word.
/// The caller guarantees n * stride bytes are readable.
void decode_records(const char* data, std::size_t stride, std::size_t n, const std::vector<BinaryField>& fields,
                    Endian endian, PointCloud& cloud);

/// Encodes every point of `cloud` as little-endian records of `stride` bytes into `out`
/// (resized to size() * stride). Float32 coordinates are rounded to nearest.
void encode_records(const PointCloud& cloud, const std::vector<BinaryField>& fields, std::size_t stride,
                    std::string& out);

/// Appends the data section shared by the PCD and PLY writers: little-endian records, or one text
/// line per point with the fields separated by single spaces.
void append_data_section(std::string& out, const PointCloud& cloud, const std::vector<BinaryField>& fields,
                         std::size_t stride, bool binary);

}  // namespace georeg::io
