#pragma once
// Laser scanners ray-cast against a simulated scene (pipeline/simulation/scene.hpp), with exact truth:
//  - a rotating multi-beam LiDAR (Velodyne HDL-32E / HDL-64E-like presets) on a moving platform:
//    every column of beams fires at its own time t and is cast from the pose T_world_scanner(t),
//    so motion distortion is what a real sensor records and de-skewing has something to undo;
//  - a static terrestrial laser scanner (TLS) sweeping a panoramic azimuth x elevation grid.
//
// Scanner frame: x forward (azimuth 0, elevation 0), y left, z up (the rotation axis). A ray of
// azimuth a and elevation e has direction (cos e cos a, cos e sin a, sin e). Range noise is added
// along the ray: measured point = (true range + n) * direction, n ~ N(0, sigma^2).
//
// Output points are in the scanner frame at each point's own time (what a driver writes), with
// intensity, time and (LiDAR) ring; the truth beside them holds the exact world point and the
// primitive it lies on. Returns are in firing order: LiDAR column by column (beams in ring order
// within a column), TLS column by column (elevation ascending within a column).
//
// Determinism: rays are cast in parallel (`threads`), then noise is drawn in one serial pass in
// firing order from simulation_engine(seed, stream): results are bit-identical for any
// thread count.

#include "io/point_cloud.hpp"
#include "pipeline/simulation/scene.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace georeg::simulation {

/// Pose of the scanner in the world at time t [s]: p_world = T_world_scanner(t) * p_scanner.
/// Called once per firing column, serially (need not be thread-safe).
using ScannerPoseAt = std::function<Eigen::Isometry3d(double t_s)>;

/// Returned intensity I = scale * rho * cos(incidence) / (1 + (range / range_falloff_m)^2), times
/// (1 + noise), n ~ N(0, noise_sigma^2), floored at 0. rho: reflectance at the hit (Lambertian).
struct IntensityModel {
  double scale = 1.0;            ///< intensity of a rho = 1 surface seen head-on at short range, > 0
  double range_falloff_m = 0.0;  ///< range of half intensity [m], >= 0; 0 = no range falloff
  double noise_sigma = 0.0;      ///< relative intensity noise (std dev of the factor), >= 0
  /// Noise-free intensity.
  double evaluate(double reflectance, double cos_incidence, double range_m) const;
  /// Throws std::invalid_argument naming `owner`.intensity.<field>.
  void validate(const std::string& owner) const;
};

/// The angular sampling grid of a scanner: rows of fixed elevation (ring = row index), columns every
/// azimuth_step_rad from azimuth_offset_rad. Used to cast a real scanner's rays at simulated targets
/// (simulate_targets.hpp).
struct ScanPattern {
  std::vector<double> elevations_rad;  ///< one per row / beam [rad], in (-pi/2, pi/2]
  double azimuth_step_rad = 0.0;       ///< > 0
  double azimuth_offset_rad = 0.0;     ///< azimuth of column 0 [rad]
  void validate(const std::string& owner) const;
};

/// Ground truth of one simulated target (sphere centre, or checkerboard centre = its corner point).
struct TargetTruth {
  int id = -1;
  SurfaceClass surface = SurfaceClass::SphereTarget;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< world frame [m] (cloud frame for insert_targets)
  double radius_m = 0.0;   ///< sphere radius, or half side of the board
  std::size_t points = 0;  ///< returns on the target
};

struct ScanTruth {
  std::vector<Eigen::Vector3d> point_world;  ///< exact surface point of each return [m]
  std::vector<int> primitive;                ///< Scene::primitives() index of each return
  std::vector<double> range_m;               ///< exact range of each return [m]
};

struct SimulatedScan {
  io::PointCloud cloud;  ///< scanner frame at each point's own time: points, intensity, time, ring (LiDAR)
  ScanTruth truth;       ///< one entry per cloud point
  std::vector<TargetTruth> targets;  ///< every target in the scene, with its return count
  std::size_t rays = 0;  ///< rays cast (returns + misses + dropouts)
};

/// Rotating multi-beam LiDAR. Defaults: Velodyne HDL-32E (Velodyne HDL-32E user manual, rev. H:
/// 32 lasers from -30.67 to +10.67 deg, 10 Hz, ~0.16 deg azimuth at 10 Hz, < 2 cm accuracy, 100 m).
/// All beams of a column fire at the column time (the ~1 us stagger between lasers is ignored).
struct LidarOptions {
  std::vector<double> beam_elevations_rad = hdl32e_elevations();  ///< ring i = beam i [rad]
  double rotation_rate_hz = 10.0;        ///< sweeps per second, > 0
  double azimuth_resolution_rad = 0.16 * 3.14159265358979323846 / 180.0;  ///< column step, > 0
  double azimuth_start_rad = 0.0;        ///< azimuth of the first column of a sweep [rad]
  bool clockwise = true;                 ///< seen from above, as Velodyne sensors spin
  double range_noise_sigma_m = 0.02;     ///< [m], >= 0
  double min_range_m = 1.0;              ///< returns closer are dropped [m], >= 0
  double max_range_m = 100.0;            ///< [m], > min_range_m
  double dropout_probability = 0.0;      ///< chance a return is lost, in [0, 1)
  IntensityModel intensity{255.0, 0.0, 0.0};  ///< 8-bit scale, no range falloff (sensor-calibrated)
  std::uint64_t seed = 1;
  int threads = 1;  ///< >= 1

