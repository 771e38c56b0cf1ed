#pragma once
// Survey targets for simulation: spheres and planar black-and-white checkerboards, added to a
// simulated scene, or simulated into a REAL scan:
// the scanner's own ray pattern is cast at the targets, the real points the targets occlude are
// removed and the target returns (range noise, intensity from the pattern) are appended. Target
// campaigns of later issues build on insert_targets.
//
// Insertion model (scan assumed static: one scanner pose for all points, as for a TLS scan or a
// de-skewed LiDAR frame):
//  - a real point is removed when the ray from the scanner origin through it hits a target before
//    reaching it (the target stands in front of it);
//  - each ray of the pattern that hits a target is added as a return, unless a kept real point
//    closer than the target lies in that ray's pixel (|d azimuth| <= step / 2, |d elevation| <= half
//    the row gap, or within occluder_footprint_rad): that real surface is what the scanner saw there;
//  - rays are enumerated only inside each target's bounding cone, so cost is per target, not per scan.

#include "io/point_cloud.hpp"
#include "pipeline/simulation/scene.hpp"
#include "pipeline/simulation/simulate_scanner.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace georeg::simulation {

struct SphereTarget {
  int id = 0;  ///< >= 0
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< [m]
  double radius_m = 0.0725;   ///< [m], > 0 (a common 145 mm TLS sphere)
  double reflectance = 0.85;  ///< matte white, in [0, 1]
  void validate() const;
};

/// A square board of squares x squares black and white squares (square (0, 0) black), facing
/// `normal`; its u axis is horizontal (up_hint x normal), v = normal x u. With an even count, four
/// squares meet at the centre, the point a target detector measures.
struct CheckerboardTarget {
  int id = 0;  ///< >= 0
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();    ///< [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();   ///< unit, towards the scanner side
  Eigen::Vector3d up_hint = Eigen::Vector3d::UnitZ();  ///< not parallel to normal
  double side_m = 0.3;   ///< board side [m], > 0
  int squares = 2;       ///< per side, >= 1
  double black_reflectance = 0.05;  ///< in [0, 1]
  double white_reflectance = 0.9;   ///< in [0, 1]
  void validate() const;
  /// The board as a scene primitive (Rectangle with its CheckerPattern).
  Primitive primitive() const;
};

/// Adds the target to the scene (surface class SphereTarget / CheckerboardTarget, target_id = id)
/// and returns its primitive index. Call Scene::build() after the last add.
int add_target(Scene& scene, const SphereTarget& target);
int add_target(Scene& scene, const CheckerboardTarget& target);

struct TargetInsertionOptions {
  ScanPattern pattern = LidarOptions::hdl32e().pattern();  ///< the rays of the scanner that made the scan
  Eigen::Isometry3d T_cloud_scanner = Eigen::Isometry3d::Identity();  ///< scanner origin and axes in the cloud frame
  double range_noise_sigma_m = 0.002;  ///< [m], >= 0 (a scanner-like 2 mm)
  double min_range_m = 0.0;            ///< target returns closer are not added [m], >= 0
  double max_range_m = 200.0;          ///< ... nor farther [m], > min_range_m
  IntensityModel intensity{1.0, 0.0, 0.0};  ///< match the scan's intensity units with `scale`
  /// Angular radius within which a kept real point closer than a target blocks a pattern ray [rad],
  /// >= 0. 0 = the pattern ray's own pixel (right when the pattern is the real scanner's); set it
  /// to the real scan's spacing when the pattern is denser than the scan, so real surfaces still
  /// hide the targets behind them.
  double occluder_footprint_rad = 0.0;
  double time_s = 0.0;  ///< time of added points when the scan has times and no real point is near
  std::uint64_t seed = 1;
  void validate() const;
};

struct TargetInsertionResult {
  /// The scan: kept real points first (original order), then the target returns. Attributes the
  /// input has are filled for added points: intensity (model), time (nearest real point in angle,
  /// else time_s), ring (pattern row), rgb (grey from intensity / scale), normals (true normal).
  io::PointCloud cloud;
  std::size_t first_target_point = 0;    ///< cloud index of the first added point
  std::vector<std::size_t> removed;      ///< input indices of the occluded real points
  ScanTruth truth;                       ///< for the added points only, in the CLOUD frame
  std::vector<int> target_id;            ///< target id of each added point
  std::vector<TargetTruth> targets;      ///< one per target, centre in the cloud frame, with counts
};

/// Simulates the targets (positions in the cloud frame) into `scan`. Throws std::invalid_argument
/// for bad options or targets, or a scanner origin inside a target's bounding sphere.
TargetInsertionResult insert_targets(const io::PointCloud& scan, const std::vector<SphereTarget>& spheres,
                                     const std::vector<CheckerboardTarget>& checkerboards,
                                     const TargetInsertionOptions& options);

}  // namespace georeg::simulation
