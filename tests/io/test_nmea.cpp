// NMEA 0183 reader: sentence cutting and checksums, each sentence type's fields, epoch assembly
// and dates, the malformed-input counters, and gpsd's own regression logs as independent truth.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "io/error.hpp"
#include "io/nmea.hpp"
#include "io/nmea_field.hpp"
#include "io/nmea_sentence.hpp"
#include "support/data.hpp"

namespace georeg::io {
namespace {

const char* const kGpsdLogs[] = {
    "GPSmap-76S.log", "beidou-bd.log", "beidou-gb.log", "com-1289.log", "et-332.log",
    "firefly-II.log", "gp-320fw-2019-04-06-overflow.log", "gp-320fw-2019-04-07-coldboot.log",
    "hemi.log", "humminbird-M37.log", "isync.log", "mt3339.log", "mtk-3301.log", "neo-m8n.log",
    "rst39.log", "sirfstarv-nmea.log", "skytraq-dgps.log", "ublox-lea-5h.log", "ublox-zed-f9p-nmea.log",
};

std::string gpsd_path(const std::string& log) { return test::data_path("nmea/gpsd_test_daemon/" + log); }

// One gpsd TPV report with a position. gpsd omits `time` on reports triggered by sentences that
// carry none of their own (GSA) or when it distrusts the date; the time of day then comes from the
// last timed sentence echoed before the report in the .chk file.
struct GpsdTpv {
  double tod = 0.0;
  std::optional<std::string> date;  // "YYYY-MM-DD" from gpsd's `time`
  double lat = 0.0;
  double lon = 0.0;
  std::optional<double> alt_msl;
  std::optional<double> alt_hae;
  std::size_t chk_line = 0;
};

std::optional<double> sentence_time_of_day(std::string_view line) {
  std::vector<NmeaCandidate> candidates;
  split_nmea_candidates(line, candidates);
  std::optional<double> tod;
  NmeaSentence s;
  for (const auto& c : candidates) {
    if (parse_nmea_sentence(c, s) != NmeaSentenceFault::none || s.proprietary) continue;
    const std::size_t index = s.type == "GLL" ? 4 : 0;
    if (s.type != "GGA" && s.type != "RMC" && s.type != "GNS" && s.type != "GLL" && s.type != "ZDA" &&
        s.type != "GST") {
      continue;
    }
    double t = 0.0;
    if (index < s.fields.size() && parse_nmea_time_of_day(s.fields[index], t) == NmeaField::ok) tod = t;
  }
  return tod;
}

std::vector<GpsdTpv> read_gpsd_tpv(const std::string& chk_path) {
  std::ifstream in(chk_path, std::ios::binary);
  std::vector<GpsdTpv> out;
  std::optional<double> last_tod;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    if (line[0] != '{') {
      if (const auto t = sentence_time_of_day(line)) last_tod = t;
      continue;
    }
    const auto j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || j.value("class", "") != "TPV" || !j.contains("lat") || !j.contains("lon")) continue;
    GpsdTpv tpv;
    tpv.chk_line = number;
    tpv.lat = j["lat"].get<double>();
    tpv.lon = j["lon"].get<double>();
    if (j.contains("altMSL")) tpv.alt_msl = j["altMSL"].get<double>();
    else if (j.contains("alt")) tpv.alt_msl = j["alt"].get<double>();  // gpsd < 3.20: alt is MSL
    if (j.contains("altHAE")) tpv.alt_hae = j["altHAE"].get<double>();
    if (j.contains("time")) {
      const std::string t = j["time"].get<std::string>();  // 2034-11-01T17:19:26.000Z
      tpv.date = t.substr(0, 10);
      tpv.tod = std::stoi(t.substr(11, 2)) * 3600.0 + std::stoi(t.substr(14, 2)) * 60.0 + std::stod(t.substr(17));
    } else if (last_tod) {
      tpv.tod = *last_tod;
    } else {
      continue;
    }
    out.push_back(tpv);
  }
  return out;
}

