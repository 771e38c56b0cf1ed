#pragma once
// GNSS fixes as CSV: what `georeg sensors convert` writes and what the trajectory filter can read
// back, one fix per line under the header
//   t_unix_s,lat_deg,lon_deg,alt_msl_m,alt_hae_m,quality,num_sats,hdop
// t_unix_s is UTC UNIX seconds (POSIX), latitude/longitude WGS 84 degrees, heights in metres. An
// unknown value is an empty field. Numbers are written with the shortest text that reads back to
// the same double, so a round trip is exact.

#include "io/nmea.hpp"

#include <string>
#include <vector>

namespace georeg::io {

/// Writes `fixes` (atomically: nothing is left behind on failure).
void write_fixes_csv(const std::string& path, const std::vector<GnssFix>& fixes);

/// Reads a fixes CSV. Columns are matched by the header's names (any order, extra columns
/// ignored); t_unix_s, lat_deg and lon_deg are required. Throws InputError naming the file, the
/// line and the column for a missing column, a bad number, an out-of-range coordinate or time
/// going backwards.
std::vector<GnssFix> read_fixes_csv(const std::string& path);

}  // namespace georeg::io
