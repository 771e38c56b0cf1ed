// GNSS fixes CSV: a real receiver log through NMEA -> CSV -> fixes is exact; bad files name the
// line and column.

#include "support/scratch_dir.hpp"
#include "io/error.hpp"
#include "io/gnss_fix_csv.hpp"
#include "io/nmea.hpp"
#include "support/data.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace fs = std::filesystem;
using namespace georeg::io;

namespace {
std::string scratch(const std::string& name, const std::string& content = {}) {
  static const georeg::test::ScratchDir dir;
  return content.empty() ? dir.file(name) : dir.write(name, content);
}

void expect_error(const std::string& path, const std::string& phrase) {
  try {
    read_fixes_csv(path);
    ADD_FAILURE() << "no error for " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(fs::path(path).filename().string()), std::string::npos) << what;
    EXPECT_NE(what.find(phrase), std::string::npos) << what;
  }
}
}  // namespace

TEST(GnssFixCsv, RealLogRoundTripsExactly) {
  const NmeaReadResult nmea = read_nmea(georeg::test::data_path("nmea/gpsd_test_daemon/ublox-zed-f9p-nmea.log"));
  ASSERT_GT(nmea.fixes.size(), 10u);
  const std::string path = scratch("zed.csv");
  write_fixes_csv(path, nmea.fixes);
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t_unix_s,lat_deg,lon_deg,alt_msl_m,alt_hae_m,quality,num_sats,hdop");
  const std::vector<GnssFix> back = read_fixes_csv(path);
  ASSERT_EQ(back.size(), nmea.fixes.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    const GnssFix &a = nmea.fixes[i], &b = back[i];
    EXPECT_EQ(a.date_known, b.date_known);
    if (a.date_known) {
      EXPECT_EQ(a.t_unix_s, b.t_unix_s);
    }
    EXPECT_EQ(a.lat_deg, b.lat_deg);
    EXPECT_EQ(a.lon_deg, b.lon_deg);
    EXPECT_EQ(a.alt_msl_m, b.alt_msl_m);
    EXPECT_EQ(a.alt_hae_m, b.alt_hae_m);
    EXPECT_EQ(a.quality, b.quality);
    EXPECT_EQ(a.num_sats, b.num_sats);
    EXPECT_EQ(a.hdop, b.hdop);
  }
  fs::remove(path);
}

TEST(GnssFixCsv, EmptyFieldsAreUnknownAndColumnsMatchByName) {
  const std::string path = scratch("named.csv", "hdop,lon_deg,lat_deg,t_unix_s,extra\n,7.5,48.25,1700000000.5,x\n1.2,7.6,48.26,1700000001.5,y\n");
  const auto fixes = read_fixes_csv(path);
  ASSERT_EQ(fixes.size(), 2u);
  EXPECT_FALSE(fixes[0].hdop);
  EXPECT_FALSE(fixes[0].alt_msl_m);
  EXPECT_DOUBLE_EQ(*fixes[1].hdop, 1.2);
  EXPECT_DOUBLE_EQ(fixes[1].lat_deg, 48.26);
  EXPECT_DOUBLE_EQ(fixes[1].t_unix_s, 1700000001.5);
  fs::remove(path);
}

TEST(GnssFixCsv, BadFilesNameLineAndColumn) {
  const std::string missing = scratch("missing_col.csv", "t_unix_s,lat_deg\n1,2\n");
  expect_error(missing, "missing column 'lon_deg'");
  const std::string bad = scratch("bad_number.csv", "t_unix_s,lat_deg,lon_deg\n1,2,3\n2,north,3\n");
  expect_error(bad, "line 3");
  expect_error(bad, "column lat_deg");
  const std::string range = scratch("range.csv", "t_unix_s,lat_deg,lon_deg\n1,91,3\n");
  expect_error(range, "latitude");
  const std::string back = scratch("backwards.csv", "t_unix_s,lat_deg,lon_deg\n5,1,1\n4,1,1\n");
  expect_error(back, "time goes backwards");
  expect_error(scratch("does_not_exist.csv"), "cannot");
  for (const auto& p : {missing, bad, range, back}) fs::remove(p);
}
