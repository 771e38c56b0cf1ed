#include "registration/odometry/deskew.hpp"

#include "core/constants.hpp"
#include "core/options.hpp"
#include "core/se3.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace georeg::registration {

void DeskewOptions::validate() const {
  if (!(reference_fraction >= 0.0 && reference_fraction <= 1.0)) throw std::invalid_argument("reference_fraction must lie in [0, 1]");
}

std::vector<double> sweep_fractions(const io::PointCloud& cloud, const DeskewOptions& options) {
  validate_as("DeskewOptions", options);
  cloud.check_consistent("deskew input");
  const bool use_time = options.timing == SweepTiming::Time || (options.timing == SweepTiming::Auto && cloud.has_time());
  std::vector<double> s(cloud.size(), 0.5);
  if (use_time) {
    if (!cloud.has_time()) throw std::invalid_argument("deskew: timing 'time' asked for, but the cloud has no per-point time");
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (double t : cloud.time) {
      if (!std::isfinite(t)) continue;
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
    if (!(hi > lo)) throw std::invalid_argument("deskew: per-point times span zero seconds");
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (std::isfinite(cloud.time[i])) s[i] = (cloud.time[i] - lo) / (hi - lo);
    }
    return s;
  }
  // Azimuth a = atan2(y, x) in (-pi, pi]; a clockwise sweep starting behind the sensor meets
  // a = +pi first and a = -pi last (KISS-ICP's KITTI loader uses the same 0.5 * (1 - a / pi)).
  const double sign = options.clockwise ? -1.0 : 1.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Eigen::Vector3d& p = cloud.points[i];
    if (!p.allFinite()) continue;
    s[i] = std::clamp(0.5 * (1.0 + sign * std::atan2(p.y(), p.x()) / kPi), 0.0, 1.0);
  }
  return s;
}

io::PointCloud deskew(const io::PointCloud& cloud, const Eigen::Isometry3d& T_prev_curr, const DeskewOptions& options) {
  const std::vector<double> s = sweep_fractions(cloud, options);
  const Vector6d xi = se3_log(T_prev_curr);
  io::PointCloud out = cloud;
  for (std::size_t i = 0; i < out.size(); ++i) {
    // KISS-ICP sec. III-A: the pose of the sensor at fraction s relative to s_ref.
    const Eigen::Isometry3d T = se3_exp((s[i] - options.reference_fraction) * xi);
    out.points[i] = T * cloud.points[i];
    if (out.has_normals()) out.normals[i] = T.linear() * cloud.normals[i];
  }
  return out;
}

}  // namespace georeg::registration