std::int64_t iso_days(const std::string& date) {  // "YYYY-MM-DD"
  return days_from_civil(std::stoi(date.substr(0, 4)), std::stoi(date.substr(5, 2)), std::stoi(date.substr(8, 2)));
}

struct LogComparison {
  std::size_t tpv = 0;
  std::size_t matched = 0;
  std::size_t dates_compared = 0;
  std::map<std::int64_t, std::size_t> date_shift_days;  // gpsd date − our date → count
  std::vector<std::string> misses;
};

bool matches(const GpsdTpv& t, const GnssFix& f) {
  if (std::abs(t.lat - f.lat_deg) > 1e-7 || std::abs(t.lon - f.lon_deg) > 1e-7) return false;
  if (t.alt_msl && (!f.alt_msl_m || std::abs(*t.alt_msl - *f.alt_msl_m) > 1e-3)) return false;
  if (t.alt_hae && f.alt_hae_m && std::abs(*t.alt_hae - *f.alt_hae_m) > 1e-3) return false;
  return true;
}

LogComparison compare_with_gpsd(const std::string& log) {
  NmeaReadOptions options;
  options.keep_invalid_fixes = true;  // gpsd reports GGA-quality-0 positions too (as mode 2)
  const NmeaReadResult ours = read_nmea(gpsd_path(log), options);
  LogComparison c;
  for (const GpsdTpv& t : read_gpsd_tpv(gpsd_path(log) + ".chk")) {
    ++c.tpv;
    const GnssFix* hit = nullptr;
    for (const GnssFix& f : ours.fixes) {
      if (std::abs(f.time_of_day_s - t.tod) < 1e-3 && matches(t, f)) {
        hit = &f;
        break;
      }
    }
    if (!hit) {
      c.misses.push_back(log + ".chk line " + std::to_string(t.chk_line));
      continue;
    }
    ++c.matched;
    if (t.date && hit->date_known) {
      ++c.dates_compared;
      const auto ours_days = static_cast<std::int64_t>(std::floor(hit->t_unix_s / 86400.0));
      ++c.date_shift_days[iso_days(*t.date) - ours_days];
    }
  }
  return c;
}

// gpsd's TPV reports vs our fixes on gpsd's 19 regression logs (gpsd commit 63627276, 2020:
// `altMSL` and `altHAE` present; firefly-II.log.chk is older and has only RMC-based reports
// without altitude, where `alt` would be MSL).
//
// Measured: all 477 TPV reports with a position are matched (lat/lon to 1e-7 deg, altMSL and
// altHAE to 1 mm) in every log, so no log is below 99 % and no reason is owed. Notes on how:
// - TPVs without `time` (after GSA or GLL, 20 of them) take the time of day of the last timed
//   sentence echoed before them in the .chk.
// - firefly-II: all 23 GGA have wrong checksums; gpsd drops them too, its TPVs come from RMC.
// - mtk-3301: two TPVs come from GGA with quality 0, hence keep_invalid_fixes above.
//
// Dates (`shift` = gpsd date − our date, in days; our dates are the sentences' RMC/ZDA dates):
// gpsd re-dates every log recorded before its build's week-rollover pivot by 1024 GPS weeks
// (7168 days), e.g. neo-m8n.log: RMC 180315 = 2015-03-18, gpsd 2034-11-01. The logs recorded
// after 2019-04-06 (and GPSmap-76S, whose only two position reports carry no time) agree.
struct DateExpectation {
  const char* log;
  std::int64_t shift_days;
};
constexpr std::int64_t kWeekRollover_days = 1024 * 7;
constexpr DateExpectation kDateShifts[] = {
    {"GPSmap-76S.log", 0},                      // no dated TPV
    {"beidou-bd.log", kWeekRollover_days},      // 2015-02-25 -> 2034-10-11
    {"beidou-gb.log", kWeekRollover_days},      // 2015-03-02 -> 2034-10-16
    {"com-1289.log", kWeekRollover_days},       // 2007-10-12 -> 2027-05-28
    {"et-332.log", kWeekRollover_days},         // 2010-04-23 -> 2029-12-07
    {"firefly-II.log", kWeekRollover_days},     // 2010-07-08 -> 2030-02-21
    {"gp-320fw-2019-04-06-overflow.log", 0},
    {"gp-320fw-2019-04-07-coldboot.log", 0},
    {"hemi.log", 0},
    {"humminbird-M37.log", kWeekRollover_days}, // 2006-09-16 -> 2026-05-02
    {"isync.log", kWeekRollover_days},          // 2016-02-03 -> 2035-09-19
    {"mt3339.log", kWeekRollover_days},         // 2015-04-13 -> 2034-11-27
    {"mtk-3301.log", kWeekRollover_days},       // 2008-08-23 -> 2028-04-08
    {"neo-m8n.log", kWeekRollover_days},        // 2015-03-18 -> 2034-11-01
    {"rst39.log", kWeekRollover_days},          // 2014-02-19 -> 2033-10-05
    {"sirfstarv-nmea.log", 0},
    {"skytraq-dgps.log", kWeekRollover_days},   // 2016-04-07 -> 2035-11-22
    {"ublox-lea-5h.log", kWeekRollover_days},   // 2010-08-21 -> 2030-04-06
    {"ublox-zed-f9p-nmea.log", 0},
};

