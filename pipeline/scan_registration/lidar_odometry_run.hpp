#pragma once
// `georeg odometry` as one call: LiDAR odometry over the scans of a folder in file-name order
// (registration/odometry/lidar_odometry.hpp), optionally fused with a GNSS/INS trajectory as pose
// priors (registration/odometry/odometry_fusion.hpp), written as TUM (T_world_sensor per scan at
// the scan's time). The sensor frame is taken as the prior's body frame (T_body_sensor =
// identity): a calibrated lever arm and boresight belong to georeferencing.

#include "registration/odometry/lidar_odometry.hpp"
#include "trajectory/poses/pose_trajectory.hpp"

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace georeg::pipeline {

struct LidarOdometryJob {
  std::string scans;  ///< folder of scans
  std::string out;    ///< TUM trajectory to write
  std::string prior;  ///< optional trajectory (csv, tum, kitti) fused as pose priors
  std::string times;  ///< optional: one scan time [s] per line (KITTI times.txt); else start + k / rate
  double rate_hz = 10.0;
  double start_s = 0.0;
  double prior_sigma_m = 0.05;   ///< prior position sigma when the trajectory has none [m]
  double prior_sigma_deg = 0.5;  ///< prior attitude sigma when the trajectory has none [deg]
  registration::OdometryOptions odometry;

  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

struct LidarOdometryRun {
  std::vector<registration::OdometryFrame> frames;
  trajectory::PoseTrajectory trajectory;  ///< what was written
  std::string fusion;                     ///< "none", or the priors used and the adjustment's cost
};

/// Called after each scan: its index (from 0), the number of scans and the frame's result.
using OdometryProgress = std::function<void(std::size_t, std::size_t, const registration::OdometryFrame&)>;

/// Runs the job; throws io::InputError naming the file for bad scans, times or prior.
LidarOdometryRun run_lidar_odometry(const LidarOdometryJob& job, const OdometryProgress& progress = {});

/// The summary `georeg odometry` prints: scans, time per scan, fitness, failures, end, fusion.
std::string summary_text(const LidarOdometryJob& job, const LidarOdometryRun& run);

}  // namespace georeg::pipeline
