#include "registration/odometry/lidar_odometry.hpp"

#include "core/options.hpp"
#include "registration/preprocess/preprocess.hpp"
#include "core/se3.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace georeg::registration {

RegistrationOptions OdometryOptions::default_registration() {
  RegistrationOptions r;
  r.method = Method::GICP;
  r.voxel_size = 0.25;
  // The prediction is within a few centimetres after the first scans, so the coarse-to-fine
  // machinery is needed only as a safety net: two levels and no gate schedule (KISS-ICP keeps its
  // gate fixed at the adaptive threshold).
  r.pyramid_levels = 2;
  r.initial_gate_factor = 1.0;
  return r;
}

void OdometryOptions::validate() const {
  validate_as("registration", registration);
  if (!(min_range >= 0.0) || !std::isfinite(min_range)) throw std::invalid_argument("min_range must be >= 0 [m]");
  if (!(max_range > min_range) || !std::isfinite(max_range)) throw std::invalid_argument("max_range must be finite and > min_range [m]");
  if (!(min_correspondence_distance > 0.0) || !std::isfinite(min_correspondence_distance)) {
    throw std::invalid_argument("min_correspondence_distance must be > 0 [m]");
  }
  LocalMapOptions m = map;
  m.max_range = max_range;
  validate_as("map", m);
  AdaptiveThresholdOptions t = threshold;
  t.max_range = max_range;
  validate_as("threshold", t);
  validate_as("deskew_options", deskew_options);
}

namespace {
OdometryOptions validated(OdometryOptions o) {
  validate_as("OdometryOptions", o);
  o.map.max_range = o.max_range;
  o.threshold.max_range = o.max_range;
  return o;
}
}  // namespace

LidarOdometry::LidarOdometry(const OdometryOptions& options)
    : options_(validated(options)), map_(options_.map), threshold_(options_.threshold) {}

Matrix6d covariance_of_transform(const RegistrationResult& result) {
  // register_clouds solves for T_local = S^-1 T S with S = translation(origin); a right
  // perturbation T_local exp(d) is T exp(Ad(S) d), so Cov_T = Ad(S) Cov_local Ad(S)^T.
  Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
  S.translation() = result.origin;
  const Matrix6d A = se3_adjoint(S);
  return A * result.covariance * A.transpose();
}

const OdometryFrame& LidarOdometry::add_scan(const io::PointCloud& scan) {
  const auto t0 = std::chrono::steady_clock::now();
  OdometryFrame f;
  f.index = frames_.size();

  // 1. Constant-velocity model (KISS-ICP sec. III-A): the last motion repeats.
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
  if (frames_.size() >= 2) {
    const auto& a = frames_[frames_.size() - 2].T_world_sensor;
    const auto& b = frames_.back().T_world_sensor;
    motion = a.inverse() * b;
  }
  const Eigen::Isometry3d T_prev = frames_.empty() ? Eigen::Isometry3d::Identity() : frames_.back().T_world_sensor;
  f.T_world_predicted = T_prev * motion;

  // 2.-3. De-skew with that motion over one sweep, then crop around the sensor (sec. III-A/B).
  io::PointCloud work = scan;
  work.remove_non_finite();
  if (options_.deskew && frames_.size() >= 2) work = deskew(work, motion, options_.deskew_options);
  last_scan_ = range_crop(work, options_.min_range, options_.max_range);
  f.scan_points = last_scan_.size();
  if (last_scan_.empty()) {
    throw std::invalid_argument("scan " + std::to_string(f.index) + " has no finite point between " +
                                std::to_string(options_.min_range) + " and " + std::to_string(options_.max_range) +
                                " m from the sensor");
  }

  // 4. Scan-to-map registration from the prediction, gate = adaptive threshold (sec. III-C/D).
  f.T_world_sensor = f.T_world_predicted;
  if (!frames_.empty()) {
    RegistrationOptions ro = options_.registration;
    f.gate_m = std::max(threshold_.threshold(), options_.min_correspondence_distance);
    ro.max_correspondence_distance = f.gate_m;
    f.registration = register_clouds(last_scan_, map_.cloud(), f.T_world_predicted, ro);
    const Termination term = f.registration.termination;
    f.registered = term == Termination::Converged || term == Termination::MaxIterations || term == Termination::Degenerate;
    if (f.registered) {
      f.T_world_sensor = f.registration.T_target_source;
      f.covariance = covariance_of_transform(f.registration);
    }
    // 5. The model deviation feeds the threshold of the next scans (sec. III-C).
    threshold_.update(f.T_world_predicted.inverse() * f.T_world_sensor, T_prev.inverse() * f.T_world_sensor);
  }
  f.threshold_sigma_m = threshold_.sigma();

  // 6. Map update with the registered scan at the registration's resolution (sec. III-E).
  const io::PointCloud down = voxel_downsample(last_scan_, options_.registration.voxel_size > 0.0
                                                                ? options_.registration.voxel_size
                                                                : 0.5 * options_.map.voxel);
  std::vector<Eigen::Vector3d> world;
  world.reserve(down.size());
  for (const auto& p : down.points) world.push_back(f.T_world_sensor * p);
  map_.update(world, f.T_world_sensor.translation());
  f.map_points = map_.size();

  f.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  frames_.push_back(std::move(f));
  return frames_.back();
}

}  // namespace georeg::registration