TEST(NmeaGpsd, PositionsMatchGpsdReports) {
  std::size_t tpv = 0;
  std::size_t matched = 0;
  for (const char* log : kGpsdLogs) {
    const LogComparison c = compare_with_gpsd(log);
    tpv += c.tpv;
    matched += c.matched;
    ASSERT_GT(c.tpv, 0u) << log;
    // No log is below 99 % today (see the table above); a log that drops below must get its
    // reason written here.
    EXPECT_GE(static_cast<double>(c.matched), 0.99 * static_cast<double>(c.tpv))
        << log << ": " << c.matched << "/" << c.tpv << ", first miss " << (c.misses.empty() ? "" : c.misses[0]);
  }
  EXPECT_EQ(tpv, 477u);
  EXPECT_GE(static_cast<double>(matched), 0.98 * static_cast<double>(tpv));
  EXPECT_EQ(matched, tpv);
}

TEST(NmeaGpsd, DatesFollowSentencesAndGpsdDiffersByWeekRollover) {
  std::size_t compared = 0;
  for (const DateExpectation& e : kDateShifts) {
    const LogComparison c = compare_with_gpsd(e.log);
    compared += c.dates_compared;
    for (const auto& [shift, count] : c.date_shift_days) {
      EXPECT_EQ(shift, e.shift_days) << e.log << ": " << count << " reports shifted by " << shift << " days";
    }
    if (e.shift_days != 0) {
      EXPECT_FALSE(c.date_shift_days.empty()) << e.log;
    }
  }
  EXPECT_GT(compared, 400u);
}

TEST(NmeaGpsd, NeoM8nDateIsTheSentenceDate) {
  const NmeaReadResult r = read_nmea(gpsd_path("neo-m8n.log"));
  ASSERT_FALSE(r.fixes.empty());
  const GnssFix& f = r.fixes.back();
  ASSERT_TRUE(f.date_known);
  EXPECT_EQ(static_cast<std::int64_t>(std::floor(f.t_unix_s / 86400.0)), days_from_civil(2015, 3, 18));
}

