// Tests of the georeg command line on the built binary: the good path checks the numbers written
// to result.json; each bad input checks the `error:` line, the exit code and that nothing was
// written.

#include "support/scratch_dir.hpp"
#include "core/constants.hpp"
#include "io/matrix_text.hpp"
#include "io/point_cloud_io.hpp"
#include "support/data.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace fs = std::filesystem;
using georeg::test::data_path;
using georeg::test::repo_test_path;

namespace {

struct CliRun {
  int exit_code;
  std::string out, err;
};

class Cli : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return dir_.file(name); }

  CliRun run(const std::string& args) const {
    const std::string out = path("stdout.txt"), err = path("stderr.txt");
    const std::string cmd = std::string(GEOREG_BIN) + " " + args + " > " + out + " 2> " + err;
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  }

  static std::string slurp(const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  /// Files in the work dir other than the captured stdout/stderr.
  std::vector<std::string> outputs() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_.path())) {
      const std::string n = e.path().filename().string();
      if (n != "stdout.txt" && n != "stderr.txt") names.push_back(n);
    }
    return names;
  }

  void expect_error(const CliRun& r, const std::vector<std::string>& phrases) const {
    EXPECT_NE(r.exit_code, 0);
    ASSERT_EQ(r.err.rfind("error: ", 0), 0u) << "stderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line expected: " << r.err;
    for (const auto& p : phrases) EXPECT_NE(r.err.find(p), std::string::npos) << "missing '" << p << "' in: " << r.err;
    EXPECT_TRUE(outputs().empty()) << "left behind: " << outputs().front();
  }

  georeg::test::ScratchDir dir_;
};

const std::string kHdl = "pointclouds/hdl32_lidar_pair_koide/small_gicp/";

Eigen::Isometry3d matrix_from_json(const nlohmann::json& j) {
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = j[r][c].get<double>();
  return Eigen::Isometry3d(M);
}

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

double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd((b.inverse() * a).linear()).angle() * 180.0 / georeg::kPi;
}

}  // namespace

TEST_F(Cli, RegisterGicpWritesResultAndAlignedCloud) {
  const std::string src = data_path(kHdl + "source.ply"), tgt = data_path(kHdl + "target.ply");
  const CliRun r = run("register --source " + src + " --target " + tgt + " --method gicp --out " + path("result.json") +
                    " --aligned " + path("aligned.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("converged"), std::string::npos);

  std::ifstream in(path("result.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"T_target_source", "converged", "iterations", "fitness", "inlier_rmse", "num_inliers",
                          "information", "covariance", "degenerate", "timing_ms", "termination"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  const Eigen::Isometry3d T = matrix_from_json(j["T_target_source"]);
  const Eigen::Isometry3d ref = georeg::io::read_transform_text(data_path(kHdl + "T_target_source.txt"));
  EXPECT_LT(rotation_error_deg(T, ref), 1.0);
  EXPECT_LT((ref.inverse() * T).translation().norm(), 0.05);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_FALSE(j["degenerate"].get<bool>());
  EXPECT_GT(j["fitness"].get<double>(), 0.9);
  EXPECT_GT(j["num_inliers"].get<int>(), 5000);
  EXPECT_EQ(j["information"].size(), 6u);
  EXPECT_EQ(j["information"][0].size(), 6u);
  EXPECT_GT(j["information"][3][3].get<double>(), 0.0);
  for (const char* stage : {"downsample", "preprocess", "optimize", "evaluate", "total"}) {
    EXPECT_TRUE(j["timing_ms"].contains(stage)) << stage;
  }

  // The aligned cloud is the full-resolution source moved by T.
  const auto source = georeg::io::read_point_cloud(src);
  const auto aligned = georeg::io::read_point_cloud(path("aligned.ply"));
  ASSERT_EQ(aligned.size(), source.size());
  for (std::size_t i = 0; i < source.size(); i += 997) {
    EXPECT_LT((aligned.points[i] - T * source.points[i]).norm(), 1e-4);
  }
  EXPECT_TRUE(aligned.has_intensity());
}

TEST_F(Cli, RegisterNdtFromInitMatrixAndThreadsAgree) {
  const std::string src = data_path(kHdl + "source.ply"), tgt = data_path(kHdl + "target.ply");
  const std::string init = data_path(kHdl + "T_target_source.txt");
  for (int threads : {1, 2}) {
    const std::string out = path("ndt" + std::to_string(threads) + ".json");
    const CliRun r = run("register --source " + src + " --target " + tgt + " --method ndt --init " + init +
                      " --threads " + std::to_string(threads) + " --quiet --out " + out);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.out.empty());
  }
  std::ifstream a(path("ndt1.json")), b(path("ndt2.json"));
  const nlohmann::json ja = nlohmann::json::parse(a), jb = nlohmann::json::parse(b);
  EXPECT_EQ(ja["T_target_source"], jb["T_target_source"]);
  EXPECT_EQ(ja["options"]["method"], "ndt");
  const Eigen::Isometry3d ref = georeg::io::read_transform_text(init);
  EXPECT_LT(rotation_error_deg(matrix_from_json(ja["T_target_source"]), ref), 1.0);
}

TEST_F(Cli, MissingSourceFile) {
  const CliRun r = run("register --source " + path("nope.ply") + " --target " + data_path(kHdl + "target.ply") +
                    " --out " + path("result.json"));
  expect_error(r, {"nope.ply", "cannot"});
}

TEST_F(Cli, CorruptSourceFile) {
  const CliRun r = run("register --source " + repo_test_path("io/truncated.ply") + " --target " +
                    data_path(kHdl + "target.ply") + " --out " + path("result.json"));
  expect_error(r, {"truncated.ply"});
}

TEST_F(Cli, EmptyFile) {
  const CliRun r = run("register --source " + data_path(kHdl + "source.ply") + " --target " +
                    repo_test_path("io/empty.pcd") + " --out " + path("result.json"));
  expect_error(r, {"empty.pcd"});
}

TEST_F(Cli, CloudWithoutFinitePoints) {
  const CliRun r = run("register --source " + repo_test_path("cli/all_nan.xyz") + " --target " +
                    data_path(kHdl + "target.ply") + " --out " + path("result.json"));
  expect_error(r, {"all_nan.xyz", "no finite points"});
}

TEST_F(Cli, UnknownMethod) {
  const CliRun r = run("register --source " + data_path(kHdl + "source.ply") + " --target " +
                    data_path(kHdl + "target.ply") + " --method sicp --out " + path("result.json"));
  expect_error(r, {"--method", "sicp"});
}

TEST_F(Cli, BadInitMatrices) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"cli/matrix_15_numbers.txt", "expected 16 numbers"},
      {"cli/matrix_not_rigid.txt", "orthonormal rotation"},
      {"cli/matrix_bad_token.txt", "expected a finite number"},
      {"cli/does_not_exist.txt", "cannot open"}};
  for (const auto& [file, phrase] : cases) {
    const CliRun r = run("register --source " + data_path(kHdl + "source.ply") + " --target " +
                      data_path(kHdl + "target.ply") + " --init " + repo_test_path(file) + " --out " +
                      path("result.json"));
    expect_error(r, {fs::path(file).filename().string(), phrase});
  }
}

