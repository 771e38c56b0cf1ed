#pragma once
// The simulated scene with exact truth shared by the registration unit tests (test_preprocess,
// test_fine_registration, test_registration_options).

#include "io/point_cloud.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <random>

namespace georeg::test {

/// A non-degenerate simulated scene: a floor, two walls, a sphere and a box, sampled randomly.
inline io::PointCloud simulated_scene(std::size_t n_per_part, unsigned seed, double noise = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  io::PointCloud c;
  for (std::size_t i = 0; i < n_per_part; ++i) {
    c.points.emplace_back(10 * u(rng) - 5, 10 * u(rng) - 5, 0.0);        // floor
    c.points.emplace_back(-5.0, 10 * u(rng) - 5, 3 * u(rng));            // wall x = -5
    c.points.emplace_back(10 * u(rng) - 5, 5.0, 3 * u(rng));             // wall y = 5
    Eigen::Vector3d s(g(rng), g(rng), g(rng));
    c.points.push_back(Eigen::Vector3d(1.5, -1.0, 1.0) + 0.8 * s.normalized());  // sphere
    const int face = static_cast<int>(u(rng) * 3);                       // box top and two sides
    const double a = u(rng), b = u(rng);
    if (face == 0) c.points.emplace_back(2 + a, 2 + b, 1.0);
    else if (face == 1) c.points.emplace_back(2.0, 2 + a, b);
    else c.points.emplace_back(2 + a, 2.0, b);
  }
  if (noise > 0.0) {
    for (auto& p : c.points) p += noise * Eigen::Vector3d(g(rng), g(rng), g(rng));
  }
  return c;
}

}  // namespace georeg::test
