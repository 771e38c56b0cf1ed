#pragma once
// Shared by the libFuzzer targets in this folder: run one in-memory reader on the fuzzer's bytes.
//
// io::InputError is the expected outcome of bad input and is swallowed. Anything else fails the
// run: another exception escapes LLVMFuzzerTestOneInput (std::terminate -> abort, which libFuzzer
// reports as a crash), and ASan / UBSan (built with -fno-sanitize-recover) abort on their own.
// A cloud that does come back must be consistent (every attribute absent or one entry per point).

#include "io/error.hpp"
#include "io/kitti_bin.hpp"
#include "io/pcd.hpp"
#include "io/ply.hpp"
#include "io/point_cloud.hpp"
#include "io/uos_3d.hpp"
#include "io/xyz_text.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace georeg::fuzz {

/// The formats, in the order the first input byte selects them (byte % kFormatCount) in
/// fuzz_point_cloud_readers.cpp; make_seed_corpus.sh writes the same selector bytes.
enum class Format : std::uint8_t { Pcd, Ply, KittiBin, Uos3d, Xyz };
constexpr unsigned kFormatCount = 5;

inline io::PointCloud read_bytes(Format format, std::string_view bytes) {
  // A name with the usual extension, as the path-based readers would report it.
  switch (format) {
    case Format::Pcd: return io::read_pcd_bytes(bytes, "fuzz.pcd");
    case Format::Ply: return io::read_ply_bytes(bytes, "fuzz.ply");
    case Format::KittiBin: return io::read_kitti_bin_bytes(bytes, "fuzz.bin");
    case Format::Uos3d: return io::read_uos_3d_bytes(bytes, "fuzz.3d");
    case Format::Xyz: return io::read_xyz_text_bytes(bytes, "fuzz.xyz");
  }
  return {};
}

/// Reads `bytes` as `format`; returns normally on success or InputError, aborts on anything else.
inline void run_reader(Format format, std::string_view bytes) {
  io::PointCloud cloud;
  try {
    cloud = read_bytes(format, bytes);
  } catch (const io::InputError&) {
    return;  // bad input, reported as designed
  }
  cloud.check_consistent("fuzzed cloud");  // std::invalid_argument here is a reader bug: not caught
}

inline std::string_view as_chars(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace georeg::fuzz
