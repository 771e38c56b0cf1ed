// nanoflann 1.4 (Debian libnanoflann-dev) over the same points as georeg's KdTree, for the
// KD-tree table: the library georeg's tree replaced, measured so the choice stays justified.

#include "bench/peer.hpp"

#include <nanoflann.hpp>

namespace georeg::bench {

namespace {
struct PointsAdaptor {
  const std::vector<Eigen::Vector3d>& pts;
  std::size_t kdtree_get_point_count() const { return pts.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t dim) const { return pts[i][dim]; }
  template <class BBox>
  bool kdtree_get_bbox(BBox&) const { return false; }
};
using Index = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, PointsAdaptor>,
                                                  PointsAdaptor, 3, std::uint32_t>;
}  // namespace

KdTreeTiming time_nanoflann_kdtree(const std::vector<Eigen::Vector3d>& tree_points,
                                   const std::vector<Eigen::Vector3d>& queries, int k, int runs) {
  const PointsAdaptor adaptor{tree_points};
  const nanoflann::KDTreeSingleIndexAdaptorParams params(10);  // nanoflann's default leaf size
  KdTreeTiming t;
  t.build_ms = median(time_runs(runs, [&]() {
                        Index index(3, adaptor, params);
                        return 0;
                      }).ms);
  const Index index(3, adaptor, params);
  auto nn1 = time_runs(runs, [&]() {
    double sum = 0.0;
    for (const Eigen::Vector3d& q : queries) {
      std::uint32_t i = 0;
      double sq = 0.0;
      nanoflann::KNNResultSet<double, std::uint32_t> result(1);
      result.init(&i, &sq);
      index.findNeighbors(result, q.data(), nanoflann::SearchParams());
      sum += sq;
    }
    return sum;
  });
  t.nn1_ms = median(nn1.ms);
  t.nn1_sum_sq = nn1.outcomes.back();
  std::vector<std::uint32_t> idx(static_cast<std::size_t>(k));
  std::vector<double> sq(static_cast<std::size_t>(k));
  auto knn = time_runs(runs, [&]() {
    double sum = 0.0;
    for (const Eigen::Vector3d& q : tree_points) {
      nanoflann::KNNResultSet<double, std::uint32_t> result(static_cast<std::size_t>(k));
      result.init(idx.data(), sq.data());
      index.findNeighbors(result, q.data(), nanoflann::SearchParams());
      for (std::size_t j = 0; j < result.size(); ++j) sum += sq[j];
    }
    return sum;
  });
  t.knn_ms = median(knn.ms);
  t.knn_sum_sq = knn.outcomes.back();
  return t;
}

}  // namespace georeg::bench
