#pragma once
// Which PointCloud attribute a file field feeds, shared by every reader and writer (PCD FIELDS, PLY
// vertex properties, text column names), so all formats agree on names and value conversion.

#include "io/point_cloud.hpp"
#include "io/scalar_type.hpp"

#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace georeg::io {

enum class FieldTarget : std::uint8_t {
  Skip,  ///< a field georeg does not keep (curvature, range_grid lists, "_" padding, ...)
  X, Y, Z,
  Intensity,
  Time,
  Ring,
  PackedRgb,  ///< PCL's 32-bit 0x00RRGGBB word (stored as float or uint32)
  Red, Green, Blue,
  NormalX, NormalY, NormalZ,
};

/// The target of a field name, case-insensitive: x y z; intensity, scalar_intensity, reflectance, i;
/// time, timestamp, t, gps_time; ring; rgb, rgba (packed); red green blue, r g b; nx ny nz,
/// normal_x normal_y normal_z. Anything else is Skip.
FieldTarget field_target_from_name(std::string_view name);

/// The name writers use for a target (PCD spells normals normal_x..., see pcd.cpp).
const char* field_name(FieldTarget target);

/// The targets a writer emits for `cloud`, in file order: x y z, then every present attribute.
/// Colour is one PackedRgb field if `packed_rgb`, else Red Green Blue.
std::vector<FieldTarget> output_targets(const PointCloud& cloud, bool packed_rgb);

/// The type writers store a target in: coordinates and normals float32 or float64, intensity
/// float32, time float64, ring uint16, colour channels uint8, a packed colour float32 (PCL's "rgb").
ScalarType storage_type(FieldTarget target, bool float32_coordinates);

/// Sizes `cloud` to n points and allocates (zeroed) the attributes the targets feed. Coordinates
/// are left uninitialised: x, y and z are required fields, so every reader writes all three.
void allocate_fields(PointCloud& cloud, std::size_t n, const std::vector<FieldTarget>& targets);

/// Shrinks every present attribute to n points (text readers allocate an upper bound first).
void truncate_fields(PointCloud& cloud, std::size_t n);

/// Throws InputError naming `path` if an attribute's size differs from the point count.
void require_consistent(const PointCloud& cloud, const std::string& path);

/// PCL's packed colour word of point i (0x00RRGGBB).
inline std::uint32_t packed_rgb(const PointCloud& c, std::size_t i) {
  const auto& p = c.rgb[i];
  return (std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | std::uint32_t{p[2]};
}

inline void store_packed_rgb(PointCloud& c, std::size_t i, std::uint32_t word) {
  c.rgb[i] = {static_cast<std::uint8_t>(word >> 16), static_cast<std::uint8_t>(word >> 8),
              static_cast<std::uint8_t>(word)};
}

namespace detail {
// Saturating conversion for integer attributes: NaN -> 0, out of range -> the nearest bound.
template <typename T>
T saturate(double v, double hi) {
  if (!(v > 0.0)) return 0;
  return static_cast<T>(v >= hi ? hi : std::lround(v));
}
}  // namespace detail

/// Stores one numeric value, as read, into point i (PackedRgb takes the value as the integer word).
/// Inline: it is the inner loop of every reader.
inline void store_field(PointCloud& c, std::size_t i, FieldTarget t, double v) {
  switch (t) {
    case FieldTarget::Skip: break;
    case FieldTarget::X: c.points[i].x() = v; break;
    case FieldTarget::Y: c.points[i].y() = v; break;
    case FieldTarget::Z: c.points[i].z() = v; break;
    case FieldTarget::Intensity: c.intensity[i] = static_cast<float>(v); break;
    case FieldTarget::Time: c.time[i] = v; break;
    case FieldTarget::Ring: c.ring[i] = detail::saturate<std::uint16_t>(v, 65535.0); break;
    case FieldTarget::PackedRgb: store_packed_rgb(c, i, detail::saturate<std::uint32_t>(v, 4294967295.0)); break;
    case FieldTarget::Red: c.rgb[i][0] = detail::saturate<std::uint8_t>(v, 255.0); break;
    case FieldTarget::Green: c.rgb[i][1] = detail::saturate<std::uint8_t>(v, 255.0); break;
    case FieldTarget::Blue: c.rgb[i][2] = detail::saturate<std::uint8_t>(v, 255.0); break;
    case FieldTarget::NormalX: c.normals[i].x() = v; break;
    case FieldTarget::NormalY: c.normals[i].y() = v; break;
    case FieldTarget::NormalZ: c.normals[i].z() = v; break;
  }
}

/// The value of point i for a target (PackedRgb: the colour word), the inverse of store_field.
inline double field_value(const PointCloud& c, std::size_t i, FieldTarget t) {
  switch (t) {
    case FieldTarget::Skip: return 0.0;
    case FieldTarget::X: return c.points[i].x();
    case FieldTarget::Y: return c.points[i].y();
    case FieldTarget::Z: return c.points[i].z();
    case FieldTarget::Intensity: return c.intensity[i];
    case FieldTarget::Time: return c.time[i];
    case FieldTarget::Ring: return c.ring[i];
    case FieldTarget::PackedRgb: return packed_rgb(c, i);
    case FieldTarget::Red: return c.rgb[i][0];
    case FieldTarget::Green: return c.rgb[i][1];
    case FieldTarget::Blue: return c.rgb[i][2];
    case FieldTarget::NormalX: return c.normals[i].x();
    case FieldTarget::NormalY: return c.normals[i].y();
    case FieldTarget::NormalZ: return c.normals[i].z();
  }
  return 0.0;
}

/// Appends point i's value of `t` as text in `type`: floats in the shortest form that reads back
/// to the same float / double, integers as integers (a packed colour as its uint32 word, as PCL does).
void append_field_text(std::string& out, const PointCloud& c, std::size_t i, FieldTarget t, ScalarType type);

}  // namespace georeg::io
