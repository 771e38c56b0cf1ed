#include "io/cloud_fields.hpp"

#include "io/error.hpp"
#include "io/text_parse.hpp"

#include <algorithm>
#include <stdexcept>

namespace georeg::io {

FieldTarget field_target_from_name(std::string_view name) {
  struct Alias {
    const char* name;
    FieldTarget target;
  };
  static constexpr Alias kAliases[] = {
      {"x", FieldTarget::X}, {"y", FieldTarget::Y}, {"z", FieldTarget::Z},
      {"intensity", FieldTarget::Intensity}, {"scalar_intensity", FieldTarget::Intensity},
      {"reflectance", FieldTarget::Intensity}, {"i", FieldTarget::Intensity},
      {"time", FieldTarget::Time}, {"timestamp", FieldTarget::Time}, {"t", FieldTarget::Time},
      {"gps_time", FieldTarget::Time},
      {"ring", FieldTarget::Ring},
      {"rgb", FieldTarget::PackedRgb}, {"rgba", FieldTarget::PackedRgb},
      {"red", FieldTarget::Red}, {"green", FieldTarget::Green}, {"blue", FieldTarget::Blue},
      {"r", FieldTarget::Red}, {"g", FieldTarget::Green}, {"b", FieldTarget::Blue},
      {"nx", FieldTarget::NormalX}, {"ny", FieldTarget::NormalY}, {"nz", FieldTarget::NormalZ},
      {"normal_x", FieldTarget::NormalX}, {"normal_y", FieldTarget::NormalY}, {"normal_z", FieldTarget::NormalZ},
  };
  for (const Alias& a : kAliases) {
    if (iequals(name, a.name)) return a.target;
  }
  return FieldTarget::Skip;
}

const char* field_name(FieldTarget target) {
  switch (target) {
    case FieldTarget::Skip: return "_";
    case FieldTarget::X: return "x";
    case FieldTarget::Y: return "y";
    case FieldTarget::Z: return "z";
    case FieldTarget::Intensity: return "intensity";
    case FieldTarget::Time: return "time";
    case FieldTarget::Ring: return "ring";
    case FieldTarget::PackedRgb: return "rgb";
    case FieldTarget::Red: return "red";
    case FieldTarget::Green: return "green";
    case FieldTarget::Blue: return "blue";
    case FieldTarget::NormalX: return "nx";
    case FieldTarget::NormalY: return "ny";
    case FieldTarget::NormalZ: return "nz";
  }
  return "_";
}

std::vector<FieldTarget> output_targets(const PointCloud& cloud, bool packed_rgb) {
  std::vector<FieldTarget> t = {FieldTarget::X, FieldTarget::Y, FieldTarget::Z};
  if (cloud.has_intensity()) t.push_back(FieldTarget::Intensity);
  if (cloud.has_time()) t.push_back(FieldTarget::Time);
  if (cloud.has_ring()) t.push_back(FieldTarget::Ring);
  if (cloud.has_rgb()) {
    if (packed_rgb) {
      t.push_back(FieldTarget::PackedRgb);
    } else {
      t.insert(t.end(), {FieldTarget::Red, FieldTarget::Green, FieldTarget::Blue});
    }
  }
  if (cloud.has_normals()) t.insert(t.end(), {FieldTarget::NormalX, FieldTarget::NormalY, FieldTarget::NormalZ});
  return t;
}

ScalarType storage_type(FieldTarget target, bool float32_coordinates) {
  switch (target) {
    case FieldTarget::Intensity:
    case FieldTarget::PackedRgb: return ScalarType::Float32;
    case FieldTarget::Time: return ScalarType::Float64;
    case FieldTarget::Ring: return ScalarType::UInt16;
    case FieldTarget::Red:
    case FieldTarget::Green:
    case FieldTarget::Blue: return ScalarType::UInt8;
    default: return float32_coordinates ? ScalarType::Float32 : ScalarType::Float64;
  }
}

void allocate_fields(PointCloud& cloud, std::size_t n, const std::vector<FieldTarget>& targets) {
  const auto has = [&](std::initializer_list<FieldTarget> any) {
    return std::any_of(targets.begin(), targets.end(),
                       [&](FieldTarget t) { return std::find(any.begin(), any.end(), t) != any.end(); });
  };
  cloud = PointCloud{};
  cloud.points.resize(n);  // uninitialised (Eigen): every reader writes x, y and z of every point
  if (has({FieldTarget::Intensity})) cloud.intensity.assign(n, 0.0f);
  if (has({FieldTarget::Time})) cloud.time.assign(n, 0.0);
  if (has({FieldTarget::Ring})) cloud.ring.assign(n, 0);
  if (has({FieldTarget::PackedRgb, FieldTarget::Red, FieldTarget::Green, FieldTarget::Blue})) {
    cloud.rgb.assign(n, {0, 0, 0});
  }
  if (has({FieldTarget::NormalX, FieldTarget::NormalY, FieldTarget::NormalZ})) {
    cloud.normals.assign(n, Eigen::Vector3d::Zero());
  }
}

void truncate_fields(PointCloud& cloud, std::size_t n) {
  const auto cut = [n](auto& v) {
    if (v.size() > n) {
      v.resize(n);
      v.shrink_to_fit();
    }
  };
  cut(cloud.points);
  cut(cloud.intensity);
  cut(cloud.time);
  cut(cloud.ring);
  cut(cloud.rgb);
  cut(cloud.normals);
}

void require_consistent(const PointCloud& cloud, const std::string& path) {
  try {
    cloud.check_consistent(path);
  } catch (const std::invalid_argument& e) {
    throw InputError(path, "", std::string("cloud to write is inconsistent: ") + e.what());
  }
}

void append_field_text(std::string& out, const PointCloud& c, std::size_t i, FieldTarget t, ScalarType type) {
  const double v = field_value(c, i, t);
  if (t == FieldTarget::PackedRgb) {  // the word, not the float its bits spell (PCL ascii convention)
    append_number(out, static_cast<std::int64_t>(v));
  } else if (type == ScalarType::Float32) {
    append_number(out, static_cast<float>(v));
  } else if (type == ScalarType::Float64) {
    append_number(out, v);
  } else {
    append_number(out, static_cast<std::int64_t>(v));  // integer targets hold exact integers
  }
}

}  // namespace georeg::io
