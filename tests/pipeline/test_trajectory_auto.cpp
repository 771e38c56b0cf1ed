// `latency_s: auto` on a real drive that has what real drives have: the comma2k19 example with a
// 20 s GNSS outage and 8 fixes displaced by 8-25 m. The automatic estimate works on the clean spans
// (or falls back to a named prior); the run completes and stays near the camera reference.

#include "io/error.hpp"
#include "pipeline/navigation/trajectory_run.hpp"
#include "support/data.hpp"
#include "support/scratch_dir.hpp"
#include "support/test_config.hpp"
#include "trajectory/poses/evaluate.hpp"
#include "trajectory/poses/pose_trajectory_io.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using namespace georeg;

namespace {

const std::string kCsv = "trajectory/comma2k19_example1/csv/";

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

/// The u-blox fixes without those in [t0 + 20 s, t0 + 40 s) and with 8 fixes outside the outage
/// moved 8-25 m north or east (t_boot_s,lat_deg,lon_deg,... as the shipped file).
std::string damaged_fixes(std::size_t& dropped, std::size_t& displaced) {
  const std::vector<std::string> lines = read_lines(test::data_path(kCsv + "gnss_ublox_fix.csv"));
  std::string out = lines.at(0) + "\n";
  const double t0 = std::stod(lines.at(1));
  const double offsets_m[] = {8.0, 25.0, 12.0, 18.0, 9.0, 22.0, 15.0, 11.0};
  dropped = displaced = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::vector<std::string> f;
    std::stringstream row(lines[i]);
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    const double t = std::stod(f.at(0));
    if (t >= t0 + 20.0 && t < t0 + 40.0) {
      ++dropped;
      continue;
    }
    if (i % 45 == 0 && displaced < 8) {
      const double d = offsets_m[displaced];
      char cell[64];
      if (displaced % 2 == 0) {
        std::snprintf(cell, sizeof cell, "%.10f", std::stod(f[1]) + d / 111'000.0);  // north
        f[1] = cell;
      } else {
        std::snprintf(cell, sizeof cell, "%.10f", std::stod(f[2]) + d / 88'000.0);  // east, at 37.7 deg
        f[2] = cell;
      }
      ++displaced;
    }
    std::string joined;
    for (std::size_t k = 0; k < f.size(); ++k) joined += (k ? "," : "") + f[k];
    out += joined + "\n";
  }
  return out;
}

/// examples/comma2k19.yaml with its data in `dir` and its column maps from the examples folder.
std::string config_for(const test::ScratchDir& dir) {
  std::string yaml;
  for (const std::string& line : read_lines(std::string(GEOREG_SOURCE_DIR) + "/examples/comma2k19.yaml")) {
    std::string l = line;
    if (l.rfind("data_root:", 0) == 0) l = "data_root: " + dir.path().string();
    const std::size_t columns = l.find("columns: ");
    if (columns != std::string::npos) l.insert(columns + 9, std::string(GEOREG_SOURCE_DIR) + "/examples/");
    const std::size_t file = l.find("file: " + kCsv);
    if (file != std::string::npos) l.erase(file + 6, kCsv.size());
    yaml += l + "\n";
  }
  return yaml;
}

}  // namespace

TEST(LatencyAuto, SurvivesATwentySecondOutageAndDisplacedFixes) {
  const test::ScratchDir dir;
  for (const char* name : {"imu.csv", "can_speed.csv"}) {
    std::ifstream in(test::data_path(kCsv + name), std::ios::binary);
    std::ofstream(dir.file(name), std::ios::binary) << in.rdbuf();
  }
  std::size_t dropped = 0, displaced = 0;
  dir.write("gnss_ublox_fix.csv", damaged_fixes(dropped, displaced));
  ASSERT_GT(dropped, 150u);  // 20 s of 10 Hz fixes
  ASSERT_EQ(displaced, 8u);

  pipeline::TrajectoryJob job;
  job.config = dir.write("damaged.yaml", config_for(dir));
  job.out = dir.file("traj.csv");
  const pipeline::TrajectoryRun run = pipeline::run_trajectory(job);  // must not throw
  ASSERT_TRUE(run.ins.has_value());
  for (const std::string& w : run.config.warnings) std::printf("  %s\n", w.c_str());

  trajectory::EvaluateOptions eo;
  eo.rpe = false;
  const trajectory::MetricsResult m = trajectory::evaluate(
      trajectory::read_trajectory(job.out), trajectory::read_comma2k19_pose_csv(test::data_path(kCsv + "reference_pose.csv")),
      eo);
  RecordProperty("latency_source", run.config.latency_source);
  RecordProperty("latency_prior_s", std::to_string(run.config.options.gnss_latency_s));
  RecordProperty("ate_h_rms_m", std::to_string(m.ate_h_rms_m));
  RecordProperty("max_h_error_m", std::to_string(m.max_h_error_m));
  std::printf("latency %s: %.3f s; horizontal RMS %.2f m, worst %.2f m\n", run.config.latency_source.c_str(),
              run.config.options.gnss_latency_s, m.ate_h_rms_m, m.max_h_error_m);
  // The clean spans still give the u-blox position latency (0.09 s on the undamaged drive, see
  // docs/sensors.md), and with it the filter holds the reference as with the latency given.
  EXPECT_EQ(run.config.latency_source, "sensors (calibrate_sensors)");
  EXPECT_NEAR(run.config.options.gnss_latency_s, 0.09, 0.03);
  EXPECT_LT(m.ate_h_rms_m, 0.6);
  EXPECT_LT(m.max_h_error_m, 1.2);
}

TEST(LatencyAuto, FallsBackToANamedPriorWhenTheSensorsCannotTellIt) {
  const test::ScratchDir dir;
  for (const char* name : {"imu.csv", "can_speed.csv"}) {
    std::ifstream in(test::data_path(kCsv + name), std::ios::binary);
    std::ofstream(dir.file(name), std::ios::binary) << in.rdbuf();
  }
  // A receiver whose Doppler speed is stuck at one value: nothing to correlate with the odometer.
  const std::vector<std::string> lines = read_lines(test::data_path(kCsv + "gnss_ublox_fix.csv"));
  std::string fixes = lines.at(0) + "\n";
  for (std::size_t i = 1; i < lines.size(); ++i) {
    std::vector<std::string> f;
    std::stringstream row(lines[i]);
    for (std::string cell; std::getline(row, cell, ',');) f.push_back(cell);
    f.at(3) = "10.0";  // speed_mps
    std::string joined;
    for (std::size_t k = 0; k < f.size(); ++k) joined += (k ? "," : "") + f[k];
    fixes += joined + "\n";
  }
  dir.write("gnss_ublox_fix.csv", fixes);

  pipeline::TrajectoryJob job;
  job.config = dir.write("stuck.yaml", config_for(dir));
  job.out = dir.file("traj.csv");
  const pipeline::TrajectoryRun run = pipeline::run_trajectory(job);  // a warning, never an error
  EXPECT_EQ(run.config.latency_source, "prior (auto failed)");
  EXPECT_EQ(run.config.options.gnss_latency_s, 0.0);
  ASSERT_FALSE(run.config.warnings.empty());
  EXPECT_NE(run.config.warnings.front().find("gnss_doppler_speed"), std::string::npos) << run.config.warnings.front();
  EXPECT_NE(pipeline::summary_text(job, run).find("warning: gnss.latency_s auto"), std::string::npos);
}
