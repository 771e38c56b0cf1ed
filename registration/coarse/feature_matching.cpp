#include "registration/coarse/feature_matching.hpp"

#include "core/options.hpp"
#include "registration/coarse/multiversion.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace georeg::registration {

void MatchingOptions::validate() const {
  if (!(ratio > 0.0 && ratio <= 1.0)) throw std::invalid_argument("ratio must lie in (0, 1]");
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
}

namespace {

constexpr std::uint32_t kNone = 0xffffffffu;
constexpr float kInf = std::numeric_limits<float>::infinity();

// One pass over all source x target pairs gives both directions: each source row's nearest and
// second-nearest target, and each target column's nearest source. Targets are packed in blocks of
// kLanes, dimension-major, so that one vector load serves kRows source rows; the squared distances
// of a kRows x kLanes tile stay in registers for all 33 dimensions (a register-tiled product, as in
// GEMM kernels, but on (a - b)^2 so that the distances are the exact float sums nanoflann formed,
// not |a|^2 + |b|^2 - 2 a.b with its cancellation).
constexpr int kLanes = 16;
constexpr int kRows = 4;
using Lanes = float __attribute__((vector_size(kLanes * sizeof(float))));
using LaneIds = std::int32_t __attribute__((vector_size(kLanes * sizeof(std::int32_t))));

// Padding lanes: far from every descriptor (FPFH bins lie in [0, 200]), with a finite square sum.
constexpr float kFarAway = 1e17f;

struct PackedTargets {
  int blocks = 0;
  std::vector<float> values;  ///< [block][dim][lane]
};

PackedTargets pack(const std::vector<FpfhDescriptor>& all, const std::vector<std::uint32_t>& ids) {
  PackedTargets p;
  p.blocks = static_cast<int>((ids.size() + kLanes - 1) / kLanes);
  p.values.assign(static_cast<std::size_t>(p.blocks) * kFpfhDim * kLanes, kFarAway);
  for (std::size_t j = 0; j < ids.size(); ++j) {
    const std::size_t block = j / kLanes, lane = j % kLanes;
    for (int d = 0; d < kFpfhDim; ++d) p.values[(block * kFpfhDim + d) * kLanes + lane] = all[ids[j]][d];
  }
  return p;
}

struct RowResult {
  std::uint32_t nearest;  ///< packed target index
  float d1, d2;           ///< squared distances to the nearest and second nearest
};

/// kRows source rows `rows` (row-major, kFpfhDim each, ids `row_ids`) against every target block:
/// writes the rows' results and lowers `col_best` / `col_arg` (one entry per packed target) where
/// a row is nearer. Ties keep the lower index in both directions.
GEOREG_MULTIVERSION
void scan_rows(const float* rows, const std::int32_t* row_ids, const PackedTargets& targets, RowResult* out,
               float* col_best, std::int32_t* col_arg) {
  Lanes best1[kRows], best2[kRows];
  LaneIds arg1[kRows];
  for (int r = 0; r < kRows; ++r) {
    for (int l = 0; l < kLanes; ++l) best1[r][l] = best2[r][l] = kInf;
    arg1[r] = LaneIds{};
  }
  LaneIds lane;
  for (int l = 0; l < kLanes; ++l) lane[l] = l;

  for (int b = 0; b < targets.blocks; ++b) {
    const float* block = targets.values.data() + static_cast<std::size_t>(b) * kFpfhDim * kLanes;
    Lanes acc[kRows] = {};
    for (int d = 0; d < kFpfhDim; ++d) {
      Lanes t;
      std::memcpy(&t, block + d * kLanes, sizeof t);
      for (int r = 0; r < kRows; ++r) {
        const Lanes x = rows[r * kFpfhDim + d] - t;
        acc[r] += x * x;
      }
    }
    const LaneIds ids = lane + b * kLanes;
    Lanes cb;
    LaneIds ca;
    std::memcpy(&cb, col_best + b * kLanes, sizeof cb);
    std::memcpy(&ca, col_arg + b * kLanes, sizeof ca);
    for (int r = 0; r < kRows; ++r) {
      const LaneIds nearer = acc[r] < best1[r];
      best2[r] = nearer ? best1[r] : (acc[r] < best2[r] ? acc[r] : best2[r]);
      best1[r] = nearer ? acc[r] : best1[r];
      arg1[r] = nearer ? ids : arg1[r];
      const LaneIds col_nearer = acc[r] < cb;
      cb = col_nearer ? acc[r] : cb;
      ca = col_nearer ? LaneIds{} + row_ids[r] : ca;
    }
    std::memcpy(col_best + b * kLanes, &cb, sizeof cb);
    std::memcpy(col_arg + b * kLanes, &ca, sizeof ca);
  }
  // Reduce the lanes: the nearest over lanes (lowest index on ties); the second nearest is the
  // best of the winning lane's runner-up and every other lane's best.
  for (int r = 0; r < kRows; ++r) {
    int w = 0;
    for (int l = 1; l < kLanes; ++l)
      if (best1[r][l] < best1[r][w] || (best1[r][l] == best1[r][w] && arg1[r][l] < arg1[r][w])) w = l;
    float second = best2[r][w];
    for (int l = 0; l < kLanes; ++l)
      if (l != w) second = std::min(second, best1[r][l]);
    out[r] = {static_cast<std::uint32_t>(arg1[r][w]), best1[r][w], second};
  }
}

std::vector<std::uint32_t> non_empty(const std::vector<FpfhDescriptor>& d) {
  std::vector<std::uint32_t> ids;
  ids.reserve(d.size());
  for (std::uint32_t i = 0; i < d.size(); ++i)
    if (!is_empty_descriptor(d[i])) ids.push_back(i);
  return ids;
}

}  // namespace

