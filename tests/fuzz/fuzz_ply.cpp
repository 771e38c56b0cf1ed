// libFuzzer target for the PLY reader alone: the whole input is the file (seeds need no selector
// byte, so any .ply file is a seed). See docs/fuzzing.md.

#include "fuzz_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  georeg::fuzz::run_reader(georeg::fuzz::Format::Ply, georeg::fuzz::as_chars(data, size));
  return 0;
}