TEST(NmeaGpsd, BadFilesAreCountedNotFatal) {
  const NmeaReadResult firefly = read_nmea(gpsd_path("firefly-II.log"));
  EXPECT_EQ(firefly.counters.bad_checksum, 23u);  // every GGA
  EXPECT_EQ(firefly.fixes.size(), 23u);            // positions from RMC, no height
  EXPECT_FALSE(firefly.fixes[0].alt_msl_m.has_value());

  const NmeaReadResult cold = read_nmea(gpsd_path("gp-320fw-2019-04-07-coldboot.log"));
  EXPECT_EQ(cold.counters.nul_bytes, 12u);
  EXPECT_EQ(cold.counters.bad_checksum, 32u);
  EXPECT_EQ(cold.counters.interrupted, 3u);
  EXPECT_GT(cold.counters.bad_syntax, 0u);
  EXPECT_GT(cold.counters.invalid_fixes_dropped, 0u);  // void RMCs at 0/0
  EXPECT_FALSE(cold.warnings.empty());
  EXPECT_NE(cold.warnings[0].find("gp-320fw-2019-04-07-coldboot.log:"), std::string::npos);

  const NmeaReadResult isync = read_nmea(gpsd_path("isync.log"));
  EXPECT_EQ(isync.counters.interrupted, 1u);  // the GSV cut by $PTNTA
  EXPECT_EQ(isync.counters.bad_checksum, 0u);  // the GSV's tail line holds no '$': a junk line
  EXPECT_EQ(read_nmea(gpsd_path("com-1289.log")).counters.bad_checksum, 1u);
  const NmeaReadResult mtk = read_nmea(gpsd_path("mtk-3301.log"));
  EXPECT_EQ(mtk.counters.missing_checksum, 3u);
  EXPECT_GT(mtk.counters.proprietary, 0u);
  const NmeaReadResult et = read_nmea(gpsd_path("et-332.log"));
  // The GSA whose "*33" has terminal escape codes written into it: non-printable, skipped.
  EXPECT_EQ(et.counters.bad_syntax, 1u);
  EXPECT_EQ(et.counters.missing_checksum, 0u);
}

// ---- hand-written sentences ----

std::string sentence(const std::string& body) {
  char buf[4];
  std::snprintf(buf, sizeof buf, "%02X", nmea_checksum(body));
  return "$" + body + "*" + buf + "\r\n";
}

NmeaReadResult parse(const std::string& text, const NmeaReadOptions& options = {}) {
  return parse_nmea_bytes(text, "mem.nmea", options);
}

TEST(NmeaSentence, Checksum) {
  EXPECT_EQ(nmea_checksum("GPRMC,005947.00,A,3715.6616,N,12157.6709,W,0.0,0.0,080710,,"), 0x2F);
  NmeaSentence s;
  EXPECT_EQ(parse_nmea_sentence({"$GPRMC,005947.00,A,3715.6616,N,12157.6709,W,0.0,0.0,080710,,*2F", false}, s),
            NmeaSentenceFault::none);
  EXPECT_TRUE(s.has_checksum);
  EXPECT_EQ(s.talker, "GP");
  EXPECT_EQ(s.type, "RMC");
  EXPECT_EQ(s.fields.size(), 11u);
  EXPECT_EQ(parse_nmea_sentence({"$GPRMC,005947.00,A,3715.6616,N,12157.6709,W,0.0,0.0,080710,,*2E", false}, s),
            NmeaSentenceFault::bad_checksum);
  EXPECT_EQ(parse_nmea_sentence({"$GPRMC,005947.00,A*2", false}, s), NmeaSentenceFault::bad_checksum_syntax);
  EXPECT_EQ(parse_nmea_sentence({"$GPZDA,005947.00,08,07,2010,+00,00", false}, s), NmeaSentenceFault::none);
  EXPECT_FALSE(s.has_checksum);
  EXPECT_EQ(parse_nmea_sentence({"$GPZDA,005947.00,08", true}, s), NmeaSentenceFault::interrupted);
  EXPECT_EQ(parse_nmea_sentence({"$11,3,1", false}, s), NmeaSentenceFault::bad_address);
  EXPECT_EQ(parse_nmea_sentence({"$PMTK010,002", false}, s), NmeaSentenceFault::none);
  EXPECT_TRUE(s.proprietary);
}

