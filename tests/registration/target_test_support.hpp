#pragma once
// Helpers shared by the target tests (test_target_detection, test_target_end_to_end): the
// line-of-sight check used to place simulated targets in a real scan, the TLS-density insertion
// they use, and the detection nearest a true centre.

#include "core/constants.hpp"
#include "io/point_cloud.hpp"
#include "pipeline/simulation/simulate_scanner.hpp"
#include "pipeline/simulation/simulate_targets.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace georeg::test {

/// Nearest range of a real point within `cone` of direction `dir` (infinity if none).
inline double clear_range(const io::PointCloud& cloud, const Eigen::Vector3d& dir, double cone) {
  double best = std::numeric_limits<double>::infinity();
  const double c = std::cos(cone);
  for (const Eigen::Vector3d& p : cloud.points) {
    const double r = p.norm();
    if (r > 1e-6 && p.dot(dir) > c * r) best = std::min(best, r);
  }
  return best;
}

/// Targets into a real HDL-32E scan by a TLS pattern of 0.03 deg (~16 mm at 30 m), 2 mm range noise;
/// the HDL-32E's sparser rings still hide what lies behind them within 0.7 deg.
inline simulation::TargetInsertionOptions tls_target_insertion(std::uint64_t seed) {
  simulation::TlsOptions tls;
  tls.horizontal_step_rad = tls.vertical_step_rad = 0.03 * kRadPerDeg;
  tls.elevation_min_rad = -20.0 * kRadPerDeg;
  tls.elevation_max_rad = 25.0 * kRadPerDeg;
  simulation::TargetInsertionOptions o;
  o.pattern = tls.pattern();
  o.range_noise_sigma_m = 0.002;
  o.occluder_footprint_rad = 0.7 * kRadPerDeg;
  o.intensity.scale = 255.0;  // the scan's intensity units
  o.seed = seed;
  return o;
}

/// Index of the detection nearest `truth` within `gate`, or -1.
template <typename Detection>
int nearest_detection(const std::vector<Detection>& found, const Eigen::Vector3d& truth, double gate) {
  int best = -1;
  double best_d = gate;
  for (std::size_t j = 0; j < found.size(); ++j) {
    const double d = (found[j].centre - truth).norm();
    if (d < best_d) best_d = d, best = static_cast<int>(j);
  }
  return best;
}

}  // namespace georeg::test
