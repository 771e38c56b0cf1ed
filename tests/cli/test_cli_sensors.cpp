// `georeg sensors convert | inspect | calibrate` on the built binary: NMEA and KF-GINS fixes to
// CSV, stream inspection, the comma2k19 calibration from .npy streams and from mapped CSV, and bad
// input as one `error:` line.

#include "support/test_config.hpp"
#include "cli_fixture.hpp"
#include "support/data.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

namespace fs = std::filesystem;
using georeg::test::data_path;
using georeg::test::repo_test_path;

namespace {

/// The `key: number` lines of a calib.yaml written by `georeg sensors calibrate`.
std::map<std::string, double> read_calibration(const std::string& file) {
  std::map<std::string, double> v;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(':');
    if (line.empty() || line[0] == '#' || colon == std::string::npos) continue;
    v[line.substr(0, colon)] = std::stod(line.substr(colon + 1));
  }
  return v;
}

}  // namespace

TEST_F(Cli, SensorsConvertWritesFixesCsv) {
  const std::string log = data_path("nmea/gpsd_test_daemon/ublox-zed-f9p-nmea.log");
  const CliRun r = run("sensors convert " + log + " --out " + path("fixes.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(path("fixes.csv"));
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  EXPECT_EQ(header, "t_unix_s,lat_deg,lon_deg,alt_msl_m,alt_hae_m,quality,num_sats,hdop");
  // First ZED-F9P fix of the log (2019-04-12 00:39:56 UTC, Dunedin): GGA 4552.65403,S 17030.00668,E, 14.2 m MSL.
  EXPECT_EQ(first.rfind("1555029596,-45.8775671666", 0), 0u) << first;
  std::size_t lines = 1;
  while (std::getline(in, first)) ++lines;
  EXPECT_GT(lines, 20u);
}

TEST_F(Cli, SensorsInspectReportsRateGapsAndBadRecords) {
  const CliRun r = run("sensors inspect " + data_path("nmea/gpsd_test_daemon/gp-320fw-2019-04-07-coldboot.log") + " " +
                       data_path("nmea/gpsd_test_daemon/skytraq-dgps.log"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("32 bad checksum"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("12 NUL bytes"), std::string::npos);
  EXPECT_NE(r.out.find("96 fixes"), std::string::npos);
  EXPECT_NE(r.out.find("(1.00 Hz)"), std::string::npos);
  EXPECT_NE(r.out.find("units: latitude/longitude deg WGS 84"), std::string::npos);
}

TEST_F(Cli, SensorsConvertFailsOnMissingOrNonNmeaInputAndUnknownFormat) {
  expect_error(run("sensors convert " + path("missing.nmea") + " --out " + path("fixes.csv")), {"missing.nmea", "cannot"});
  expect_error(run("sensors convert " + repo_test_path("cli/all_nan.xyz") + " --out " + path("fixes.csv")),
               {"all_nan.xyz", "NMEA"});
  expect_error(run("sensors convert " + data_path("nmea/gpsd_test_daemon/hemi.log") + " --format rinex --out " +
                   path("fixes.csv")),
               {"--format", "rinex"});
}

TEST_F(Cli, SensorsCalibrateRecoversComma2k19ScaleOffsetAndLatenciesFromTheSensorsAlone) {
  const std::string d = data_path("trajectory/comma2k19_example1/original/processed_log/");
  const CliRun r = run("sensors calibrate --gnss " + d + "GNSS/live_gnss_ublox --imu " + d + "IMU/gyro_uncalibrated --odo " +
                       d + "CAN/speed --out " + path("calib.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::map<std::string, double> v = read_calibration(path("calib.yaml"));
  for (const char* key : {"odometer_scale", "gyro_z_offset_rad_per_s", "gnss_speed_latency_s", "gnss_position_latency_s"}) {
    ASSERT_TRUE(v.count(key)) << key;
    ASSERT_TRUE(v.count(std::string(key) + "_sigma")) << key;
    EXPECT_GT(v[std::string(key) + "_sigma"], 0.0) << key;
  }
  // The data README: true / CAN distance = 1/0.9914; raw-gyro offset from the reference pose
  // 0.0677 rad/s (tests/trajectory/test_calibration.cpp derives it); u-blox speed 0.20 +- 0.05 s
  // late by its time stamps; positions behave as if about 0.07 s late.
  EXPECT_NEAR(v["odometer_scale"], 1.0 / 0.9914, 0.002 * 1.0087);
  EXPECT_NEAR(v["gyro_z_offset_rad_per_s"], 0.06775, 0.005);
  EXPECT_NEAR(v["gnss_speed_latency_s"], 0.20, 0.05);
  EXPECT_GT(v["gnss_position_latency_s"], 0.03);
  EXPECT_LT(v["gnss_position_latency_s"], 0.13);
  EXPECT_LT(v["gnss_position_latency_s"], v["gnss_speed_latency_s"]);
}

TEST_F(Cli, SensorsCalibrateFailsOnAMissingStreamOrUnknownFormat) {
  const std::string d = data_path("trajectory/comma2k19_example1/original/processed_log/");
  expect_error(run("sensors calibrate --gnss " + path("nope") + " --imu " + d + "IMU/gyro --odo " + d + "CAN/speed --out " +
                   path("calib.yaml")),
               {"nope"});
  expect_error(run("sensors calibrate --gnss " + d + "GNSS/live_gnss_ublox --imu " + d + "IMU/gyro --odo " + d +
                   "CAN/speed --format csv --out " + path("calib.yaml")),
               {"--format", "csv"});
}

TEST_F(Cli, SensorsConvertKfGinsTurnsGpsWeekSecondsIntoUnixTime) {
  const std::string file = data_path("trajectory/kf-gins_demo_gnss_only/GNSS-RTK.txt");
  const CliRun r = run("sensors convert " + file + " --format kfgins --week 2020 --out " + path("kf.csv"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(path("kf.csv"));
  std::string header, first;
  std::getline(in, header);
  std::getline(in, first);
  // 456250 s into GPS week 2020 is 2018-09-28 06:44:10 GPS time = 06:43:52 UTC (18 leap seconds).
  EXPECT_EQ(first, "1538117032,30.4447858054,114.4718661162,,21.095,,,");
  fs::remove(path("kf.csv"));
  expect_error(run("sensors convert " + file + " --format rinex --out " + path("x.csv")), {"--format", "rinex"});
}

TEST_F(Cli, SensorsCalibrateFromCsvWithColumnMapsAgreesWithTheNpyStreams) {
  const std::string c = data_path("trajectory/comma2k19_example1/csv/");
  const std::string ex = std::string(GEOREG_SOURCE_DIR) + "/examples/";
  const CliRun r = run("sensors calibrate --format csv --gnss " + c + "gnss_ublox_fix.csv --gnss-map " + ex +
                       "comma2k19_gnss.yaml --imu " + c + "imu.csv --imu-map " + ex +
                       "comma2k19_imu.yaml --gyro-stream gyro_uncal_down --odo " + c + "can_speed.csv --odo-map " + ex +
                       "comma2k19_can.yaml --out " + path("calib.yaml"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::map<std::string, double> v = read_calibration(path("calib.yaml"));
  EXPECT_NEAR(v["odometer_scale"], 1.0 / 0.9914, 0.002 * 1.0087);
  EXPECT_NEAR(v["gyro_z_offset_rad_per_s"], 0.06775, 0.005);
  EXPECT_NEAR(v["gnss_speed_latency_s"], 0.20, 0.05);
  // The csv/ copies differ from the .npy arrays only in printed digits, and the map converts units.
  fs::remove(path("calib.yaml"));
  expect_error(run("sensors calibrate --format csv --gnss " + c + "gnss_ublox_fix.csv --imu " + c + "imu.csv --odo " + c +
                   "can_speed.csv --out " + path("calib.yaml")),
               {"--gnss-map"});
}

TEST_F(Cli, SensorsInspectReportsRowsUnitsAndStepsOfMappedCsvStreams) {
  const CliRun r = run("sensors inspect " + data_path("trajectory/comma2k19_example1/csv/can_speed.csv") + " --map " +
                       std::string(GEOREG_SOURCE_DIR) + "/examples/comma2k19_can.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("4974 rows"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("odo_speed [m/s]"), std::string::npos);
  EXPECT_NE(r.out.find("0 backward steps"), std::string::npos);
}