TEST(NmeaSentence, GoodBadAndMissingChecksumsInAFile) {
  const std::string good = sentence("GPGGA,120000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
  std::string bad = sentence("GPGGA,120001.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
  bad[bad.size() - 3] = bad[bad.size() - 3] == '0' ? '1' : '0';
  const std::string missing = "$GPGGA,120002.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,\n";
  const NmeaReadResult r = parse(good + bad + missing);
  EXPECT_EQ(r.counters.bad_checksum, 1u);
  EXPECT_EQ(r.counters.missing_checksum, 1u);
  ASSERT_EQ(r.fixes.size(), 2u);
  EXPECT_EQ(r.fixes[1].time_of_day_s, 12 * 3600.0 + 2);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0].rfind("mem.nmea:2: wrong checksum", 0), 0u) << r.warnings[0];

  NmeaReadOptions strict;
  strict.require_checksum = true;
  EXPECT_EQ(parse(good + bad + missing, strict).fixes.size(), 1u);

  const NmeaReadResult wrong = read_nmea(test::data_path("nmea/gnss_lib_py/nmea_w_wrong_checksum.nmea"));
  EXPECT_EQ(wrong.counters.bad_checksum, 2u);
  const NmeaReadResult none = read_nmea(test::data_path("nmea/gnss_lib_py/nmea_no_checksum.nmea"));
  EXPECT_EQ(none.counters.missing_checksum, 4u);
  EXPECT_EQ(none.fixes.size(), read_nmea(test::data_path("nmea/gnss_lib_py/nmea_w_correct_checksum.nmea")).fixes.size());
}

TEST(NmeaFix, GgaSouthWestWithHeights) {
  const NmeaReadResult r = parse(sentence("GPGGA,123519.25,4807.0381234,S,01131.0004567,W,4,08,0.9,545.4,M,46.9,M,1.0,0000"));
  ASSERT_EQ(r.fixes.size(), 1u);
  const GnssFix& f = r.fixes[0];
  EXPECT_EQ(f.lat_deg, -(48.0 + 7.0381234 / 60.0));
  EXPECT_EQ(f.lon_deg, -(11.0 + 31.0004567 / 60.0));
  EXPECT_DOUBLE_EQ(f.time_of_day_s, 12 * 3600.0 + 35 * 60.0 + 19.25);
  EXPECT_EQ(f.quality, 4);
  EXPECT_EQ(f.num_sats, 8);
  EXPECT_EQ(f.hdop, 0.9);
  EXPECT_EQ(f.alt_msl_m, 545.4);
  EXPECT_EQ(f.geoid_sep_m, 46.9);
  ASSERT_TRUE(f.alt_hae_m);
  EXPECT_DOUBLE_EQ(*f.alt_hae_m, 592.3);
  EXPECT_TRUE(f.valid);
  EXPECT_FALSE(f.date_known);
  EXPECT_TRUE(std::isnan(f.t_unix_s));
  EXPECT_FALSE(f.speed_mps.has_value());
  EXPECT_FALSE(f.sigma_lat_m.has_value());
}

TEST(NmeaFix, GgaEmptyFields) {
  const NmeaReadResult r = parse(sentence("GNGGA,010203,4807.038,N,01131.000,E,1,,,,M,,M,,"));
  ASSERT_EQ(r.fixes.size(), 1u);
  const GnssFix& f = r.fixes[0];
  EXPECT_EQ(f.talker, "GN");
  EXPECT_FALSE(f.num_sats || f.hdop || f.alt_msl_m || f.geoid_sep_m || f.alt_hae_m);
  // An epoch without any position is not a fix.
  const NmeaReadResult empty = parse(sentence("GPGGA,010203,,,,,0,00,,,M,,M,,"));
  EXPECT_TRUE(empty.fixes.empty());
  EXPECT_EQ(empty.counters.epochs_without_position, 1u);
}

