#include "registration/search/kdtree.hpp"

#include <algorithm>
#include <numeric>

namespace georeg::registration {

KdTree::KdTree(const std::vector<Eigen::Vector3d>& points, int leaf_size) : points_(points) {
  const auto n = static_cast<std::uint32_t>(points_.size());
  original_.resize(n);
  std::iota(original_.begin(), original_.end(), 0u);
  nodes_.reserve(2 * (n / static_cast<std::uint32_t>(std::max(leaf_size, 1))) + 2);
  if (n > 0) build(0, n, std::max(leaf_size, 1));
  sorted_.resize(n);
  for (std::uint32_t i = 0; i < n; ++i) sorted_[i] = points_[original_[i]];
}

std::uint32_t KdTree::build(std::uint32_t begin, std::uint32_t end, int leaf_size) {
  const auto id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back(Node{0.0, begin, end, -1});
  if (end - begin <= static_cast<std::uint32_t>(leaf_size)) return id;

  Eigen::Vector3d lo = points_[original_[begin]], hi = lo;
  for (std::uint32_t i = begin + 1; i < end; ++i) {
    lo = lo.cwiseMin(points_[original_[i]]);
    hi = hi.cwiseMax(points_[original_[i]]);
  }
  int dim = 0;
  (hi - lo).maxCoeff(&dim);
  const std::uint32_t mid = begin + (end - begin) / 2;
  std::nth_element(original_.begin() + begin, original_.begin() + mid, original_.begin() + end,
                   [&](std::uint32_t x, std::uint32_t y) { return points_[x][dim] < points_[y][dim]; });
  const double split = points_[original_[mid]][dim];
  const std::uint32_t left = build(begin, mid, leaf_size);
  const std::uint32_t right = build(mid, end, leaf_size);
  nodes_[id] = Node{split, left, right, dim};
  return id;
}

template <typename Visit>
void KdTree::search(std::uint32_t root, const double* q, double& bound, const Visit& visit) const {
  // Depth-first with an explicit stack of (node, squared distance from q to its half-space).
  // An entry is skipped when popped if the bound has since shrunk below its distance.
  struct Entry {
    std::uint32_t node;
    double dist;
  };
  Entry stack[64];
  int top = 0;
  stack[top++] = {root, 0.0};
  while (top > 0) {
    const Entry e = stack[--top];
    if (e.dist >= bound) continue;
    std::uint32_t id = e.node;
    for (;;) {
      const Node& node = nodes_[id];
      if (node.dim < 0) {
        for (std::uint32_t i = node.a; i < node.b; ++i) {
          const double dx = sorted_[i].x() - q[0], dy = sorted_[i].y() - q[1], dz = sorted_[i].z() - q[2];
          const double d = dx * dx + dy * dy + dz * dz;
          if (d < bound) visit(i, d);
        }
        break;
      }
      // Points equal to the split may lie on either side (nth_element), so the far side is kept
      // whenever the plane is within the bound, including distance 0.
      const double diff = q[node.dim] - node.split;
      const double far_dist = diff * diff;
      if (far_dist < bound) stack[top++] = {diff < 0.0 ? node.b : node.a, far_dist};
      id = diff < 0.0 ? node.a : node.b;
    }
  }
}

bool KdTree::nearest(const Eigen::Vector3d& query, std::uint32_t& index, double& sq_dist, double max_sq) const {
  if (nodes_.empty()) return false;
  double bound = max_sq;
  std::uint32_t best = kNoHint;
  search(0, query.data(), bound, [&](std::uint32_t i, double d) {
    bound = d;
    best = i;
  });
  if (best == kNoHint) return false;
  index = original_[best];
  sq_dist = bound;
  return true;
}

bool KdTree::nearest_hinted(const Eigen::Vector3d& query, std::uint32_t& hint, double& sq_dist,
                            double max_sq) const {
  if (hint != kNoHint) {
    const double h = (points_[hint] - query).squaredNorm();
    // Slightly above h so the hint itself passes the strict "<" test.
    if (h <= max_sq) max_sq = h * (1.0 + 1e-12) + 1e-300;
  }
  return nearest(query, hint, sq_dist, max_sq);
}

std::size_t KdTree::knn(const Eigen::Vector3d& query, std::size_t k, std::uint32_t* indices, double* sq_dists,
                        double max_sq) const {
  if (nodes_.empty() || k == 0) return 0;
  std::size_t count = 0;
  double bound = max_sq;
  search(0, query.data(), bound, [&](std::uint32_t i, double d) {
    // Insertion into the sorted list; the bound is the k-th distance once the list is full.
    std::size_t pos = count < k ? count++ : k - 1;
    while (pos > 0 && sq_dists[pos - 1] > d) {
      sq_dists[pos] = sq_dists[pos - 1];
      indices[pos] = indices[pos - 1];
      --pos;
    }
    sq_dists[pos] = d;
    indices[pos] = i;
    if (count == k) bound = sq_dists[k - 1];
  });
  for (std::size_t m = 0; m < count; ++m) indices[m] = original_[indices[m]];
  return count;
}

namespace {

/// Restores the max-heap property (on squared distance) below `at` in the caller's two parallel
/// arrays, so that k-NN queries need no memory of their own.
void sift_down(std::uint32_t* idx, double* d, std::size_t at, std::size_t n) {
  for (;;) {
    std::size_t top = at;
    const std::size_t l = 2 * at + 1, r = l + 1;
    if (l < n && d[l] > d[top]) top = l;
    if (r < n && d[r] > d[top]) top = r;
    if (top == at) return;
    std::swap(d[at], d[top]);
    std::swap(idx[at], idx[top]);
    at = top;
  }
}

}  // namespace

std::size_t KdTree::knn_unordered(const Eigen::Vector3d& query, std::size_t k, std::uint32_t* indices,
                                  double* sq_dists, double max_sq) const {
  if (nodes_.empty() || k == 0) return 0;
  std::size_t count = 0;
  double bound = max_sq;
  // Appended as found until k are held (the bound stays max_sq); from then on the k form a
  // max-heap whose top is the bound, and a nearer candidate replaces the top in O(log k).
  search(0, query.data(), bound, [&](std::uint32_t i, double d) {
    if (count < k) {
      sq_dists[count] = d;
      indices[count] = i;
      if (++count == k) {
        for (std::size_t m = k / 2; m-- > 0;) sift_down(indices, sq_dists, m, k);
        bound = sq_dists[0];
      }
      return;
    }
    sq_dists[0] = d;
    indices[0] = i;
    sift_down(indices, sq_dists, 0, k);
    bound = sq_dists[0];
  });
  for (std::size_t m = 0; m < count; ++m) indices[m] = original_[indices[m]];
  return count;
}

}  // namespace georeg::registration
