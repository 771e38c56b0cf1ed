#pragma once
// LZF decompression, for PCD "DATA binary_compressed".
//
// Format (liblzf by Marc Lehmann, lzf_d.c; PCL copies it in pcl/io/src/lzf.cpp): a sequence of
// chunks, each starting with a control byte c.
//   c < 32:  a literal run: the next c + 1 bytes are copied to the output.
//   c >= 32: a back-reference: length L = (c >> 5) + 2, where (c >> 5) == 7 means "read one more
//            byte and add it" (L up to 264); offset = ((c & 31) << 8) + next byte + 1 bytes back
//            from the current output end. Source and destination may overlap (copy byte-wise).

#include <cstddef>

namespace georeg::io {

/// Decompresses `in` into exactly `out_size` bytes at `out`. Returns false on corrupt input (a
/// chunk running past either buffer, a reference before the start) or a size other than out_size.
bool lzf_decompress(const unsigned char* in, std::size_t in_size, unsigned char* out, std::size_t out_size);

/// Bytes LZF can produce per input byte at most (264 from a 3-byte back-reference): a bound that
/// rejects absurd declared sizes before allocating.
constexpr std::size_t kLzfMaxExpansion = 88;

}  // namespace georeg::io
