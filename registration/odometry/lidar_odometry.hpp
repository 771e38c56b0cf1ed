#pragma once
// LiDAR odometry by scan-to-local-map registration, after KISS-ICP (Vizzo et al. 2023, RA-L,
// "KISS-ICP: In Defense of Point-to-Point ICP"), with georeg's own registration (register_clouds:
// GICP by default) in place of KISS-ICP's point-to-point ICP. Per scan:
//  1. constant-velocity prediction T_pred = T_{k-1} * (T_{k-2}^-1 * T_{k-1})      (sec. III-A)
//  2. de-skewing of the sweep with that motion (registration/odometry/deskew.hpp)          (sec. III-A)
//  3. range crop [min_range, max_range] around the sensor                        (sec. III-B)
//  4. registration to the local map from T_pred, correspondence gate = the adaptive threshold
//     (registration/odometry/adaptive_threshold.hpp), floored at min_correspondence_distance (sec. III-C/D)
//  5. threshold update from the model deviation T_pred^-1 * T_k                   (sec. III-C)
//  6. map update with the registered, downsampled scan and crop around the sensor
//     (registration/odometry/local_map.hpp)                                               (sec. III-E)
// The first scan defines the world frame (T_world_sensor_0 = identity).
//
// Output per scan: T_world_sensor and the registration's result with its covariance turned into
// the covariance of a right perturbation of T_world_sensor (tangent [rotation, translation]), the
// input a pose graph needs (registration/global/pose_graph.hpp). The library does not print; a run is
// deterministic for given options and thread count (register_clouds is).

#include "io/point_cloud.hpp"
#include "registration/odometry/adaptive_threshold.hpp"
#include "registration/odometry/deskew.hpp"
#include "registration/odometry/local_map.hpp"
#include "registration/fine/registration.hpp"

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace georeg::registration {

struct OdometryOptions {
  /// Method, voxel size, pyramid and iteration limits of each scan-to-map registration; its
  /// max_correspondence_distance is replaced per scan by the adaptive gate.
  RegistrationOptions registration = default_registration();
  double min_range = 2.0;    ///< [m] points closer to the sensor are dropped (vehicle, operator)
  double max_range = 100.0;  ///< [m] farther points are dropped; also r_max of the threshold
  /// [m] lower bound of the gate: GICP matches voxel centroids whose spacing is about voxel_size,
  /// so a gate below ~2 voxels would reject true correspondences once the motion model is good.
  double min_correspondence_distance = 0.5;
  LocalMapOptions map;                  ///< max_range is taken from max_range above
  AdaptiveThresholdOptions threshold;   ///< max_range is taken from max_range above
  bool deskew = false;                  ///< constant-velocity de-skewing of each sweep
  DeskewOptions deskew_options;

  static RegistrationOptions default_registration();
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

struct OdometryFrame {
  std::size_t index = 0;
  Eigen::Isometry3d T_world_sensor = Eigen::Isometry3d::Identity();  ///< sensor at s_ref of the sweep
  Eigen::Isometry3d T_world_predicted = Eigen::Isometry3d::Identity();  ///< constant-velocity prediction
  /// Covariance of a right perturbation of T_world_sensor, [rotation, translation]; zero for the
  /// first scan (it defines the frame) and when the registration was degenerate.
  Matrix6d covariance = Matrix6d::Zero();
  RegistrationResult registration;  ///< of this scan against the map (default for the first scan)
  bool registered = false;          ///< false: first scan, or registration failed and T = T_pred
  double gate_m = 0.0;              ///< correspondence gate used [m]
  double threshold_sigma_m = 0.0;   ///< adaptive sigma after this scan [m]
  std::size_t scan_points = 0;      ///< after the range crop
  std::size_t map_points = 0;       ///< in the local map after its update
  double time_ms = 0.0;             ///< wall time of add_scan
};

class LidarOdometry {
 public:
  /// Throws std::invalid_argument naming the bad field of `options`.
  explicit LidarOdometry(const OdometryOptions& options = {});

  /// Registers the next scan (sensor frame) and updates the map. Throws std::invalid_argument if
  /// the scan has no finite point within the range crop; a failed registration is a result
  /// (registered = false, pose from the prediction).
  const OdometryFrame& add_scan(const io::PointCloud& scan);

  const std::vector<OdometryFrame>& frames() const { return frames_; }
  const LocalMap& map() const { return map_; }
  const OdometryOptions& options() const { return options_; }
  /// The last scan as registered: range-cropped and (if enabled) de-skewed, sensor frame.
  const io::PointCloud& last_scan() const { return last_scan_; }

 private:
  OdometryOptions options_;
  LocalMap map_;
  AdaptiveThreshold threshold_;
  std::vector<OdometryFrame> frames_;
  io::PointCloud last_scan_;
};

/// The covariance of a right perturbation of T_target_source from a RegistrationResult, whose
/// covariance refers to its local frame centred on result.origin (registration_result.hpp).
Matrix6d covariance_of_transform(const RegistrationResult& result);

}  // namespace georeg::registration
