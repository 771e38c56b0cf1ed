// The LZF decompressor on hand-assembled streams: literals, short and long (overlapping)
// back-references, and every way a corrupt stream can try to read or write out of bounds.

#include "io/lzf.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace georeg::io {
namespace {

std::string decompress(const std::vector<unsigned char>& in, std::size_t out_size, bool& ok) {
  std::string out(out_size, '\0');
  ok = lzf_decompress(in.data(), in.size(), reinterpret_cast<unsigned char*>(out.data()), out.size());
  return out;
}

TEST(Lzf, DecodesLiteralsAndBackReferences) {
  bool ok = false;
  // "abc" literal (ctrl 2), then a short ref: len (1)+2 = 3, offset 2+1 = 3 back -> "abc".
  EXPECT_EQ(decompress({2, 'a', 'b', 'c', 1 << 5, 2}, 6, ok), "abcabc");
  EXPECT_TRUE(ok);
  // "a", then an overlapping long ref: ctrl 7<<5, extra 3 -> len 7+3+2 = 12, offset 0+1 = 1 back.
  EXPECT_EQ(decompress({0, 'a', 7 << 5, 3, 0}, 13, ok), std::string(13, 'a'));
  EXPECT_TRUE(ok);
}

TEST(Lzf, RejectsCorruptStreams) {
  bool ok = true;
  decompress({5, 'a', 'b'}, 6, ok);  // literal runs past the input
  EXPECT_FALSE(ok);
  decompress({0, 'a', 1 << 5, 5}, 4, ok);  // reference before the start of the output
  EXPECT_FALSE(ok);
  decompress({2, 'a', 'b', 'c'}, 2, ok);  // output overflow
  EXPECT_FALSE(ok);
  decompress({2, 'a', 'b', 'c'}, 4, ok);  // output shorter than declared
  EXPECT_FALSE(ok);
  decompress({0, 'a', 7 << 5}, 10, ok);  // long reference cut off
  EXPECT_FALSE(ok);
}

}  // namespace
}  // namespace georeg::io
