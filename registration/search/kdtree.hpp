#pragma once
// A 3-D KD-tree for exact nearest-neighbour and k-NN queries in registration's inner loops.
//
// Written here rather than taken from nanoflann because the correspondence search is most of a
// fine registration's time: this tree stores its points reordered leaf by leaf (contiguous,
// cache-friendly scans), splits at the median of the widest dimension (Friedman, Bentley & Finkel
// 1977), searches the nearer child first and visits the farther one only if the splitting plane
// is closer than the best distance so far, and accepts a bound (the correspondence gate, or the
// previous match's distance) that prunes most of the tree. bench/ measures it against nanoflann
// and FLANN. Queries never allocate; the tree is immutable after construction and safe to query
// from many threads.

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <vector>

namespace georeg::registration {

class KdTree {
 public:
  static constexpr std::uint32_t kNoHint = 0xffffffffu;

  /// Builds over a copy of `points` (indices in answers refer to this vector's order).
  explicit KdTree(const std::vector<Eigen::Vector3d>& points, int leaf_size = 8);

  std::size_t size() const { return points_.size(); }
  const std::vector<Eigen::Vector3d>& points() const { return points_; }

  /// Nearest point to `query` closer than sqrt(max_sq); returns false if there is none.
  bool nearest(const Eigen::Vector3d& query, std::uint32_t& index, double& sq_dist,
               double max_sq = std::numeric_limits<double>::infinity()) const;

  /// As nearest(), seeded with a candidate: `hint` (in/out) is a point index believed to be near
  /// (last iteration's match) or kNoHint. Its distance bounds the search; the answer is still exact.
  bool nearest_hinted(const Eigen::Vector3d& query, std::uint32_t& hint, double& sq_dist,
                      double max_sq) const;

  /// Up to k nearest points closer than sqrt(max_sq), sorted by distance; returns how many were
  /// found (< k if the cloud is smaller or the bound excludes them). `indices` and `sq_dists` must
  /// hold k entries. A bound known to hold k points (see estimate_covariances) prunes the search.
  std::size_t knn(const Eigen::Vector3d& query, std::size_t k, std::uint32_t* indices, double* sq_dists,
                  double max_sq = std::numeric_limits<double>::infinity()) const;

  /// The same set as knn() (up to ties at the k-th distance), in no particular order: for
  /// callers that only sum over the neighbourhood (normals, FPFH). With a radius that usually
  /// holds fewer than k points it skips knn()'s sorted insertion, which costs O(k) per candidate.
  std::size_t knn_unordered(const Eigen::Vector3d& query, std::size_t k, std::uint32_t* indices, double* sq_dists,
                            double max_sq = std::numeric_limits<double>::infinity()) const;

 private:
  struct Node {
    double split;        // inner: splitting value
    std::uint32_t a, b;  // inner: children; leaf: [begin, end) into sorted_
    std::int32_t dim;    // -1 for a leaf
  };

  std::uint32_t build(std::uint32_t begin, std::uint32_t end, int leaf_size);
  template <typename Visit>
  void search(std::uint32_t root, const double* q, double& bound, const Visit& visit) const;

  std::vector<Eigen::Vector3d> points_;   // as given
  std::vector<Eigen::Vector3d> sorted_;   // reordered leaf by leaf
  std::vector<std::uint32_t> original_;   // sorted_ position -> index into points_
  std::vector<Node> nodes_;
};

}  // namespace georeg::registration
