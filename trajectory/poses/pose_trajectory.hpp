#pragma once
// A trajectory as poses T_world_body(t): what the filters output, what georeferencing and
// evaluation read, and what TUM / KITTI / georeg CSV files hold. Plain data; files are read and
// written by trajectory/poses/pose_trajectory_io.hpp, compared by trajectory/poses/evaluate.hpp.

#include "trajectory/geodesy/geodesy.hpp"
#include "trajectory/time/time_series.hpp"

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace georeg::trajectory {

/// What `world` means for a trajectory (docs/design.md: a projected CRS or a stated local ENU).
struct WorldFrame {
  enum class Kind {
    Unspecified,  ///< e.g. a TUM/KITTI file: Cartesian, origin and orientation unknown
    LocalEnu,     ///< east-north-up tangent frame at `origin`
    Utm,          ///< UTM/UPS grid (E, N, ellipsoidal h) in `zone`; body axes on grid north
    Ecef,         ///< WGS 84 ECEF
  };
  Kind kind = Kind::Unspecified;
  Geodetic origin;  ///< LocalEnu only
  UtmZone zone;     ///< Utm only
};

struct PoseTrajectory {
  std::string name;                          ///< used in messages ("estimate", file name)
  TimeScale time_scale = TimeScale::Relative;
  WorldFrame world;
  std::vector<double> t_s;                   ///< strictly increasing [s]
  std::vector<Eigen::Isometry3d> T_world_body;
  /// False for a positions-only trajectory (e.g. GNSS fixes): the rotations are identity
  /// placeholders and evaluation skips attitude errors.
  bool has_attitude = true;
  /// Optional 1-sigma of position [m] in world axes, one per pose or empty.
  std::vector<Eigen::Vector3d> sigma_position_m;
  /// Optional 1-sigma of roll, pitch, heading [rad], one per pose or empty.
  std::vector<Eigen::Vector3d> sigma_attitude_rad;

  std::size_t size() const { return t_s.size(); }
  bool empty() const { return t_s.empty(); }
};

}  // namespace georeg::trajectory
