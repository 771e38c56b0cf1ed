#pragma once
// GEOREG_LONG_TESTS=1: the full real-data sweeps instead of the quick defaults that make test runs.

#include <cstdlib>
#include <string>

namespace georeg::test {

/// GEOREG_LONG_TESTS=1 runs the full real-data counts instead of the quick defaults.
inline bool long_tests() {
  const char* v = std::getenv("GEOREG_LONG_TESTS");
  return v && std::string(v) == "1";
}

}  // namespace georeg::test
