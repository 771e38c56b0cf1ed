// Tests of the georeg command line on the built binary: the good path checks the numbers written
// to result.json; each bad input checks the `error:` line, the exit code and that nothing was
// written.

#include "io/matrix_text.hpp"
#include "io/point_cloud_io.hpp"
#include "test_data.hpp"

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
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("georeg_cli_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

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
    for (const auto& e : fs::directory_iterator(dir_)) {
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

  fs::path dir_;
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
  return Eigen::AngleAxisd((b.inverse() * a).linear()).angle() * 180.0 / M_PI;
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
  fs::path dir;
  explicit InputDir(const std::string& name)
      : dir(fs::temp_directory_path() / ("georeg_cli_in_" + std::to_string(::getpid()) + "_" + name)) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~InputDir() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream((dir / name).string()) << text;
    return (dir / name).string();
  }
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
}

TEST_F(Cli, TrajectoryBadConfigurationNamesTheKey) {
  const std::string config = std::string(GEOREG_SOURCE_DIR) + "/examples/comma2k19.yaml";
  expect_error(run("trajectory --config " + config + " --out " + path("t.csv") + " --set gnss.lever_arm_sigmaa=1"),
               {"comma2k19.yaml", "gnss.lever_arm_sigmaa", "unknown key"});
  expect_error(run("trajectory --config " + config + " --out " + path("t.csv") + " --set lidar.file=x.csv"),
               {"'lidar'", "unknown key"});
  expect_error(run("trajectory --config " + config + " --out " + path("t.csv") + " --set gnss.sigma_m=[1,1]"),
               {"gnss.sigma_m", "three numbers"});
  InputDir in("cfg");
  std::string text = slurp(config);
  text.erase(text.find("  lever_arm_m:"), text.find('\n', text.find("  lever_arm_m:")) - text.find("  lever_arm_m:") + 1);
  const std::string no_lever = in.write("no_lever.yaml", text);
  fs::copy(std::string(GEOREG_SOURCE_DIR) + "/examples", in.dir, fs::copy_options::skip_existing | fs::copy_options::recursive);
  expect_error(run("trajectory --config " + no_lever + " --out " + path("t.csv")), {"gnss.lever_arm_m", "missing"});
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
