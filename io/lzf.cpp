#include "io/lzf.hpp"

#include <cstring>

namespace georeg::io {

bool lzf_decompress(const unsigned char* in, std::size_t in_size, unsigned char* out, std::size_t out_size) {
  std::size_t ip = 0;
  std::size_t op = 0;
  while (ip < in_size) {
    const unsigned ctrl = in[ip++];
    if (ctrl < 32) {  // literal run
      const std::size_t len = ctrl + 1;
      if (len > in_size - ip || len > out_size - op) return false;
      std::memcpy(out + op, in + ip, len);
      ip += len;
      op += len;
      continue;
    }
    std::size_t len = ctrl >> 5;
    if (len == 7) {
      if (ip >= in_size) return false;
      len += in[ip++];
    }
    len += 2;
    if (ip >= in_size) return false;
    const std::size_t back = ((ctrl & 31u) << 8) + in[ip++] + 1;
    if (back > op || len > out_size - op) return false;
    if (back >= len) {  // source ends before the destination starts
      std::memcpy(out + op, out + op - back, len);
      op += len;
    } else {  // overlapping run (e.g. back 1 repeats one byte): byte-wise, in order
      for (std::size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];
    }
  }
  return op == out_size;
}

}  // namespace georeg::io
