#pragma once
// The median every bench reports its timings and figures by.

#include <algorithm>
#include <vector>

namespace georeg::bench {

/// Median of `v` (mean of the two middle values for an even count); 0 for none.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace georeg::bench
