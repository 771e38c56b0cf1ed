#pragma once
// The fixture of the georef and convert command-line tests (test_cli_georef, test_cli_convert): a
// drive trajectory, a calibration and three PCD frames written as inputs beside the Cli work dir.

#include "cli_fixture.hpp"
#include "io/point_cloud.hpp"
#include "io/point_cloud_io.hpp"
#include "support/scratch_dir.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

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
    std::filesystem::create_directories(in_.path() / "scans");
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
