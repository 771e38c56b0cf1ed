#pragma once
// Where tests find the real data: $GEOREG_DATA, else the folder CMake found at configure time.

#include "support/test_config.hpp"
#include <cstdlib>
#include <string>

namespace georeg::test {

inline std::string data_dir() {
  if (const char* env = std::getenv("GEOREG_DATA"); env && *env) return env;
  return GEOREG_DATA_DEFAULT;
}

/// Path of a file under the shared data folder, e.g. data_path("pointclouds/hdl32_lidar_pair_koide/...").
inline std::string data_path(const std::string& relative) { return data_dir() + "/" + relative; }

/// Small files shipped in the repository under tests/data (bad-input corpus).
inline std::string repo_test_path(const std::string& relative) {
  return std::string(GEOREG_TEST_DATA) + "/" + relative;
}

}  // namespace georeg::test
