#pragma once
// The scalar types binary point-cloud formats store (PCD TYPE/SIZE pairs, PLY property types).

#include <cstddef>
#include <cstdint>

namespace georeg::io {

enum class ScalarType : std::uint8_t { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

constexpr std::size_t scalar_size(ScalarType t) {
  switch (t) {
    case ScalarType::Int8:
    case ScalarType::UInt8: return 1;
    case ScalarType::Int16:
    case ScalarType::UInt16: return 2;
    case ScalarType::Int32:
    case ScalarType::UInt32:
    case ScalarType::Float32: return 4;
    case ScalarType::Int64:
    case ScalarType::UInt64:
    case ScalarType::Float64: return 8;
  }
  return 0;
}

constexpr bool is_floating(ScalarType t) { return t == ScalarType::Float32 || t == ScalarType::Float64; }

/// A value parsed from text as the declared type holds it: ascii "0.1" in a float32 field is
/// 0.1f, so ascii and binary files of the same declared layout read to identical doubles.
inline double as_declared(double v, ScalarType t) {
  return t == ScalarType::Float32 ? static_cast<double>(static_cast<float>(v)) : v;
}

}  // namespace georeg::io
