// KF-GINS / OB_GINS GNSS position files: the real demo files read completely and exactly (values
// checked against `head`/`tail` of the files), the GnssFix conversion puts them on the UTC UNIX
// scale, and bad files name the line and the column expected.

#include "io/error.hpp"
#include "io/gins_gnss.hpp"
#include "support/data.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

using namespace georeg::io;

namespace {

std::string kf_path() { return georeg::test::data_path("trajectory/kf-gins_demo_gnss_only/GNSS-RTK.txt"); }
std::string ob_path() { return georeg::test::data_path("trajectory/ob-gins_demo_gnss_only/GNSS_RTK.pos"); }

void expect_record(const GinsGnssRecord& r, double t, double lat, double lon, double h, double sn, double se,
                   double sd) {
  // Exact: from_chars and the compiler both round the same decimal text to the nearest double.
  EXPECT_EQ(r.t_gps_sow_s, t);
  EXPECT_EQ(r.lat_deg, lat);
  EXPECT_EQ(r.lon_deg, lon);
  EXPECT_EQ(r.h_m, h);
  EXPECT_EQ(r.sigma_north_m, sn);
  EXPECT_EQ(r.sigma_east_m, se);
  EXPECT_EQ(r.sigma_down_m, sd);
}

struct Steps {
  double min_s = 1e300, max_s = -1e300;
};
Steps time_steps(const std::vector<GinsGnssRecord>& recs) {
  Steps s;
  for (std::size_t i = 1; i < recs.size(); ++i) {
    const double d = recs[i].t_gps_sow_s - recs[i - 1].t_gps_sow_s;
    s.min_s = std::min(s.min_s, d);
    s.max_s = std::max(s.max_s, d);
  }
  return s;
}

double max_of(const std::vector<GinsGnssRecord>& recs, double GinsGnssRecord::*field) {
  double m = 0.0;
  for (const auto& r : recs) m = std::max(m, r.*field);
  return m;
}

// Bytes that must be refused: the message names the buffer, and carries each phrase.
void expect_bad(const std::string& bytes, std::initializer_list<const char*> phrases) {
  try {
    read_kfgins_gnss_bytes(bytes, "bad.txt");
    ADD_FAILURE() << "no error for:\n" << bytes;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), "bad.txt");
    for (const char* p : phrases) EXPECT_NE(what.find(p), std::string::npos) << "missing '" << p << "' in: " << what;
  }
}

const std::string kGood1 = "456250.000    30.4447858054   114.4718661162     21.095    0.010    0.009    0.019\n";
const std::string kGood2 = "456251.000    30.4447857891   114.4718661133     21.091    0.010    0.009    0.019\n";

}  // namespace

TEST(GinsGnss, KfGinsDemoFileReadsCompletely) {
  const auto recs = read_kfgins_gnss(kf_path());
  ASSERT_EQ(recs.size(), 3413u);  // README: 3413 rows, no gaps
  expect_record(recs.front(), 456250.000, 30.4447858054, 114.4718661162, 21.095, 0.010, 0.009, 0.019);
  expect_record(recs.back(), 459662.000, 30.4450648826, 114.4718658812, 21.169, 0.009, 0.009, 0.016);
  EXPECT_EQ(recs.front().line, 1u);
  EXPECT_EQ(recs.back().line, 3413u);
  EXPECT_FALSE(recs.front().gps_week.has_value());
  const Steps s = time_steps(recs);  // 1 Hz, monotonic, no gaps
  EXPECT_EQ(s.min_s, 1.0);
  EXPECT_EQ(s.max_s, 1.0);
  // README: max sigma north/east/down 0.031/0.025/0.080 m (all fixed RTK).
  EXPECT_EQ(max_of(recs, &GinsGnssRecord::sigma_north_m), 0.031);
  EXPECT_EQ(max_of(recs, &GinsGnssRecord::sigma_east_m), 0.025);
  EXPECT_EQ(max_of(recs, &GinsGnssRecord::sigma_down_m), 0.080);
}

TEST(GinsGnss, ObGinsDemoFileReadsCompletely) {
  // The file has no final newline: the last record must still be read.
  const auto recs = read_obgins_gnss(ob_path());
  ASSERT_EQ(recs.size(), 1616u);
  expect_record(recs.front(), 357473.000, 30.4604325443, 114.4725046685, 23.000, 0.008, 0.011, 0.036);
  expect_record(recs.back(), 359089.000, 30.4569032320, 114.4675030804, 30.362, 0.010, 0.015, 0.038);
  const Steps s = time_steps(recs);  // 1 Hz with one 2 s gap (README)
  EXPECT_EQ(s.min_s, 1.0);
  EXPECT_EQ(s.max_s, 2.0);
  EXPECT_EQ(max_of(recs, &GinsGnssRecord::sigma_north_m), 0.017);
  EXPECT_EQ(max_of(recs, &GinsGnssRecord::sigma_east_m), 0.045);
  EXPECT_EQ(max_of(recs, &GinsGnssRecord::sigma_down_m), 0.078);
}

