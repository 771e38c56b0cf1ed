#pragma once
// Helpers for the io tests: a scratch directory, InputError assertions, a synthetic cloud.

#include "io/error.hpp"
#include "io/point_cloud.hpp"
#include "tests/test_data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>

namespace georeg::test {

/// A fresh directory under the system temp dir, removed with its contents at scope exit.
class ScratchDir {
 public:
  ScratchDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "georeg_io_test_XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Number of entries in the directory (to check a failed write left nothing behind).
  std::size_t entries() const {
    return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(path_), {}));
  }
  /// Writes raw bytes to a file in the directory and returns its path.
  std::string write(const std::string& name, const std::string& bytes) const {
    std::ofstream(file(name), std::ios::binary) << bytes;
    return file(name);
  }

 private:
  std::filesystem::path path_;
};

/// Runs f, expecting an io::InputError whose message contains every phrase (file name first).
template <typename F>
void expect_input_error(F&& f, std::initializer_list<std::string> phrases) {
  try {
    f();
    ADD_FAILURE() << "expected io::InputError, nothing was thrown";
  } catch (const io::InputError& e) {
    const std::string msg = e.what();
    for (const std::string& p : phrases) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
  }
}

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