TEST_F(Cli, BadOptionValueAndMissingRequired) {
  CliRun r = run("register --source " + data_path(kHdl + "source.ply") + " --target " + data_path(kHdl + "target.ply") +
              " --max-corr -1 --out " + path("result.json"));
  expect_error(r, {"max_correspondence_distance"});
  r = run("register --source " + data_path(kHdl + "source.ply") + " --out " + path("result.json"));
  expect_error(r, {"--target"});
  r = run("register --source " + data_path(kHdl + "source.ply") + " --target " + data_path(kHdl + "target.ply") +
          " --threads two --out " + path("result.json"));
  expect_error(r, {"--threads"});
}

TEST_F(Cli, UnwritableOutputLeavesNothing) {
  const CliRun r = run("register --source " + data_path(kHdl + "source.ply") + " --target " +
                    data_path(kHdl + "target.ply") + " --aligned " + path("aligned.ply") + " --out " +
                    path("missing_dir/result.json"));
  expect_error(r, {"missing_dir/result.json"});
}

TEST_F(Cli, HelpAndVersion) {
  CliRun r = run("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("register"), std::string::npos);
  r = run("register --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--max-corr"), std::string::npos);
  r = run("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("georeg"), std::string::npos);
}

TEST_F(Cli, LasInfoJsonSimple) {
  const CliRun r = run("las info --json " + data_path("pointclouds/las_laz_samples/pdal/simple.las"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["version"], "1.2");
  EXPECT_EQ(j["point_format"], 3);
  EXPECT_EQ(j["point_record_length"], 34);
  EXPECT_EQ(j["point_count"], 1065);
  for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(j["scale"][a].get<double>(), 0.01);
  const double min[3] = {635619.85, 848899.70, 406.59}, max[3] = {638982.55, 853535.43, 586.38};
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(j["min"][a].get<double>(), min[a], 1e-6);
    EXPECT_NEAR(j["max"][a].get<double>(), max[a], 1e-6);
    EXPECT_NEAR(j["points"]["min"][a].get<double>(), min[a], 1e-6);  // "bbox ok"
    EXPECT_NEAR(j["points"]["max"][a].get<double>(), max[a], 1e-6);
  }
  EXPECT_EQ(j["offset"].size(), 3u);
  EXPECT_TRUE(j["vlrs"].is_array());
  EXPECT_TRUE(j["vlrs"].empty());
  EXPECT_EQ(j["generating_software"], "TerraScan");
  EXPECT_EQ(j["points"]["count"], 1065);
  std::uint64_t by_return = 0;
  for (const auto& [k, n] : j["points"]["by_return"].items()) by_return += n.get<std::uint64_t>();
  EXPECT_EQ(by_return, 1065u);
}

TEST_F(Cli, LasInfoJsonAutzenVlrs) {
  const CliRun r = run("las info --json " + data_path("pointclouds/las_laz_samples/pdal/autzen_trim.las"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["version"], "1.2");
  EXPECT_EQ(j["point_format"], 3);
  EXPECT_EQ(j["point_count"], 110000);
  EXPECT_NEAR(j["min"][0].get<double>(), 636001.76, 1e-6);
  EXPECT_NEAR(j["max"][2].get<double>(), 520.51, 1e-6);
  ASSERT_EQ(j["vlrs"].size(), 5u);  // GeoTIFF 34735/6/7 and WKT 2112 twice
  int geotiff = 0, wkt = 0;
  for (const auto& v : j["vlrs"]) {
    EXPECT_TRUE(v.contains("user_id") && v.contains("description") && v.contains("length"));
    const int id = v["record_id"];
    geotiff += id >= 34735 && id <= 34737;
    wkt += id == 2112;
  }
  EXPECT_EQ(geotiff, 3);
  EXPECT_EQ(wkt, 2);
}

TEST_F(Cli, LasInfoBadInput) {
  CliRun r = run("las info " + data_path("pointclouds/las_laz_samples/pdal/simple.laz"));
  expect_error(r, {"simple.laz", "LAZ not supported yet"});
  r = run("las info " + path("missing.las"));
  expect_error(r, {"missing.las", "cannot open"});
}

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

TEST_F(Cli, SensorsBadInput) {
  expect_error(run("sensors convert " + path("missing.nmea") + " --out " + path("fixes.csv")), {"missing.nmea", "cannot"});
  expect_error(run("sensors convert " + repo_test_path("cli/all_nan.xyz") + " --out " + path("fixes.csv")),
               {"all_nan.xyz", "NMEA"});
  expect_error(run("sensors convert " + data_path("nmea/gpsd_test_daemon/hemi.log") + " --format rinex --out " +
                   path("fixes.csv")),
               {"--format", "rinex"});
}

TEST_F(Cli, SensorsCalibrateComma2k19FromTheSensorsAlone) {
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

TEST_F(Cli, SensorsCalibrateBadInput) {
  const std::string d = data_path("trajectory/comma2k19_example1/original/processed_log/");
  expect_error(run("sensors calibrate --gnss " + path("nope") + " --imu " + d + "IMU/gyro --odo " + d + "CAN/speed --out " +
                   path("calib.yaml")),
               {"nope"});
  expect_error(run("sensors calibrate --gnss " + d + "GNSS/live_gnss_ublox --imu " + d + "IMU/gyro --odo " + d +
                   "CAN/speed --format csv --out " + path("calib.yaml")),
               {"--format", "csv"});
}

TEST_F(Cli, SensorsConvertKfGinsWithGpsWeek) {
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

TEST_F(Cli, SensorsInspectMappedCsvStreams) {
  const CliRun r = run("sensors inspect " + data_path("trajectory/comma2k19_example1/csv/can_speed.csv") + " --map " +
                       std::string(GEOREG_SOURCE_DIR) + "/examples/comma2k19_can.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("4974 rows"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("odo_speed [m/s]"), std::string::npos);
  EXPECT_NE(r.out.find("0 backward steps"), std::string::npos);
}

// --- georeg trajectory evaluate ---------------------------------------------------------------

namespace {

/// Inputs written outside the Cli work dir, so expect_error's "nothing written" check still holds.
struct InputDir {
  georeg::test::ScratchDir scratch;
  fs::path dir = scratch.path();
  explicit InputDir(const std::string&) {}
  std::string write(const std::string& name, const std::string& text) const { return scratch.write(name, text); }
};

const std::string kComma = "trajectory/comma2k19_example1/csv/";

}  // namespace

TEST_F(Cli, TrajectoryEvaluateComma2k19WritesMetrics) {
  const CliRun r = run("trajectory evaluate --est " + data_path(kComma + "gnss_ublox_fix.csv") +
                       " --est-format comma2k19-gnss --ref " + data_path(kComma + "reference_pose.csv") +
                       " --ref-format comma2k19 --rpe-delta 10m --out " + path("metrics.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_NE(r.out.find("ATE horizontal RMS"), std::string::npos) << r.out;
  std::ifstream in(path("metrics.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"ate_h_rms_m", "ate_3d_rms_m", "heading_rms_deg", "max_h_error_m", "ate_up_rms_m",
                          "along_track_rms_m", "cross_track_rms_m", "roll_rms_deg", "pitch_rms_deg", "rpe", "counts",
                          "settings", "alignment", "frame", "warnings"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  // The README's figure for the u-blox fixes at t_boot_s.
  EXPECT_NEAR(j["ate_h_rms_m"].get<double>(), 1.47, 0.05);
  EXPECT_NEAR(j["max_h_error_m"].get<double>(), 2.46, 0.05);
  EXPECT_TRUE(j["heading_rms_deg"].is_null());  // fixes carry no attitude
  EXPECT_EQ(j["counts"]["estimate"].get<int>(), 579);
  EXPECT_EQ(j["counts"]["matched"].get<int>(), 579);
  EXPECT_EQ(j["settings"]["alignment"].get<std::string>(), "none");
  EXPECT_EQ(j["settings"]["rpe_unit"].get<std::string>(), "m");
  EXPECT_GT(j["rpe"]["pairs"].get<int>(), 500);
}

TEST_F(Cli, TrajectoryEvaluateTumWithOffsetWindowAndAlignment) {
  InputDir in("tum");
  std::string ref = "# world: unspecified\n", est;
  for (int k = 0; k <= 100; ++k) {  // 1 m/s east, heading east (90 deg about z from north = x east)
    const std::string t = std::to_string(k * 0.5), x = std::to_string(0.5 * k);
    ref += t + " " + x + " 0 0 0 0 0 1\n";
    est += t + " " + x + " 0.75 0 0 0 0 1\n";  // 0.75 m to the left of track
  }
  const std::string ref_file = in.write("ref.tum", ref), est_file = in.write("est.txt", est);
  CliRun r = run("trajectory evaluate --est " + est_file + " --ref " + ref_file + " --window 10:40 --out " +
                 path("m.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(std::ifstream(path("m.json")));
  EXPECT_NEAR(j["ate_h_rms_m"].get<double>(), 0.75, 1e-12);
  EXPECT_NEAR(j["cross_track_mean_m"].get<double>(), 0.75, 1e-12);
  EXPECT_NEAR(j["heading_rms_deg"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(j["counts"]["matched"].get<int>(), 61);
  EXPECT_EQ(j["counts"]["outside_window"].get<int>(), 40);
  EXPECT_EQ(j["settings"]["window_start_s"].get<double>(), 10.0);
  r = run("trajectory evaluate --est " + est_file + " --ref " + ref_file + " --align origin --out " + path("m.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = nlohmann::json::parse(std::ifstream(path("m.json")));
  EXPECT_NEAR(j["ate_3d_rms_m"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(j["alignment"]["method"].get<std::string>(), "origin");
}

TEST_F(Cli, TrajectoryEvaluateBadInput) {
  InputDir in("bad");
  const std::string ref = in.write("ref.tum", "1 0 0 0 0 0 0 1\n2 1 0 0 0 0 0 1\n");
  const std::string bad = in.write("bad.tum", "1 0 0 0 0 0 0 1\n2 1 0 0 0 0 1\n");
  // Missing estimate file.
  expect_error(run("trajectory evaluate --est " + in.dir.string() + "/none.tum --ref " + ref + " --out " +
                   path("m.json")),
               {"none.tum"});
  // Malformed line: the file, the line and what was expected.
  expect_error(run("trajectory evaluate --est " + bad + " --ref " + ref + " --out " + path("m.json")),
               {"bad.tum", "line 2", "expected 8"});
  // Unknown extension, unknown format, bad option values, no time overlap.
  expect_error(run("trajectory evaluate --est " + in.write("e.dat", "1 0 0 0 0 0 0 1\n") + " --ref " + ref +
                   " --out " + path("m.json")),
               {"e.dat", "extension"});
  expect_error(run("trajectory evaluate --est " + ref + " --est-format evo --ref " + ref + " --out " + path("m.json")),
               {"unknown trajectory format 'evo'"});
  expect_error(run("trajectory evaluate --est " + ref + " --ref " + ref + " --align affine --out " + path("m.json")),
               {"alignment 'affine'"});
  expect_error(run("trajectory evaluate --est " + ref + " --ref " + ref + " --rpe-delta 10km --out " + path("m.json")),
               {"--rpe-delta"});
  expect_error(run("trajectory evaluate --est " + ref + " --ref " + ref + " --time-offset 100 --out " + path("m.json")),
               {"no estimate epoch"});
}

TEST_F(Cli, TrajectoryFromTheComma2k19ConfigThenEvaluate) {
  const std::string config = std::string(GEOREG_SOURCE_DIR) + "/examples/comma2k19.yaml";
  const CliRun r = run("trajectory --config " + config + " --out " + path("traj.csv") + " --smooth --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("gnss_position"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("latency"), std::string::npos) << r.out;
  const std::string log = slurp(path("traj.tests.csv"));
  EXPECT_GT(std::count(log.begin(), log.end(), '\n'), 1000);  // one row per update, header first
  const CliRun e = run("trajectory evaluate --est " + path("traj.csv") + " --ref " + data_path(kComma + "reference_pose.csv") +
                       " --ref-format comma2k19 --out " + path("metrics.json"));
  ASSERT_EQ(e.exit_code, 0) << e.err;
  std::ifstream in(path("metrics.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_LE(j["ate_h_rms_m"].get<double>(), 0.5);
  EXPECT_LE(j["max_h_error_m"].get<double>(), 1.0);
  EXPECT_LE(j["heading_rms_deg"].get<double>(), 1.3);
  // With a camera-to-IMU boresight the attitude is compared body to body; the settings say which.
  const CliRun b = run("trajectory evaluate --est " + path("traj.csv") + " --ref " + data_path(kComma + "reference_pose.csv") +
                       " --ref-format comma2k19 --ref-boresight 0,0,1 --ref-lever 0,0,0 --out " + path("metrics_b.json"));
  ASSERT_EQ(b.exit_code, 0) << b.err;
  std::ifstream bin(path("metrics_b.json"));
  const nlohmann::json jb = nlohmann::json::parse(bin);
  EXPECT_EQ(jb["settings"]["ref_boresight_deg"], nlohmann::json({0.0, 0.0, 1.0}));
  EXPECT_NE(jb["heading_rms_deg"].get<double>(), j["heading_rms_deg"].get<double>());
  EXPECT_EQ(jb["ate_h_rms_m"].get<double>(), j["ate_h_rms_m"].get<double>());  // no lever: same positions
}

// Variance-component estimation from the YAML (here by --set): a CSV of per-window factors and a
// pooled factor per sensor group in the summary.
TEST_F(Cli, TrajectoryVarianceComponentsWindowsAndPooledFactors) {
  const std::string config = std::string(GEOREG_SOURCE_DIR) + "/examples/comma2k19.yaml";
  const CliRun r = run("trajectory --config " + config + " --out " + path("vce.csv") +
                       " --quiet --set 'tests.variance_components={window_s: 20}'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* group : {"variance factor gnss_position", "variance factor odometer_speed", "variance factor non_holonomic"})
    EXPECT_NE(r.out.find(group), std::string::npos) << r.out;
  const std::string csv = slurp(path("vce.variance.csv"));
  EXPECT_EQ(csv.rfind("t_start_s,t_end_s,group,observations,redundancy,weighted_sum,variance_factor", 0), 0u) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 * 3);  // 57 s: three 20 s windows x three groups
}

// `--frame utm`: the same solution in WGS 84 / UTM zone 10 N (EPSG:32610 in the header, grid
// coordinates of the San Francisco Peninsula), evaluated against the reference to the same figures.
TEST_F(Cli, TrajectoryInUtmEvaluatesTheSame) {
  const std::string config = std::string(GEOREG_SOURCE_DIR) + "/examples/comma2k19.yaml";
  const std::string ref = data_path(kComma + "reference_pose.csv");
  double h_rms[2];
  for (int k = 0; k < 2; ++k) {
    const std::string out = path(k ? "utm.csv" : "enu.csv");
    const CliRun r = run("trajectory --config " + config + " --out " + out + " --quiet" + (k ? " --frame utm" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::ifstream in(out);
    std::string world, time, header, row;
    std::getline(in, world), std::getline(in, time), std::getline(in, header), std::getline(in, row);
    if (k) {
      EXPECT_EQ(world, "# world: EPSG:32610");
      const double e = std::stod(row.substr(row.find(',') + 1));
      EXPECT_GT(e, 5.4e5);
      EXPECT_LT(e, 5.5e5);
    } else {
      EXPECT_EQ(world.rfind("# world: local_enu", 0), 0u) << world;
    }
    const CliRun e = run("trajectory evaluate --est " + out + " --ref " + ref + " --ref-format comma2k19 --out " +
                         path(k ? "m_utm.json" : "m_enu.json"));
    ASSERT_EQ(e.exit_code, 0) << e.err;
    std::ifstream m(path(k ? "m_utm.json" : "m_enu.json"));
    h_rms[k] = nlohmann::json::parse(m)["ate_h_rms_m"].get<double>();
  }
  EXPECT_NEAR(h_rms[1], h_rms[0], 1e-6);
}

TEST_F(Cli, TrajectoryBadConfigurationNamesTheKey) {
  const std::string config = std::string(GEOREG_SOURCE_DIR) + "/examples/comma2k19.yaml";
  expect_error(run("trajectory --config " + config + " --out " + path("t.csv") + " --set gnss.lever_arm_sigmaa=1"),
               {"comma2k19.yaml", "gnss.lever_arm_sigmaa", "unknown key"});
  expect_error(run("trajectory --config " + config + " --out " + path("t.csv") + " --set lidar.file=x.csv"),
               {"'lidar'", "unknown key"});
  expect_error(run("trajectory --config " + config + " --out " + path("t.csv") + " --set gnss.sigma_m=[1,1]"),
               {"gnss.sigma_m", "three numbers"});
  expect_error(run("trajectory --config " + config + " --out " + path("t.csv") +
                   " --set 'tests.variance_components={window: 20}'"),
               {"tests.variance_components.window", "unknown key"});
  expect_error(run("trajectory --config " + config + " --out " + path("t.csv") + " --frame ecef"),
               {"--frame 'ecef'", "expected local, utm or EPSG"});
  InputDir in("cfg");
  std::string text = slurp(config);
  text.erase(text.find("  lever_arm_m:"), text.find('\n', text.find("  lever_arm_m:")) - text.find("  lever_arm_m:") + 1);
  const std::string no_lever = in.write("no_lever.yaml", text);
  fs::copy(std::string(GEOREG_SOURCE_DIR) + "/examples", in.dir, fs::copy_options::skip_existing | fs::copy_options::recursive);
  expect_error(run("trajectory --config " + no_lever + " --out " + path("t.csv")), {"gnss.lever_arm_m", "missing"});
}

// `georeg odometry` on the 6-frame 64-beam sequence: a TUM with 6 poses at 10 Hz, the first the
// identity, the last ~3.58 m ahead (data README: chain 5->0 = 3.576 m); a bad directory gives one
// `error:` line, exit 1 and no output.
TEST_F(Cli, OdometryWritesSixPosesAndRejectsABadDirectory) {
  const std::string seq = data_path("pointclouds/hdl64_kitti_format_sequence_patchworkpp/velodyne");
  const CliRun r = run("odometry --scans " + seq + " --out " + path("traj.tum") + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream in(path("traj.tum"));
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<double> v;
    for (double x; ss >> x;) v.push_back(x);
    rows.push_back(v);
  }
  ASSERT_EQ(rows.size(), 6u);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    ASSERT_EQ(rows[k].size(), 8u);
    EXPECT_NEAR(rows[k][0], 0.1 * k, 1e-9);
  }
  EXPECT_NEAR(rows[0][1], 0.0, 1e-12);
  EXPECT_NEAR(rows[0][7], 1.0, 1e-12);
  EXPECT_NEAR(rows[5][1], 3.576, 0.02);
  EXPECT_NEAR(rows[5][2], 0.058, 0.02);

  fs::remove(path("traj.tum"));
  const CliRun bad = run("odometry --scans " + path("no_such_dir") + " --out " + path("bad.tum"));
  EXPECT_EQ(bad.exit_code, 1);
  expect_error(bad, {"no_such_dir", "no such scan file or folder"});
}

TEST_F(Cli, TrajectoryPlanarModelsFromTheSameConfig) {
  const std::string config = std::string(GEOREG_SOURCE_DIR) + "/examples/comma2k19.yaml";
  for (const char* model : {"planar-straight", "planar-circle", "planar-kinematic"}) {
    const CliRun r = run("trajectory --config " + config + " --model " + model + " --out " + path("p.tum") + " --quiet");
    ASSERT_EQ(r.exit_code, 0) << model << ": " << r.err;
    EXPECT_NE(r.out.find(model), std::string::npos) << r.out;
    const CliRun e = run("trajectory evaluate --est " + path("p.tum") + " --ref " + data_path(kComma + "reference_pose.csv") +
                         " --ref-format comma2k19 --out " + path("m.json"));
    ASSERT_EQ(e.exit_code, 0) << e.err;
    std::ifstream in(path("m.json"));
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_LE(j["ate_h_rms_m"].get<double>(), 1.0) << model;  // issue 6: planar models <= 1 m
  }
}

// --- register --coarse targets (issue 4 item 3 / 4) ----------------------------------------------

namespace {

/// Five target centres in the HDL-32E target scan's frame; the source file holds them mapped by the
/// reference transform, with a fixed +-0.5 mm error pattern; `wrong_id` is put 0.4 m off in the
/// target file (a mistaken target); `id_offset` renames the source ids.
void write_hdl_targets(const std::string& src_csv, const std::string& tgt_csv, int wrong_id, int id_offset) {
  const Eigen::Isometry3d ref = georeg::io::read_transform_text(data_path(kHdl + "T_target_source.txt"));
  const std::vector<Eigen::Vector3d> in_target = {
      {4.0, 1.0, 0.2}, {-2.0, 5.0, 0.5}, {-5.0, -3.0, 0.1}, {3.0, -6.0, 0.8}, {1.0, 2.0, 1.5}};
  std::ofstream s(src_csv), t(tgt_csv);
  s.precision(10);
  t.precision(10);
  s << "id,x,y,z,sigma_x,sigma_y,sigma_z\n";
  t << "# target scan, sigmas from --target-sigma\n";
  for (std::size_t i = 0; i < in_target.size(); ++i) {
    const int id = static_cast<int>(i) + 1;
    const double e = (i % 2 ? 0.0005 : -0.0005);
    const Eigen::Vector3d a = ref.inverse() * in_target[i] + Eigen::Vector3d(e, -e, e);
    const Eigen::Vector3d b = in_target[i] + (id == wrong_id ? Eigen::Vector3d(0.4, 0.0, 0.0) : Eigen::Vector3d(-e, 0.0, e));
    s << id + id_offset << ',' << a.x() << ',' << a.y() << ',' << a.z() << ",0.001,0.001,0.001\n";
    t << id << ',' << b.x() << ',' << b.y() << ',' << b.z() << '\n';
  }
}

}  // namespace

TEST_F(Cli, RegisterCoarseTargetsExcludesTheWrongTargetThenRunsTheFineStage) {
  const std::string src = data_path(kHdl + "source.ply"), tgt = data_path(kHdl + "target.ply");
  const Eigen::Isometry3d ref = georeg::io::read_transform_text(data_path(kHdl + "T_target_source.txt"));
  write_hdl_targets(path("s.csv"), path("t.csv"), 5, 0);
  const CliRun r = run("register --source " + src + " --target " + tgt + " --coarse targets --source-targets " +
                       path("s.csv") + " --target-targets " + path("t.csv") + " --out " + path("result.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("excluded target 5"), std::string::npos) << r.out;
  std::ifstream in(path("result.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  const nlohmann::json& c = j["coarse"];
  EXPECT_EQ(c["method"], "targets");
  EXPECT_EQ(c["matching"], "id");
  EXPECT_TRUE(c["valid"].get<bool>());
  EXPECT_EQ(c["correspondences"].get<int>(), 5);
  EXPECT_EQ(c["inliers"].get<int>(), 4);
  ASSERT_EQ(c["excluded"].size(), 1u);
  EXPECT_EQ(c["excluded"][0]["target_id"].get<int>(), 5);
  EXPECT_GT(std::abs(c["excluded"][0]["w"].get<double>()), c["w_critical"].get<double>());
  EXPECT_EQ(c["residuals"].size(), 5u);
  EXPECT_FALSE(c["residuals"][4]["used"].get<bool>());
  EXPECT_NEAR(c["residuals"][4]["v"][0].get<double>(), -0.4, 0.01);  // the 0.4 m it was put off by
  EXPECT_EQ(c["covariance"].size(), 6u);
  EXPECT_GT(c["covariance"][2][2].get<double>(), 0.0);
  EXPECT_EQ(c["redundancy"].get<int>(), 6);
  EXPECT_GT(c["sigma0"].get<double>(), 0.0);
  EXPECT_LT(c["sigma0"].get<double>(), 2.0);
  const Eigen::Isometry3d Tc = matrix_from_json(c["T_target_source"]);
  EXPECT_LT(rotation_error_deg(Tc, ref), 0.02);
  EXPECT_LT((ref.inverse() * Tc).translation().norm(), 0.003);
  // The fine stage ran from it.
  const Eigen::Isometry3d T = matrix_from_json(j["T_target_source"]);
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_LT(rotation_error_deg(T, ref), 1.0);
  EXPECT_LT((ref.inverse() * T).translation().norm(), 0.05);

  // Without ids: the same targets matched by their distances (source ids renamed 101..105); the
  // wrong target fits no distance and is left out of the match.
  write_hdl_targets(path("s2.csv"), path("t2.csv"), 5, 100);
  const CliRun g = run("register --source " + src + " --target " + tgt + " --coarse targets --target-matching geometry" +
                       " --source-targets " + path("s2.csv") + " --target-targets " + path("t2.csv") + " --quiet --out " +
                       path("geometry.json"));
  ASSERT_EQ(g.exit_code, 0) << g.err;
  std::ifstream gin(path("geometry.json"));
  const nlohmann::json gj = nlohmann::json::parse(gin);
  EXPECT_EQ(gj["coarse"]["matching"], "geometry");
  ASSERT_EQ(gj["coarse"]["matching_result"]["matches"].size(), 4u);
  for (const auto& m : gj["coarse"]["matching_result"]["matches"]) EXPECT_EQ(m[0].get<int>(), m[1].get<int>() + 100);
  EXPECT_LT(rotation_error_deg(matrix_from_json(gj["coarse"]["T_target_source"]), ref), 0.02);
}

TEST_F(Cli, RegisterCoarseTargetsBadInput) {
  const std::string clouds = "register --source " + data_path(kHdl + "source.ply") + " --target " +
                             data_path(kHdl + "target.ply") + " --out " + path("result.json");
  {
    std::ofstream(path("bad.csv")) << "id,x,y,z\n1,0,0,0\n2,1,x,0\n";
    std::ofstream(path("ok.csv")) << "1,0,0,0\n2,1,0,0\n3,0,1,0\n";
  }
  CliRun r = run(clouds + " --coarse targets --source-targets " + path("ok.csv") + " --target-targets " + path("bad.csv"));
  std::filesystem::remove(path("bad.csv"));
  std::filesystem::remove(path("ok.csv"));
  expect_error(r, {"bad.csv", "line 3", "y 'x'", "finite number"});

  r = run(clouds + " --coarse targets --source-targets " + path("s.csv"));
  expect_error(r, {"--coarse targets needs --source-targets and --target-targets"});
  r = run(clouds + " --source-targets " + path("s.csv"));
  expect_error(r, {"need --coarse targets"});
  r = run(clouds + " --coarse targets --source-targets a.csv --target-targets b.csv --target-matching name");
  expect_error(r, {"--target-matching", "expected id or geometry"});
  r = run(clouds + " --coarse targets --source-targets " + path("missing.csv") + " --target-targets b.csv");
  expect_error(r, {"missing.csv"});

  // Two common ids only: the coarse stage fails (exit 3), result.json says why, nothing else written.
  {
    std::ofstream(path("s.csv")) << "1,0,0,0\n2,5,0,0\n3,0,5,0\n";
    std::ofstream(path("t.csv")) << "1,0,0,0\n2,5,0,0\n4,0,5,0\n";
  }
  r = run(clouds + " --coarse targets --source-targets " + path("s.csv") + " --target-targets " + path("t.csv") +
          " --aligned " + path("aligned.ply"));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_EQ(r.err.rfind("error: coarse registration failed: 2 target pairs, at least 3 needed", 0), 0u) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("aligned.ply")));
  std::ifstream in(path("result.json"));
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_FALSE(j["coarse"]["valid"].get<bool>());
  EXPECT_FALSE(j.contains("T_target_source"));
}

// ---- georeg georef / georeg convert ------------------------------------------------------------

#include "io/las.hpp"

namespace {

/// The georef / convert tests' inputs live beside the work dir, so outputs() sees only what georeg
/// wrote. The drive: 10 Hz poses from 100.0 to 101.0 s heading due east at 10 m/s in UTM 32N (on
/// the central meridian: convergence ~0, point scale k = 0.9996), level; position sigmas grow.
/// Three PCD frames of 200 points with per-point time and intensity.
class GeorefCli : public Cli {
 protected:
  static constexpr double kE0 = 500000.0, kN0 = 5400000.0, kU0 = 100.0, kK = 0.9996;
  static constexpr int kFrames = 3, kPoints = 200;

  void SetUp() override {
    Cli::SetUp();
    fs::create_directories(in_.path() / "scans");
    std::ofstream t(input("traj.csv"));
    t << "# world: EPSG:32632\n# time: gps_week_seconds\n"
      << "t_s,E_m,N_m,U_m,roll_deg,pitch_deg,heading_deg,sigma_E_m,sigma_N_m,sigma_U_m\n";
    for (int k = 0; k <= 10; ++k)
      t << 100.0 + 0.1 * k << "," << kE0 + k << ",5400000,100,0,0,90," << 0.01 + 0.001 * k << ",0.01,0.02\n";
    t.close();
    std::ofstream c(input("calib.yaml"));
    c << "lever_arm_m: [0.1, 0.0, 1.5]\nlever_arm_sigma_m: 0.002\nboresight_deg: [0, 0, 0]\n";
    c.close();
    for (int f = 0; f < kFrames; ++f) georeg::io::write_point_cloud(input("scans/frame_" + std::to_string(f) + ".pcd"), frame(f));
  }
  std::string input(const std::string& name) const { return in_.file(name); }

  static double point_time(int f, int j) { return 100.0 + 0.1 * f + 0.0004 * j; }
  static Eigen::Vector3d scanner_point(int j) { return {5.0 + 0.05 * j, -3.0 + 0.01 * j, 0.5 - 0.002 * j}; }

  static georeg::io::PointCloud frame(int f) {
    georeg::io::PointCloud c;
    for (int j = 0; j < kPoints; ++j) {
      c.points.push_back(scanner_point(j));
      c.time.push_back(point_time(f, j));
      c.intensity.push_back(static_cast<float>(10 + j));
      c.ring.push_back(static_cast<std::uint16_t>(j % 32));
    }
    return c;
  }

  /// Truth: body at (E0 + 10 (t - 100), N0, U0), axes = grid axes; horizontal offsets scaled by k.
  static Eigen::Vector3d expected_world(double t_pose, int j) {
    const Eigen::Vector3d offset = Eigen::Vector3d(0.1, 0.0, 1.5) + scanner_point(j);
    return {kE0 + 10.0 * (t_pose - 100.0) + kK * offset.x(), kN0 + kK * offset.y(), kU0 + offset.z()};
  }

  std::string georef_args(const std::string& out) const {
    return "georef --trajectory " + input("traj.csv") + " --scans " + input("scans") + " --calib " + input("calib.yaml") +
           " --out " + out;
  }

  georeg::test::ScratchDir in_;  ///< inputs, outside the work dir that expect_error checks
};

}  // namespace

TEST_F(GeorefCli, GeorefWritesLasWithGpsTimeFramesAndUtmCrs) {
  const CliRun r = run(georef_args(path("cloud.las")) + " --threads 2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // no progress when stderr is not a terminal
  for (const char* line : {"frames: 3\n", "points_in: 600\n", "points_written: 600\n", "world: EPSG:32632\n",
                           "dropped: range 0, angle 0, no_pose 0, invalid 0, voxel 0\n",
                           "time_span_s: 100.000000 100.279600 (0.279600 s)\n",
                           "trajectory_sigma_horizontal_m: 0.0141 0.0164\n", "trajectory_sigma_vertical_m: 0.0200 0.0200\n"}) {
    EXPECT_NE(r.out.find(line), std::string::npos) << "missing '" << line << "' in:\n" << r.out;
  }
  const georeg::io::LasFile las = georeg::io::read_las_file(path("cloud.las"));
  EXPECT_EQ(las.header.version(), "1.4");
  EXPECT_EQ(las.header.point_format, 6);
  EXPECT_NE(georeg::io::las_wkt(las.header).value_or("").find("\"32632\""), std::string::npos);
  ASSERT_EQ(las.points.size(), 600u);
  double max_err = 0.0;
  for (int f = 0; f < kFrames; ++f) {
    for (int j = 0; j < kPoints; ++j) {
      const georeg::io::LasPoint& p = las.points.records[f * kPoints + j];
      const Eigen::Vector3d q(p.x * las.header.scale[0] + las.header.offset[0], p.y * las.header.scale[1] + las.header.offset[1],
                              p.z * las.header.scale[2] + las.header.offset[2]);
      max_err = std::max(max_err, (q - expected_world(point_time(f, j), j)).cwiseAbs().maxCoeff());
      ASSERT_EQ(p.point_source_id, f);
      ASSERT_EQ(p.gps_time, point_time(f, j));
      ASSERT_EQ(p.intensity, 10 + j);
    }
  }
  EXPECT_LT(max_err, 2e-4);  // 0.05 mm LAS rounding + convergence (~2e-6 rad over 10 m)

  // One pose per frame: the last point of frame 0 lands 10 m/s x 0.0796 s behind.
  const CliRun off = run(georef_args(path("off.las")) + " --deskew off --voxel 0.001");
  ASSERT_EQ(off.exit_code, 0) << off.err;
  const georeg::io::PointCloud c = georeg::io::read_las(path("off.las"));
  ASSERT_EQ(c.size(), 600u);
  EXPECT_NEAR(c.points[kPoints - 1].x(), expected_world(point_time(0, 0), kPoints - 1).x(), 2e-4);
  EXPECT_NEAR(c.points[kPoints - 1].x() - expected_world(point_time(0, kPoints - 1), kPoints - 1).x(), -0.796, 2e-4);
}

TEST_F(GeorefCli, GeorefBadInputsFailWithOneErrorLine) {
  {
    std::ofstream c(input("bad_calib.yaml"));
    c << "lever_arm_m: [0, 0, 1]\nboresight_deg: [0, 0, 0]\nboresite_deg: [1, 0, 0]\n";
  }
  CliRun r = run("georef --trajectory " + input("traj.csv") + " --scans " + input("scans") + " --calib " +
                 input("bad_calib.yaml") + " --out " + path("cloud.las"));
  EXPECT_EQ(r.exit_code, 1);
  expect_error(r, {"bad_calib.yaml", "boresite_deg", "unknown key"});

  r = run("georef --trajectory " + input("missing.csv") + " --scans " + input("scans") + " --calib " + input("calib.yaml") +
          " --out " + path("cloud.las"));
  EXPECT_EQ(r.exit_code, 1);
  expect_error(r, {"missing.csv"});

  r = run("georef --trajectory " + input("traj.csv") + " --scans " + input("scans/nope.pcd") + " --calib " +
          input("calib.yaml") + " --out " + path("cloud.las"));
  EXPECT_EQ(r.exit_code, 1);
  expect_error(r, {"nope.pcd"});

  // A frame without point times (and no --frame-times) fails after others were processed: still
  // one line, and no LAS file.
  georeg::io::PointCloud no_time = frame(0);
  no_time.time.clear();
  georeg::io::write_point_cloud(input("scans/frame_9_notime.pcd"), no_time);
  r = run(georef_args(path("cloud.las")));
  EXPECT_EQ(r.exit_code, 1);
  expect_error(r, {"frame_9_notime.pcd", "--frame-times"});

  // With --frame-times the same frame georeferences by azimuth.
  {
    std::ofstream t(input("times.txt"));
    t << "100.0\n100.1\n100.2\n100.3\n";
  }
  r = run(georef_args(path("cloud.las")) + " --frame-times " + input("times.txt"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("frames: 4\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("points_written: 800\n"), std::string::npos) << r.out;
}

TEST_F(GeorefCli, ConvertKeepsWhatTheTargetHolds) {
  const std::string pcd = input("scans/frame_1.pcd");
  CliRun r = run("convert " + pcd + " " + path("a.las"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("200 points, dropped: ring\n"), std::string::npos) << r.out;
  const georeg::io::PointCloud las = georeg::io::read_las(path("a.las"));
  ASSERT_EQ(las.size(), 200u);
  ASSERT_TRUE(las.has_time() && las.has_intensity());
  for (int j = 0; j < kPoints; ++j) {
    ASSERT_LE((las.points[j] - scanner_point(j)).cwiseAbs().maxCoeff(), 0.5e-4 + 1e-12);
    ASSERT_EQ(las.time[j], point_time(1, j));
    ASSERT_EQ(las.intensity[j], 10 + j);
  }

  r = run("convert " + path("a.las") + " " + path("b.ply"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("dropped: LAS record fields"), std::string::npos) << r.out;
  const georeg::io::PointCloud ply = georeg::io::read_point_cloud(path("b.ply"));
  ASSERT_EQ(ply.size(), 200u);
  EXPECT_LE((ply.points[17] - las.points[17]).cwiseAbs().maxCoeff(), 1e-4);  // float32 when lossless to 0.1 mm
  EXPECT_EQ(ply.time[17], las.time[17]);

  r = run("convert " + path("a.las") + " " + path("c.las"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("200 points (LAS 1.4, point format 6), dropped: nothing"), std::string::npos) << r.out;
  EXPECT_TRUE(georeg::io::read_las_file(path("c.las")).points.records ==
              georeg::io::read_las_file(path("a.las")).points.records);
  for (const char* f : {"a.las", "b.ply", "c.las"}) fs::remove(path(f));

  r = run("convert " + input("missing.pcd") + " " + path("x.las"));
  EXPECT_EQ(r.exit_code, 1);
  expect_error(r, {"missing.pcd"});
  r = run("convert " + pcd + " " + path("x.foo"));
  EXPECT_EQ(r.exit_code, 1);
  expect_error(r, {"x.foo", "unknown point-cloud file extension"});
}