TEST(NmeaFix, RmcDateSpeedCourseAndVoidStatus) {
  const NmeaReadResult r = parse(sentence("GNRMC,225446.50,A,4916.45,N,12311.12,W,000.5,054.7,191194,020.3,E,D"));
  ASSERT_EQ(r.fixes.size(), 1u);
  const GnssFix& f = r.fixes[0];
  EXPECT_TRUE(f.date_known);
  EXPECT_EQ(f.t_unix_s, days_from_civil(1994, 11, 19) * 86400.0 + 22 * 3600 + 54 * 60 + 46.5);
  EXPECT_DOUBLE_EQ(*f.speed_mps, 0.5 * 1852.0 / 3600.0);
  EXPECT_EQ(f.course_deg, 54.7);
  EXPECT_EQ(f.status, 'A');
  EXPECT_EQ(f.mode, 'D');
  EXPECT_EQ(f.lon_deg, -(123.0 + 11.12 / 60.0));

  const std::string void_rmc = sentence("GPRMC,000001,V,0000.0000,N,00000.0000,E,,,161206,,,N");
  EXPECT_TRUE(parse(void_rmc).fixes.empty());
  EXPECT_EQ(parse(void_rmc).counters.invalid_fixes_dropped, 1u);
  NmeaReadOptions keep;
  keep.keep_invalid_fixes = true;
  const NmeaReadResult kept = parse(void_rmc, keep);
  ASSERT_EQ(kept.fixes.size(), 1u);
  EXPECT_FALSE(kept.fixes[0].valid);
}

TEST(NmeaFix, EpochMergesGnsGstGsaVtgZda) {
  const std::string text =
      sentence("GBGNS,074155.799,3114.8770,N,12135.2463,E,ANNA,05,1.3,156.9,8.3,,0000") +
      sentence("GPGST,074155.799,0.9,2.1,1.4,35.5,1.5,1.8,3.2") +
      sentence("GNGSA,A,3,01,11,31,14,22,32,04,25,03,,,,1.56,0.91,1.27,1") +
      sentence("GNVTG,12.5,T,,M,1.0,N,1.852,K,A") +
      sentence("GPZDA,074155.799,25,02,2015,00,00") +
      sentence("GBGNS,074156.799,3114.8771,N,12135.2464,E,NNNN,05,1.3,156.9,8.3,,0000");
  const NmeaReadResult r = parse(text);
  ASSERT_EQ(r.fixes.size(), 1u);  // the second GNS has mode NNNN: invalid, dropped
  const GnssFix& f = r.fixes[0];
  EXPECT_EQ(f.talker, "GB");
  EXPECT_EQ(f.lat_deg, 31.0 + 14.8770 / 60.0);
  EXPECT_EQ(f.num_sats, 5);
  EXPECT_EQ(f.hdop, 1.3);  // GNS's, not GSA's 0.91
  EXPECT_EQ(f.pdop, 1.56);
  EXPECT_EQ(f.vdop, 1.27);
  EXPECT_EQ(f.fix_type, 3);
  EXPECT_EQ(f.alt_msl_m, 156.9);
  EXPECT_DOUBLE_EQ(*f.alt_hae_m, 165.2);
  EXPECT_EQ(f.range_rms_m, 0.9);
  EXPECT_EQ(f.ellipse_major_m, 2.1);
  EXPECT_EQ(f.ellipse_minor_m, 1.4);
  EXPECT_EQ(f.ellipse_orient_deg, 35.5);
  EXPECT_EQ(f.sigma_lat_m, 1.5);
  EXPECT_EQ(f.sigma_lon_m, 1.8);
  EXPECT_EQ(f.sigma_alt_m, 3.2);
  EXPECT_EQ(f.course_deg, 12.5);
  EXPECT_DOUBLE_EQ(*f.speed_mps, 1852.0 / 3600.0);
  EXPECT_TRUE(f.date_known);
  EXPECT_DOUBLE_EQ(f.t_unix_s, days_from_civil(2015, 2, 25) * 86400.0 + 7 * 3600 + 41 * 60 + 55.799);
  EXPECT_EQ(r.counters.invalid_fixes_dropped, 1u);
}

