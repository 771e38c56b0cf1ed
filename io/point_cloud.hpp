#pragma once
// The point-cloud type every georeg module shares.
//
// Coordinates are double precision metres, in whatever frame the producer states (a scanner frame,
// or a projected world CRS where values reach 10^6 m: double keeps 1e-9 m there). Attributes are
// optional: each attribute vector is either empty (absent) or holds exactly one entry per point.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace georeg::io {

struct PointCloud {
  std::vector<Eigen::Vector3d> points;          ///< x, y, z [m]
  std::vector<float> intensity;                 ///< sensor intensity, units as recorded
  std::vector<double> time;                     ///< per-point time [s], time scale stated by the source
  std::vector<std::uint16_t> ring;              ///< laser / beam index
  std::vector<std::array<std::uint8_t, 3>> rgb; ///< colour, 0..255 per channel
  std::vector<Eigen::Vector3d> normals;         ///< unit surface normals
  /// The scanner's pose in the cloud's frame, when the file states one (a PCD VIEWPOINT other than
  /// the default identity, an E57 scan pose): where the normals face and the rays came from.
  std::optional<Eigen::Isometry3d> sensor_pose;
  /// What the reader accepted but found suspect, one line each naming the file and the field (a
  /// negative LAS scale, a frame of NaN points, bytes after the last PLY element); empty when clean.
  std::vector<std::string> warnings;

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool has_intensity() const { return !intensity.empty(); }
  bool has_time() const { return !time.empty(); }
  bool has_ring() const { return !ring.empty(); }
  bool has_rgb() const { return !rgb.empty(); }
  bool has_normals() const { return !normals.empty(); }

  /// Throws std::invalid_argument naming `what` if an attribute is neither absent nor of size().
  void check_consistent(const std::string& what) const;

  /// A cloud of the points at `indices` (in that order), attributes carried along.
  PointCloud select(const std::vector<std::size_t>& indices) const;

  /// The cloud moved by the rigid transform T_to_from (points mapped, normals rotated, the sensor
  /// pose moved, the other attributes carried along unchanged).
  PointCloud transformed(const Eigen::Isometry3d& T_to_from) const;

  /// Removes points with a non-finite coordinate; returns how many were removed.
  std::size_t remove_non_finite();
};

}  // namespace georeg::io
