#pragma once
// Deterministic threaded reduction of per-point factors into one linear system. Points are split
// into fixed blocks of kBlockSize; each block is summed serially (by whichever thread takes it) and
// the block sums are added in block order. The floating-point result therefore does not depend on
// the thread count or scheduling. Block buffers are allocated once per registration.

#include "registration/factors/linear_system.hpp"

#include <vector>

namespace georeg::registration {

class BlockReducer {
 public:
  static constexpr std::size_t kBlockSize = 256;

  BlockReducer(std::size_t n, int threads)
      : n_(n), threads_(threads), blocks_((n + kBlockSize - 1) / kBlockSize) {}

  /// add(i, sys) adds point i's factor to sys. Returns the sum over all points.
  template <typename AddFn>
  LinearSystem reduce(const AddFn& add) {
    const long num_blocks = static_cast<long>(blocks_.size());
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads_)
    for (long blk = 0; blk < num_blocks; ++blk) {
      LinearSystem& sys = blocks_[blk];
      sys.set_zero();
      const std::size_t begin = static_cast<std::size_t>(blk) * kBlockSize;
      const std::size_t end = std::min(n_, begin + kBlockSize);
      for (std::size_t i = begin; i < end; ++i) add(i, sys);
    }
    LinearSystem total;
    for (const LinearSystem& b : blocks_) total += b;
    return total;
  }

  /// cost(i) of every point, summed in the same fixed block order.
  template <typename CostFn>
  double sum(const CostFn& cost) {
    const long num_blocks = static_cast<long>(blocks_.size());
#pragma omp parallel for schedule(dynamic, 4) num_threads(threads_)
    for (long blk = 0; blk < num_blocks; ++blk) {
      double s = 0.0;
      const std::size_t begin = static_cast<std::size_t>(blk) * kBlockSize;
      const std::size_t end = std::min(n_, begin + kBlockSize);
      for (std::size_t i = begin; i < end; ++i) s += cost(i);
      blocks_[blk].cost = s;
    }
    double total = 0.0;
    for (const LinearSystem& b : blocks_) total += b.cost;
    return total;
  }

 private:
  std::size_t n_;
  int threads_;
  std::vector<LinearSystem> blocks_;
};

}  // namespace georeg::registration
