#include "pipeline/scanner_calibration.hpp"

#include "io/atomic_file.hpp"
#include "io/error.hpp"
#include "io/file_buffer.hpp"
#include "io/text_parse.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>

namespace georeg::pipeline {

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// Fails with the file, the node's line and the key, the shape every georeg YAML error has.
[[noreturn]] void fail(const std::string& path, const YAML::Node& node, const std::string& key,
                       const std::string& problem) {
  const YAML::Mark m = node.Mark();
  throw io::InputError(path, m.line >= 0 ? "line " + std::to_string(m.line + 1) : "", "key '" + key + "': " + problem);
}

double number(const std::string& path, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) fail(path, n, key, "expected a number");
  double v = 0.0;
  if (!io::parse_double(n.Scalar(), v) || !std::isfinite(v)) fail(path, n, key, "expected a finite number, got '" + n.Scalar() + "'");
  return v;
}

/// Three numbers [x, y, z]; with `scalar_allowed` one number stands for all three (sigmas).
Eigen::Vector3d vector3(const std::string& path, const YAML::Node& root, const char* key, bool required,
                        bool scalar_allowed) {
  const YAML::Node n = root[key];
  if (!n) {
    if (required) fail(path, root, key, "missing (required; three numbers [x, y, z])");
    return Eigen::Vector3d::Zero();
  }
  if (scalar_allowed && n.IsScalar()) return Eigen::Vector3d::Constant(number(path, n, key));
  if (!n.IsSequence() || n.size() != 3)
    fail(path, n, key, scalar_allowed ? "expected one number or three [x, y, z]" : "expected three numbers [x, y, z]");
  return {number(path, n[0], key), number(path, n[1], key), number(path, n[2], key)};
}

void require_non_negative(const std::string& path, const YAML::Node& root, const char* key, const Eigen::Vector3d& v) {
  if ((v.array() < 0.0).any()) fail(path, root[key], key, "a standard deviation must be >= 0");
}

}  // namespace

Eigen::Matrix3d boresight_rotation(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d ScannerCalibration::T_body_scanner() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = boresight_rotation(boresight_rpy_rad);
  T.translation() = lever_arm_m;
  return T;
}

void ScannerCalibration::validate() const {
  const auto check = [](const Eigen::Vector3d& v, const char* field, bool sigma) {
    if (!v.allFinite()) throw std::invalid_argument(std::string("ScannerCalibration.") + field + ": not finite");
    if (sigma && (v.array() < 0.0).any()) throw std::invalid_argument(std::string("ScannerCalibration.") + field + ": expected >= 0");
  };
  check(lever_arm_m, "lever_arm_m", false);
  check(lever_arm_sigma_m, "lever_arm_sigma_m", true);
  check(boresight_rpy_rad, "boresight_rpy_rad", false);
  check(boresight_sigma_rad, "boresight_sigma_rad", true);
}

ScannerCalibration read_scanner_calibration(const std::string& path) {
  const std::string text = io::read_file_bytes(path, "a scanner calibration (YAML)");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw io::InputError(path, "line " + std::to_string(e.mark.line + 1), "YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw io::InputError(path, "", "expected a mapping with lever_arm_m and boresight_deg");
  static const char* const kKeys[] = {"lever_arm_m", "lever_arm_sigma_m", "boresight_deg", "boresight_sigma_deg"};
  for (const auto& kv : root) {
    const std::string k = kv.first.Scalar();
    bool known = false;
    for (const char* a : kKeys) known = known || k == a;
    if (!known)
      fail(path, kv.first, k, "unknown key (expected lever_arm_m, lever_arm_sigma_m, boresight_deg, boresight_sigma_deg)");
  }
  ScannerCalibration c;
  c.lever_arm_m = vector3(path, root, "lever_arm_m", true, false);
  c.lever_arm_sigma_m = vector3(path, root, "lever_arm_sigma_m", false, true);
  require_non_negative(path, root, "lever_arm_sigma_m", c.lever_arm_sigma_m);
  c.boresight_rpy_rad = vector3(path, root, "boresight_deg", true, false) * kDeg;
  c.boresight_sigma_rad = vector3(path, root, "boresight_sigma_deg", false, true) * kDeg;
  require_non_negative(path, root, "boresight_sigma_deg", c.boresight_sigma_rad);
  return c;
}

void write_scanner_calibration(const std::string& path, const ScannerCalibration& c) {
  c.validate();
  std::string out = "# georeg scanner calibration: p_body = R_body_scanner * p_scanner + lever_arm_m,\n"
                    "# R_body_scanner = Rz(yaw) * Ry(pitch) * Rx(roll), boresight_deg = [roll, pitch, yaw]\n";
  const auto line = [&out](const char* key, const Eigen::Vector3d& v) {
    out += key;
    out += ": [";
    for (int i = 0; i < 3; ++i) {
      if (i) out += ", ";
      io::append_number(out, v[i]);
    }
    out += "]\n";
  };
  line("lever_arm_m", c.lever_arm_m);
  line("lever_arm_sigma_m", c.lever_arm_sigma_m);
  line("boresight_deg", c.boresight_rpy_rad / kDeg);
  line("boresight_sigma_deg", c.boresight_sigma_rad / kDeg);
  io::AtomicFile file(path);
  file.stream() << out;
  file.commit();
}

}  // namespace georeg::pipeline
