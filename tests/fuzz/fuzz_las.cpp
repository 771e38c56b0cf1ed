// libFuzzer target for the LAS reader (io/las.hpp): the whole input is one file. Malformed headers
// must raise io::InputError; a cloud that comes back must be consistent. See docs/fuzzing.md.

#include "io/error.hpp"
#include "io/las.hpp"

#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  georeg::io::PointCloud cloud;
  try {
    cloud = georeg::io::read_las_bytes({reinterpret_cast<const char*>(data), size}, "fuzz.las");
  } catch (const georeg::io::InputError&) {
    return 0;
  }
  cloud.check_consistent("fuzzed LAS cloud");  // std::invalid_argument here is a reader bug
  return 0;
}