  /// HDL-32E: 32 beams, -30.67 + 1.33 i deg (i = 0..31), ascending.
  static std::vector<double> hdl32e_elevations();
  /// HDL-64E (S2-like, approximate): upper block +2.0 .. -8.33 deg, lower block -8.83 .. -24.9 deg
  /// (32 beams each, evenly spaced), ascending.
  static std::vector<double> hdl64e_elevations();
  static LidarOptions hdl32e();
  static LidarOptions hdl64e();  ///< 64 beams, 0.1728 deg at 10 Hz, 120 m

  double sweep_duration_s() const { return 1.0 / rotation_rate_hz; }
  /// Columns per sweep: round(2 pi / azimuth_resolution_rad).
  std::size_t columns() const;
  /// The beams x columns grid (for target insertion into scans by this sensor).
  ScanPattern pattern() const;
  /// Throws std::invalid_argument "LidarOptions.<field> = <value>: expected ...".
  void validate() const;
};

/// One sweep (one full rotation) from t_start_s. Column c fires at t_start_s + c / (columns * rate),
/// from pose T_world_scanner(that time). `sweep_index` selects the noise stream, so consecutive
/// sweeps of a drive draw independent noise. The scene must be built.
SimulatedScan simulate_lidar_sweep(const Scene& scene, const LidarOptions& options,
                                   const ScannerPoseAt& T_world_scanner, double t_start_s,
                                   std::uint64_t sweep_index = 0);

/// Static terrestrial laser scanner: columns every horizontal_step_rad over azimuth_span_rad, each
/// column rows every vertical_step_rad from elevation_min_rad to elevation_max_rad. Defaults: a
/// coarse panoramic scan (0.1 deg, 2 mm range noise: a phase/pulse TLS at short range).
struct TlsOptions {
  double horizontal_step_rad = 0.1 * 3.14159265358979323846 / 180.0;  ///< > 0
  double vertical_step_rad = 0.1 * 3.14159265358979323846 / 180.0;    ///< > 0
  double azimuth_start_rad = 0.0;                                      ///< first column [rad]
  double azimuth_span_rad = 2.0 * 3.14159265358979323846;              ///< (0, 2 pi]
  double elevation_min_rad = -60.0 * 3.14159265358979323846 / 180.0;  ///< >= -pi/2
  double elevation_max_rad = 90.0 * 3.14159265358979323846 / 180.0;   ///< <= pi/2, > elevation_min
  double range_noise_sigma_m = 0.002;   ///< [m], >= 0
  double min_range_m = 0.5;             ///< [m], >= 0
  double max_range_m = 150.0;           ///< [m], > min_range_m
  double scan_duration_s = 0.0;         ///< column c at t_start + c * duration / columns; >= 0
  IntensityModel intensity{1.0, 100.0, 0.0};  ///< [0, 1] scale, halves at 100 m
  std::uint64_t seed = 1;
  int threads = 1;  ///< >= 1

  std::size_t columns() const;  ///< floor(span / step + 1e-9), at least 1
  std::size_t rows() const;     ///< floor((max - min) / step + 1e-9) + 1
  ScanPattern pattern() const;
  void validate() const;
};

/// One static scan from pose T_world_scanner. The scene must be built.
SimulatedScan simulate_tls_scan(const Scene& scene, const TlsOptions& options,
                                const Eigen::Isometry3d& T_world_scanner, double t_start_s = 0.0);

/// Unit ray direction in the scanner frame for azimuth a, elevation e (see the header comment).
Eigen::Vector3d scanner_direction(double azimuth_rad, double elevation_rad);

/// Every target primitive of `scene` with the number of entries of `primitive` that lie on it.
std::vector<TargetTruth> target_truth(const Scene& scene, const std::vector<int>& primitive);

namespace detail {
/// The simulator options' check: unless `ok`, throws std::invalid_argument
/// "<field> = <value>: expected <expected>" (the message format of pipeline/simulation/simulate_path.hpp).
void require_option(bool ok, const std::string& field, double value, const std::string& expected);
}  // namespace detail

}  // namespace georeg::simulation