TEST(GinsGnss, WeekIsCarriedAndConvertsToUtcUnix) {
  constexpr int kWeek = 2200;  // any week: the files do not carry one
  const auto recs = read_kfgins_gnss(kf_path(), kWeek);
  ASSERT_FALSE(recs.empty());
  ASSERT_EQ(recs.front().gps_week, kWeek);
  const GnssFix fix = to_gnss_fix(recs.front());
  ASSERT_TRUE(fix.date_known);
  // 2200 * 604800 + 456250 s after 1980-01-06 (UNIX 315964800), minus GPS - UTC = 18 s.
  EXPECT_EQ(fix.t_unix_s, 1330560000.0 + 456250.0 + 315964800.0 - 18.0);
  EXPECT_EQ(fix.time_of_day_s, 456250.0 - 18.0 - 5 * 86400.0);  // Friday 06:43:52 UTC
  EXPECT_EQ(fix.lat_deg, 30.4447858054);
  EXPECT_EQ(fix.lon_deg, 114.4718661162);
  EXPECT_EQ(fix.alt_hae_m, 21.095);
  EXPECT_FALSE(fix.alt_msl_m.has_value());  // no geoid in the file
  EXPECT_EQ(fix.sigma_lat_m, 0.010);
  EXPECT_EQ(fix.sigma_lon_m, 0.009);
  EXPECT_EQ(fix.sigma_alt_m, 0.019);
  EXPECT_TRUE(fix.valid);
  EXPECT_EQ(fix.line, 1u);
  // The leap-second offset is a parameter (older data had fewer).
  EXPECT_EQ(to_gnss_fix(recs.front(), 17.0).t_unix_s, fix.t_unix_s + 1.0);

  const auto fixes = to_gnss_fixes(recs);
  ASSERT_EQ(fixes.size(), recs.size());
  EXPECT_EQ(fixes.back().t_unix_s - fixes.front().t_unix_s, 459662.0 - 456250.0);
}

TEST(GinsGnss, NoWeekLeavesUnixTimeUnknown) {
  const GnssFix fix = to_gnss_fix(read_obgins_gnss_bytes(kGood1, "one.pos").front());
  EXPECT_FALSE(fix.date_known);
  EXPECT_TRUE(std::isnan(fix.t_unix_s));
  EXPECT_EQ(fix.time_of_day_s, 24232.0);  // still known: weeks start at midnight
  // Seconds of week below the leap offset wrap into the previous (UTC) day.
  GinsGnssRecord early;
  early.t_gps_sow_s = 5.0;
  EXPECT_EQ(to_gnss_fix(early).time_of_day_s, 86400.0 - 13.0);
}

TEST(GinsGnss, CommentsBlankLinesAndCrlfAreAccepted) {
  const std::string bytes = "# written by hand\n\n% rtklib-style note\r\n" + kGood1 + "   \n" +
                            kGood2.substr(0, kGood2.size() - 1) + "\r\n";
  const auto recs = read_kfgins_gnss_bytes(bytes, "ok.txt");
  ASSERT_EQ(recs.size(), 2u);
  EXPECT_EQ(recs[0].line, 4u);
  EXPECT_EQ(recs[1].line, 6u);
  EXPECT_EQ(recs[1].sigma_down_m, 0.019);
  // Equal epochs are not backwards (duplicates are the time-series stage's business).
  EXPECT_EQ(read_kfgins_gnss_bytes(kGood1 + kGood1, "dup.txt").size(), 2u);
}

TEST(GinsGnss, BadNumberNamesLineAndColumn) {
  expect_bad(kGood1 + "456251.000    30.44x7857891   114.4718661133     21.091    0.010    0.009    0.019\n",
             {"bad.txt", "line 2", "column 2 (lat_deg)", "'30.44x7857891'"});
  expect_bad(kGood1 + "456251.000 30.4 114.4 21.0 0.01 0.01 nan\n", {"line 2", "column 7 (sigma_down_m)", "finite"});
}

TEST(GinsGnss, TooFewOrTooManyColumns) {
  expect_bad(kGood1 + "456251.000 30.4 114.4 21.0 0.01\n", {"line 2", "missing column 6 (sigma_east_m)", "found 5"});
  expect_bad("456251.000 30.4 114.4 21.0 0.01 0.01 0.02 9\n", {"line 1", "unexpected column 8", "'9'"});
}

TEST(GinsGnss, TimeGoingBackwardsNamesTheLine) {
  expect_bad(kGood2 + "# note\n" + kGood1, {"line 3", "time goes backwards", "456250.000 < 456251 of line 1"});
}

TEST(GinsGnss, OutOfRangeValues) {
  expect_bad("604800.0 30.4 114.4 21.0 0.01 0.01 0.02\n", {"line 1", "column 1 (t_gps_sow_s)"});
  expect_bad("1.0 90.5 114.4 21.0 0.01 0.01 0.02\n", {"column 2 (lat_deg)"});
  expect_bad("1.0 30.4 -180.5 21.0 0.01 0.01 0.02\n", {"column 3 (lon_deg)"});
  expect_bad("1.0 30.4 114.4 21.0 0.01 -0.01 0.02\n", {"column 6 (sigma_east_m)", "sigma >= 0"});
}

TEST(GinsGnss, EmptyInputIsAnError) {
  expect_bad("", {"bad.txt", "empty"});
  expect_bad("# only a comment\n\n", {"no records"});
  EXPECT_THROW(read_kfgins_gnss_bytes(kGood1, "w.txt", -1), InputError);
  try {
    read_obgins_gnss("/nonexistent/GNSS_RTK.pos");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/GNSS_RTK.pos"), std::string::npos) << e.what();
  }
}
