#include "registration/feature_matching.hpp"

#include <nanoflann.hpp>

#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace georeg::registration {

std::string MatchingOptions::validate() const {
  if (!(ratio > 0.0 && ratio <= 1.0)) return "ratio must lie in (0, 1]";
  if (threads < 1) return "threads must be >= 1";
  return {};
}

namespace {

constexpr std::uint32_t kNone = 0xffffffffu;

// Descriptors that take part: the non-empty ones, addressed through `ids` (index into the input).
struct DescriptorSet {
  const std::vector<FpfhDescriptor>& all;
  std::vector<std::uint32_t> ids;

  explicit DescriptorSet(const std::vector<FpfhDescriptor>& d) : all(d) {
    ids.reserve(d.size());
    for (std::uint32_t i = 0; i < d.size(); ++i)
      if (!is_empty_descriptor(d[i])) ids.push_back(i);
  }
  /// The distinct entries of `subset` (indices into d, kNone skipped), ascending.
  DescriptorSet(const std::vector<FpfhDescriptor>& d, const std::vector<std::uint32_t>& subset) : all(d) {
    std::vector<bool> seen(d.size(), false);
    for (std::uint32_t i : subset)
      if (i != kNone) seen[i] = true;
    for (std::uint32_t i = 0; i < d.size(); ++i)
      if (seen[i]) ids.push_back(i);
  }
  std::size_t kdtree_get_point_count() const { return ids.size(); }
  float kdtree_get_pt(std::size_t i, std::size_t dim) const { return all[ids[i]][dim]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }
};

using DescriptorIndex = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, DescriptorSet>,
                                                            DescriptorSet, kFpfhDim, std::uint32_t>;

// For every descriptor of `queries`, its nearest (and second-nearest) in `index`, as indices into
// the index's input vector; kNone when the index is empty.

void nearest_two(const DescriptorSet& queries, const DescriptorSet& base, const DescriptorIndex& index,
                 int threads, bool want_second, std::vector<std::uint32_t>& nn, std::vector<float>& d1,
                 std::vector<float>& d2) {
  const long n = static_cast<long>(queries.ids.size());
  nn.assign(queries.ids.size(), kNone);
  d1.assign(queries.ids.size(), 0.0f);
  d2.assign(queries.ids.size(), std::numeric_limits<float>::infinity());
  if (base.ids.empty()) return;
#pragma omp parallel for schedule(dynamic, 64) num_threads(threads)
  for (long q = 0; q < n; ++q) {
    std::uint32_t idx[2] = {0, 0};
    float sq[2] = {0.0f, std::numeric_limits<float>::infinity()};
    // The second neighbour only for the ratio test: a 1-NN search prunes the 33-D tree harder.
    nanoflann::KNNResultSet<float, std::uint32_t> result(want_second ? 2 : 1);
    result.init(idx, sq);
    index.findNeighbors(result, queries.all[queries.ids[q]].data(), nanoflann::SearchParams());
    nn[q] = base.ids[idx[0]];
    d1[q] = std::sqrt(sq[0]);
    if (result.size() > 1) d2[q] = std::sqrt(sq[1]);
  }
}

}  // namespace

std::vector<FeatureCorrespondence> match_features(const std::vector<FpfhDescriptor>& source,
                                                  const std::vector<FpfhDescriptor>& target,
                                                  const MatchingOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) {
    throw std::invalid_argument("MatchingOptions." + why);
  }
  const DescriptorSet src(source), tgt(target);
  std::vector<FeatureCorrespondence> out;
  if (src.ids.empty() || tgt.ids.empty()) return out;

  // Leaf size 20: measured fastest here (10: +7 %, 4: +40 %) for ~3000 FPFH descriptors.
  const nanoflann::KDTreeSingleIndexAdaptorParams params(20);
  DescriptorIndex tgt_index(kFpfhDim, tgt, params);
  std::vector<std::uint32_t> s2t;
  std::vector<float> s_d1, s_d2;
  const bool ratio_test = options.ratio < 1.0;
  nearest_two(src, tgt, tgt_index, options.threads, ratio_test, s2t, s_d1, s_d2);

  // Reverse direction, for the mutual check: only targets that are some source's nearest can be
  // mutual, so only those are queried (about half of them on real scans).
  std::vector<std::uint32_t> t2s_by_input;
  if (options.mutual) {
    DescriptorSet hit(target, s2t);
    DescriptorIndex src_index(kFpfhDim, src, params);
    std::vector<std::uint32_t> t2s;
    std::vector<float> t_d1, t_d2;
    nearest_two(hit, src, src_index, options.threads, ratio_test, t2s, t_d1, t_d2);
    t2s_by_input.assign(target.size(), kNone);
    for (std::size_t q = 0; q < hit.ids.size(); ++q) t2s_by_input[hit.ids[q]] = t2s[q];
  }

  out.reserve(src.ids.size());
  for (std::size_t q = 0; q < src.ids.size(); ++q) {
    const std::uint32_t s = src.ids[q], t = s2t[q];
    if (t == kNone) continue;
    if (options.mutual && t2s_by_input[t] != s) continue;
    if (options.ratio < 1.0 && !(s_d1[q] < options.ratio * s_d2[q])) continue;
    out.push_back({s, t, s_d1[q]});
  }
  return out;
}

}  // namespace georeg::registration
