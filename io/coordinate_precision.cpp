#include "io/coordinate_precision.hpp"

#include "io/error.hpp"

#include <cmath>
#include <sstream>

namespace georeg::io {

namespace {
// Index of the first point a float32 round trip moves by more than the tolerance, or size().
std::size_t first_lossy_point(const PointCloud& cloud) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const double v = cloud.points[i][k];
      if (!std::isfinite(v)) continue;  // NaN and inf survive float32 as themselves
      if (!(std::abs(static_cast<double>(static_cast<float>(v)) - v) <= kFloat32Tolerance)) return i;
    }
  }
  return cloud.size();
}
}  // namespace

bool use_float32_coordinates(const PointCloud& cloud, CoordinatePrecision precision, const std::string& path) {
  if (precision == CoordinatePrecision::Float64) return false;
  const std::size_t bad = first_lossy_point(cloud);
  if (bad == cloud.size()) return true;
  if (precision == CoordinatePrecision::Auto) return false;
  std::ostringstream msg;
  msg.precision(17);
  const Eigen::Vector3d& p = cloud.points[bad];
  msg << "float32 coordinates requested, but (" << p.x() << ", " << p.y() << ", " << p.z()
      << ") would move by more than 0.1 mm in float32; write float64 (or Auto) or subtract an offset";
  throw InputError(path, "point " + std::to_string(bad), msg.str());
}

}  // namespace georeg::io
