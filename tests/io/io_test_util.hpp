#pragma once
// Helpers for the io tests: a synthetic cloud with every attribute, file text, float rounding.

#include "io/point_cloud.hpp"
#include "support/data.hpp"
#include "support/expect_error.hpp"
#include "support/scratch_dir.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

namespace georeg::test {

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// A deterministic cloud at scanner scale (|x| < 100 m) with every attribute set.
inline io::PointCloud synthetic_cloud(std::size_t n, bool all_attributes = true, double offset_x = 0.0,
                                      double offset_y = 0.0) {
  io::PointCloud c;
  std::uint64_t s = 0x9E3779B97F4A7C15ull;
  const auto next = [&s]() {  // splitmix64 in [0, 1)
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  for (std::size_t i = 0; i < n; ++i) {
    c.points.emplace_back(offset_x + 200 * next() - 100, offset_y + 200 * next() - 100, 40 * next() - 20);
    if (!all_attributes) continue;
    c.intensity.push_back(static_cast<float>(255 * next()));
    c.time.push_back(1.7e9 + 0.1 * next());  // UNIX seconds: needs double
    c.ring.push_back(static_cast<std::uint16_t>(i % 64));
    c.rgb.push_back({static_cast<std::uint8_t>(i % 256), static_cast<std::uint8_t>((7 * i) % 256),
                     static_cast<std::uint8_t>(255 - i % 256)});
    c.normals.push_back(Eigen::Vector3d(next() - 0.5, next() - 0.5, next() - 0.5).normalized());
  }
  return c;
}

inline double as_float(double v) { return static_cast<double>(static_cast<float>(v)); }

}  // namespace georeg::test