std::vector<FeatureCorrespondence> match_features(const std::vector<FpfhDescriptor>& source,
                                                  const std::vector<FpfhDescriptor>& target,
                                                  const MatchingOptions& options) {
  validate_as("MatchingOptions", options);
  const std::vector<std::uint32_t> src = non_empty(source), tgt = non_empty(target);
  std::vector<FeatureCorrespondence> out;
  if (src.empty() || tgt.empty()) return out;
  if (src.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) ||
      tgt.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw std::invalid_argument("match_features: more than 2^31 descriptors");
  }

  const PackedTargets packed = pack(target, tgt);
  const std::size_t padded = static_cast<std::size_t>(packed.blocks) * kLanes;
  const long groups = static_cast<long>((src.size() + kRows - 1) / kRows);
  std::vector<RowResult> rows(static_cast<std::size_t>(groups) * kRows);
  const int threads = std::max(1, std::min<int>(options.threads, static_cast<int>(groups)));
  // Per-thread column minima, merged in thread order: each thread scans a contiguous, ascending
  // range of rows, so the merge (strictly nearer wins) keeps the lowest source index on ties,
  // exactly as one thread would, and the result does not depend on the thread count.
  std::vector<float> col_best(padded * threads, kInf);
  std::vector<std::int32_t> col_arg(padded * threads, 0);

#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num(), nt = omp_get_num_threads();
    const long g0 = groups * t / nt, g1 = groups * (t + 1) / nt;
    float tile[kRows * kFpfhDim];
    std::int32_t ids[kRows];
    for (long g = g0; g < g1; ++g) {
      for (int r = 0; r < kRows; ++r) {
        // A short last group repeats its last row: same distances, same id, so the columns are
        // unaffected and the repeated rows' results are dropped below.
        const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(g) * kRows + r, src.size() - 1);
        std::memcpy(tile + r * kFpfhDim, source[src[i]].data(), sizeof(float) * kFpfhDim);
        ids[r] = static_cast<std::int32_t>(i);
      }
      scan_rows(tile, ids, packed, rows.data() + g * kRows, col_best.data() + padded * t,
                col_arg.data() + padded * t);
    }
  }
  for (int t = 1; t < threads; ++t)
    for (std::size_t j = 0; j < padded; ++j)
      if (col_best[padded * t + j] < col_best[j]) col_best[j] = col_best[padded * t + j], col_arg[j] = col_arg[padded * t + j];

  const bool ratio_test = options.ratio < 1.0;
  const float ratio_sq = static_cast<float>(options.ratio * options.ratio);
  out.reserve(src.size());
  for (std::size_t i = 0; i < src.size(); ++i) {
    const RowResult& r = rows[i];
    if (options.mutual && static_cast<std::size_t>(col_arg[r.nearest]) != i) continue;
    if (ratio_test && !(r.d1 < ratio_sq * r.d2)) continue;
    out.push_back({src[i], tgt[r.nearest], std::sqrt(r.d1)});
  }
  return out;
}

}  // namespace georeg::registration
