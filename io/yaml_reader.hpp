#pragma once
// Key-checked access to a YAML configuration, the one edge where georeg reads YAML (docs/design.md):
// column maps (io/sensor_csv), trajectory configurations (pipeline/navigation/trajectory_config) and scanner
// calibrations (pipeline/georeferencing/scanner_calibration). Every error is an io::InputError naming the file,
// the line and the key path ("gnss.lever_arm_m"); unknown keys are errors, so a misspelt key
// cannot silently fall back to a default. Include only from .cpp files (it exposes yaml-cpp).

#include "io/error.hpp"

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>

namespace georeg::io {

class YamlReader {
 public:
  explicit YamlReader(std::string path) : path_(std::move(path)) {}

  /// Parses the file (`what` names it in errors: "a scanner calibration (YAML)"); a syntax error
  /// is an InputError with its line.
  YAML::Node load(const std::string& what) const;

  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& problem) const;
  /// Throws unless `n` is a mapping whose keys are all in `allowed`.
  void keys(const YAML::Node& n, const std::string& where, std::initializer_list<const char*> allowed) const;
  static std::string join(const std::string& where, const std::string& key) { return where.empty() ? key : where + "." + key; }

  double as_number(const YAML::Node& n, const std::string& key) const;
  /// parent[k] as a number, `fallback` when absent.
  double number(const YAML::Node& parent, const std::string& where, const char* k, double fallback) const;
  double required_number(const YAML::Node& parent, const std::string& where, const char* k) const;
  std::string text(const YAML::Node& parent, const std::string& where, const char* k, bool required,
                   const std::string& fallback = "") const;
  /// [x, y, z]; with `scalar_allowed` one number stands for all three (sigmas).
  Eigen::Vector3d vector3(const YAML::Node& parent, const std::string& where, const char* k, bool required,
                          const Eigen::Vector3d& fallback = Eigen::Vector3d::Zero(), bool scalar_allowed = false) const;
  bool flag(const YAML::Node& parent, const std::string& where, const char* k, bool fallback) const;

 private:
  std::string path_;
};

}  // namespace georeg::io
