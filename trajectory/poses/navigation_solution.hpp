#pragma once
// A navigation solution as a filter reports it: per epoch position, attitude as roll / pitch /
// heading, velocity and 1-sigma standard deviations (the rows of the georeg trajectory CSV,
// trajectory/poses/pose_trajectory_io.hpp), and its conversion to and from PoseTrajectory.
//
// Attitude convention (stated once, used by every reader, writer and evaluation in georeg):
//   body  = x forward, y left, z up (FLU, docs/design.md);
//   level = the local-level east-north-up frame AT THE EPOCH'S POSITION (true north, up along the
//           ellipsoid normal);
//   roll, pitch, heading are the usual aerospace Z-Y-X (yaw-pitch-roll) Euler angles:
//     heading: clockwise from TRUE north, seen from above, [0, 2 pi),
//     pitch:   nose up positive, [-pi/2, pi/2],
//     roll:    right side down positive, (-pi, pi],
//   which for the FLU body in ENU gives
//     R_level_body = Rz(pi/2 - heading) * Ry(-pitch) * Rx(roll)
//   (Rz, Ry, Rx the right-handed elementary rotations about the level z, y, x axes). This is the
//   textbook NED/FRD matrix Rz(heading) Ry(pitch) Rx(roll) with both frames relabelled:
//     R_enu_flu = P * R_ned_frd * D,  P = [[0,1,0],[1,0,0],[0,0,-1]],  D = diag(1,-1,-1)
//   (tests/trajectory/test_pose_trajectory_io.cpp checks the identity).
//   The body x axis in level ENU is (cos p sin h, cos p cos h, sin p).
//
// From level to world: R_world_body = R_world_level(p) * R_level_body, with
//   LocalEnu (origin o): R_enu(o)_ecef * R_ecef_enu(p): the tangent frame at o, which turns away
//                        from the level frame at p by the meridian convergence (about
//                        dlon * sin(lat): 0.006 deg 1 km east of an origin at 38 deg N);
//   Utm:                 Rz(gamma(p)), gamma the grid convergence (geodesy.hpp): world axes are
//                        grid east / grid north, so grid bearing = heading - gamma;
//   Ecef:                R_ecef_enu(p);
//   Unspecified:         identity (world z taken as up, world y as north).
// Heading in files is therefore always true heading, whatever the world frame.

#include "trajectory/poses/pose_trajectory.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>
#include <string>
#include <vector>

namespace georeg::trajectory {

/// R_level_body from (roll, pitch, heading) [rad], the convention above.
Eigen::Matrix3d R_level_body_from_rph(const Eigen::Vector3d& roll_pitch_heading_rad);
/// Inverse of R_level_body_from_rph: (roll, pitch, heading) [rad], heading in [0, 2 pi). At
/// pitch = +-90 deg (gimbal lock) roll and heading share one angle; roll is then returned as 0.
Eigen::Vector3d rph_from_R_level_body(const Eigen::Matrix3d& R_level_body);

/// Rotation from the local-level ENU frame at world position `p_world` to world axes (above).
/// Throws std::invalid_argument for a UTM position outside its zone's grid range.
Eigen::Matrix3d R_world_level(const WorldFrame& world, const Eigen::Vector3d& p_world);

/// `traj` with every pose expressed in `target` (exact conversions through ECEF; UTM via the
/// geodetic position and the grid convergence at each point). Position sigmas are propagated as
/// diagonal variances through the axis rotation (correlations are not kept); attitude sigmas are
/// level-frame quantities and stay as they are. Unspecified to anything else (or back) cannot be
/// converted and throws std::invalid_argument; Unspecified to Unspecified is the identity. For a
/// UTM target whose hemisphere differs from a point's, the northing is continued across the
/// equator (+-10 000 km).
PoseTrajectory to_world_frame(const PoseTrajectory& traj, const WorldFrame& target);

/// World frame `world` written as in files: "local_enu lat=<deg> lon=<deg> h=<m>", "EPSG:32610",
/// "ecef" or "unspecified" (numbers in full precision).
std::string world_frame_string(const WorldFrame& world);
/// Inverse of world_frame_string; throws std::invalid_argument saying what was expected.
WorldFrame parse_world_frame(const std::string& text);

/// One row of the georeg trajectory CSV. SI units inside; NaN = unknown (an empty CSV field).
struct NavigationEpoch {
  double t_s = 0.0;  ///< time [s] on the solution's time scale
  /// World position [m]: E, N, U of the LocalEnu frame, or UTM easting, northing (false easting /
  /// northing included) and ellipsoidal height.
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  /// roll, pitch, heading [rad] of the body in the local-level frame (convention above); NaN
  /// when the solution has no attitude.
  Eigen::Vector3d rph_rad = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// Velocity [m/s] in world axes (E, N, U; grid axes for UTM).
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d sigma_position_m = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d sigma_velocity_mps = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  /// 1-sigma of roll, pitch, heading [rad].
  Eigen::Vector3d sigma_rph_rad = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
};

struct NavigationSolution {
  std::string name;
  TimeScale time_scale = TimeScale::Relative;
  /// LocalEnu, Utm or Unspecified (a CSV holds E/N/U columns, so never Ecef).
  WorldFrame world;
  std::vector<NavigationEpoch> epochs;  ///< strictly increasing t_s

  std::size_t size() const { return epochs.size(); }
};

/// `solution` in `target` (LocalEnu, Utm or Unspecified-to-Unspecified): positions converted
/// exactly through ECEF, velocities and position / velocity sigmas rotated into the new axes
/// (sigmas as diagonal variances), roll / pitch / true heading unchanged (level-frame quantities).
NavigationSolution to_world_frame(const NavigationSolution& solution, const WorldFrame& target);

/// Poses of the solution: T_world_body = [R_world_level(p) * R_level_body(rph) | p]. When any
/// epoch lacks attitude (a NaN angle) the result is positions-only (has_attitude = false,
/// identity rotations). Sigmas are copied when every epoch has finite ones, else left empty.
/// Velocities are dropped (PoseTrajectory holds none).
PoseTrajectory to_pose_trajectory(const NavigationSolution& solution);

/// The solution of a pose trajectory: rph from R_world_level(p)^T * R_world_body, velocity NaN
/// (unknown), sigmas from the trajectory's optional fields (NaN if absent). An Ecef trajectory is
/// first expressed in the LocalEnu frame at its first position (CSV columns are E/N/U).
NavigationSolution to_navigation_solution(const PoseTrajectory& traj);

}  // namespace georeg::trajectory
