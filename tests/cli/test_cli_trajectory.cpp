// `georeg trajectory` and `georeg trajectory evaluate` on the built binary: the comma2k19 solution
// from its YAML (local, UTM, planar models, variance components) evaluated against the reference,
// evaluation of TUM files with a window and alignment, and bad configuration or input as one
// `error:` line.

#include "support/test_config.hpp"
#include "cli_fixture.hpp"
#include "support/data.hpp"
#include "support/scratch_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using georeg::test::data_path;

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

TEST_F(Cli, TrajectoryEvaluateMeasuresAKnownCrossTrackOffsetInAWindowAndAfterAlignment) {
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

TEST_F(Cli, TrajectoryEvaluateBadInputFailsNamingTheFileLineOrOption) {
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
  const CliRun r = run("trajectory --config " + config + " --out " + path("traj.csv") + " --smooth");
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
TEST_F(Cli, TrajectoryVarianceComponentsWritePerWindowAndPooledFactors) {
  const std::string config = std::string(GEOREG_SOURCE_DIR) + "/examples/comma2k19.yaml";
  const CliRun r = run("trajectory --config " + config + " --out " + path("vce.csv") +
                       " --set 'tests.variance_components={window_s: 20}'");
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

TEST_F(Cli, TrajectoryPlanarModelsFromTheSameConfigAreWithinOneMetre) {
  const std::string config = std::string(GEOREG_SOURCE_DIR) + "/examples/comma2k19.yaml";
  for (const char* model : {"planar-straight", "planar-circle", "planar-kinematic"}) {
    const CliRun r = run("trajectory --config " + config + " --model " + model + " --out " + path("p.tum"));
    ASSERT_EQ(r.exit_code, 0) << model << ": " << r.err;
    EXPECT_NE(r.out.find(model), std::string::npos) << r.out;
    const CliRun e = run("trajectory evaluate --est " + path("p.tum") + " --ref " + data_path(kComma + "reference_pose.csv") +
                         " --ref-format comma2k19 --out " + path("m.json"));
    ASSERT_EQ(e.exit_code, 0) << e.err;
    std::ifstream in(path("m.json"));
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_LE(j["ate_h_rms_m"].get<double>(), 1.0) << model;  // planar models within 1 m
  }
}
