#include "io/yaml_reader.hpp"

#include "io/file_buffer.hpp"
#include "io/text_parse.hpp"

#include <cmath>

namespace georeg::io {

YAML::Node YamlReader::load(const std::string& what) const {
  const std::string bytes = read_file_bytes(path_, what.c_str());
  try {
    return YAML::Load(bytes);
  } catch (const YAML::Exception& e) {
    throw InputError(path_, "line " + std::to_string(e.mark.line + 1), "YAML syntax error: " + e.msg);
  }
}

void YamlReader::fail(const YAML::Node& n, const std::string& key, const std::string& problem) const {
  const YAML::Mark m = n.Mark();
  throw InputError(path_, m.line >= 0 ? "line " + std::to_string(m.line + 1) + ", key '" + key + "'" : "key '" + key + "'",
                   problem);
}

void YamlReader::keys(const YAML::Node& n, const std::string& where, std::initializer_list<const char*> allowed) const {
  if (!n.IsMap()) fail(n, where, "expected a mapping");
  for (const auto& kv : n) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const char* a : allowed) ok = ok || k == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(kv.first, join(where, k), "unknown key, expected one of: " + list);
    }
  }
}

double YamlReader::as_number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "expected a number");
  double v = 0.0;
  if (!parse_double(n.Scalar(), v) || !std::isfinite(v)) fail(n, key, "expected a finite number, got '" + n.Scalar() + "'");
  return v;
}

double YamlReader::number(const YAML::Node& parent, const std::string& where, const char* k, double fallback) const {
  const YAML::Node n = parent[k];
  return n ? as_number(n, join(where, k)) : fallback;
}

double YamlReader::required_number(const YAML::Node& parent, const std::string& where, const char* k) const {
  const YAML::Node n = parent[k];
  if (!n) fail(parent, join(where, k), "missing (required)");
  return as_number(n, join(where, k));
}

std::string YamlReader::text(const YAML::Node& parent, const std::string& where, const char* k, bool required,
                             const std::string& fallback) const {
  const YAML::Node n = parent[k];
  if (!n) {
    if (required) fail(parent, join(where, k), "missing (required)");
    return fallback;
  }
  if (!n.IsScalar()) fail(n, join(where, k), "expected a single value");
  return n.Scalar();
}

Eigen::Vector3d YamlReader::vector3(const YAML::Node& parent, const std::string& where, const char* k, bool required,
                                    const Eigen::Vector3d& fallback, bool scalar_allowed) const {
  const std::string key = join(where, k);
  const YAML::Node n = parent[k];
  if (!n) {
    if (required) fail(parent, key, "missing (required; three numbers [x, y, z])");
    return fallback;
  }
  if (scalar_allowed && n.IsScalar()) return Eigen::Vector3d::Constant(as_number(n, key));
  if (!n.IsSequence() || n.size() != 3)
    fail(n, key, scalar_allowed ? "expected one number or three [x, y, z]" : "expected three numbers [x, y, z]");
  return {as_number(n[0], key), as_number(n[1], key), as_number(n[2], key)};
}

bool YamlReader::flag(const YAML::Node& parent, const std::string& where, const char* k, bool fallback) const {
  const YAML::Node n = parent[k];
  if (!n) return fallback;
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(n, join(where, k), "expected true or false");
  }
}

}  // namespace georeg::io