TEST(NmeaFix, MidnightRolloverAdvancesTheDate) {
  const std::string text = sentence("GPRMC,235959.00,A,4807.038,N,01131.000,E,0.0,0.0,311299,,,A") +
                           sentence("GPGGA,000000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,") +
                           sentence("GPGGA,000001.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
  const NmeaReadResult r = parse(text);
  ASSERT_EQ(r.fixes.size(), 3u);
  EXPECT_EQ(r.counters.day_rollovers, 1u);
  const double midnight = days_from_civil(2000, 1, 1) * 86400.0;
  EXPECT_EQ(r.fixes[0].t_unix_s, midnight - 1.0);
  EXPECT_EQ(r.fixes[1].t_unix_s, midnight);
  EXPECT_EQ(r.fixes[2].t_unix_s, midnight + 1.0);
}

TEST(NmeaFix, DateAppliesToFollowingFixesOnly) {
  const NmeaReadResult r = parse(sentence("GPGGA,100000,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,") +
                                 sentence("GPZDA,100001,08,07,2010,00,00") +
                                 sentence("GPGGA,100001,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,") +
                                 sentence("GPGGA,100002,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,"));
  ASSERT_EQ(r.fixes.size(), 3u);
  EXPECT_FALSE(r.fixes[0].date_known);
  EXPECT_TRUE(r.fixes[1].date_known);
  EXPECT_EQ(r.fixes[2].t_unix_s, days_from_civil(2010, 7, 8) * 86400.0 + 36002.0);
}

TEST(NmeaInput, InjectedSentenceNulBytesLeadingSpaceAndLineEnds) {
  const std::string gga = sentence("GPGGA,120000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
  // A GSV cut off by the GGA written into the middle of it.
  NmeaReadResult r = parse("$GPGSV,4,1,15,02,11,115,36,0" + gga);
  EXPECT_EQ(r.counters.interrupted, 1u);
  EXPECT_EQ(r.fixes.size(), 1u);

  std::string nul = "$GPRMC,000346.03,A,4808";
  nul += std::string(3, '\0') + "      \r\n" + gga;
  r = parse(nul);
  EXPECT_EQ(r.counters.nul_bytes, 3u);
  EXPECT_EQ(r.counters.bad_syntax, 1u);
  EXPECT_EQ(r.fixes.size(), 1u);

  r = parse("  \t" + gga);
  EXPECT_EQ(r.fixes.size(), 1u);

  // Lone CR line ends: two lines, two epochs.
  std::string cr = sentence("GPGGA,120000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,") +
                   sentence("GPGGA,120001.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
  std::string only_cr;
  for (char ch : cr) {
    if (ch != '\n') only_cr += ch;
  }
  r = parse(only_cr);
  EXPECT_EQ(r.counters.lines, 2u);
  EXPECT_EQ(r.fixes.size(), 2u);
}

TEST(NmeaInput, MalformedCategoriesAreCounted) {
  const std::string good = sentence("GPGGA,120000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,");
  const std::string text = sentence("GPVTG,12.5,T,,M,1.0,N,1.852,K,A") +                  // no epoch yet
                           good +
                           sentence("GPGGA,120001.00,4807.038,N,01131.000") +               // field count
                           sentence("GPGGA,120002.00,48x7.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,") +
                           sentence("GPGGA,120003.00,4807.038,Q,01131.000,E,1,08,0.9,545.4,M,46.9,M,,") +
                           sentence("GPGGA,120004.00,9107.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,") +
                           sentence("GPGGA,120005.00,4860.000,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,") +
                           sentence("GPGGA,250000.00,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,") +
                           sentence("GPRMC,120006.00,A,4807.038,N,01131.000,E,0.0,0.0,310299,,,A") +
                           sentence("GPGSV,1,1,01,02,11,115,36") + sentence("PSRF151,1") +
                           sentence("11GGA,1,2") + "random junk\n" + "# a comment\n";
  const NmeaReadResult r = parse(text);
  const NmeaCounters& c = r.counters;
  EXPECT_EQ(c.no_time, 1u);
  EXPECT_EQ(c.bad_field_count, 1u);
  EXPECT_EQ(c.bad_number, 2u);    // 48x7.038, hemisphere Q
  EXPECT_EQ(c.out_of_range, 4u);  // lat 91, minutes 60, hour 25, 31 February
  EXPECT_EQ(c.unsupported, 1u);
  EXPECT_EQ(c.proprietary, 1u);
  EXPECT_EQ(c.bad_syntax, 1u);
  EXPECT_EQ(c.non_nmea_lines, 2u);
  EXPECT_EQ(c.used, 1u);
  EXPECT_EQ(r.fixes.size(), 1u);
  EXPECT_EQ(r.warnings.size(), 10u);  // every skipped sentence and the junk line; not the comment
  EXPECT_EQ(r.warnings[2].rfind("mem.nmea:4: malformed latitude", 0), 0u) << r.warnings[2];

  NmeaReadOptions capped;
  capped.max_warnings = 3;
  const NmeaReadResult rc = parse(text, capped);
  EXPECT_EQ(rc.warnings.size(), 3u);
  EXPECT_EQ(rc.counters.warnings_dropped, 7u);
}

TEST(NmeaInput, UnusableInputThrows) {
  EXPECT_THROW(parse(std::string("\x01\x02\xff garbage\n\x00\x00", 15)), InputError);
  EXPECT_THROW(parse(""), InputError);
  EXPECT_THROW(read_nmea(test::data_path("nmea/does-not-exist.nmea")), InputError);
  // Only a wrong checksum: no usable sentence.
  EXPECT_THROW(parse("$GPZDA,005947.00,08,07,2010,+00,00*00\n"), InputError);
}

TEST(NmeaInput, AndroidPixel6Wrapped) {
  const NmeaReadResult r = read_nmea(test::data_path("nmea/gnss_lib_py/pixel6.nmea"));
  EXPECT_EQ(r.counters.android_wrapped, 96u);
  EXPECT_EQ(r.counters.bad_checksum, 0u);
  ASSERT_FALSE(r.fixes.empty());
  const GnssFix& f = r.fixes[0];
  EXPECT_EQ(f.lat_deg, 37.0 + 25.590397 / 60.0);
  EXPECT_EQ(f.lon_deg, -(122.0 + 10.422534 / 60.0));
  ASSERT_TRUE(f.date_known);
  // The phone's own stamp for this GGA is 1699400577561 ms: the UTC fix time is 0.561 s earlier.
  EXPECT_EQ(f.t_unix_s, 1699400577.0);
}

TEST(NmeaInput, EveryDataFileParses) {
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(test::data_path("nmea"))) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".log" && ext != ".nmea") continue;
    ++files;
    NmeaReadResult r;
    EXPECT_NO_THROW(r = read_nmea(entry.path().string())) << entry.path();
    EXPECT_FALSE(r.fixes.empty()) << entry.path();
  }
  EXPECT_EQ(files, 23u);
}

TEST(NmeaTime, GpsUtcOffset) {
  EXPECT_EQ(utc_unix_to_gps_s(kGpsEpochUnix_s, 0.0), 0.0);
  EXPECT_EQ(utc_unix_to_gps_s(1699400577.0), 1699400577.0 - 315964800.0 + 18.0);
  EXPECT_EQ(gps_s_to_utc_unix(utc_unix_to_gps_s(1.5e9, 17.0), 17.0), 1.5e9);
  EXPECT_EQ(days_from_civil(1970, 1, 1), 0);
  EXPECT_EQ(days_from_civil(1980, 1, 6) * 86400.0, kGpsEpochUnix_s);
  EXPECT_EQ(days_from_civil(2000, 3, 1) - days_from_civil(2000, 2, 28), 2);
}

}  // namespace
}  // namespace georeg::io
