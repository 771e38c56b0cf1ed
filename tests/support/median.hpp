#pragma once
// The median the tests report their timing and success figures with.

#include <algorithm>
#include <vector>

namespace georeg::test {

/// The upper median v[n/2] of the sorted values (0 for none): for timings and success figures.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace georeg::test
