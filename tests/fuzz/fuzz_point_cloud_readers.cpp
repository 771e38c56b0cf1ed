// libFuzzer target for every point-cloud reader in io/: the first input byte picks the format
// (byte % 5: 0 PCD, 1 PLY, 2 KITTI .bin, 3 3DTK .3d, 4 xyz text), the rest is the file's bytes.
// See docs/fuzzing.md.

#include "fuzz_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto format = static_cast<georeg::fuzz::Format>(data[0] % georeg::fuzz::kFormatCount);
  georeg::fuzz::run_reader(format, georeg::fuzz::as_chars(data + 1, size - 1));
  return 0;
}
