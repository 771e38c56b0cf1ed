// libFuzzer target for the NMEA 0183 reader (io/nmea.hpp): the whole input is one log. Bad
// sentences must be counted, never thrown; only "no NMEA at all" may raise io::InputError. Every
// fix that comes back must hold finite, in-range coordinates. See docs/fuzzing.md.

#include "io/error.hpp"
#include "io/nmea.hpp"

#include <cmath>
#include <cstdint>
#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  georeg::io::NmeaReadResult result;
  try {
    result = georeg::io::parse_nmea_bytes({reinterpret_cast<const char*>(data), size}, "fuzz.nmea");
  } catch (const georeg::io::InputError&) {
    return 0;
  }
  for (const georeg::io::GnssFix& f : result.fixes) {
    if (!(std::abs(f.lat_deg) <= 90.0)) std::abort();
    if (!(std::abs(f.lon_deg) <= 180.0)) std::abort();
  }
  return 0;
}
