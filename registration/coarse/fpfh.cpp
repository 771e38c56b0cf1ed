#include "registration/coarse/fpfh.hpp"

#include "core/options.hpp"
#include "registration/preprocess/covariance.hpp"
#include "registration/coarse/multiversion.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace georeg::registration {

void NormalOptions::validate() const {
  if (!(radius > 0.0) || !std::isfinite(radius)) throw std::invalid_argument("radius must be finite and > 0 [m]");
  if (max_neighbors < 3) throw std::invalid_argument("max_neighbors must be >= 3");
  if (!viewpoint.allFinite()) throw std::invalid_argument("viewpoint must be finite");
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
}

void FpfhOptions::validate() const {
  if (!(radius > 0.0) || !std::isfinite(radius)) throw std::invalid_argument("radius must be finite and > 0 [m]");
  if (max_neighbors < 2) throw std::invalid_argument("max_neighbors must be >= 2");
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
}

bool is_empty_descriptor(const FpfhDescriptor& d) {
  return std::all_of(d.begin(), d.end(), [](float v) { return v == 0.0f; });
}

namespace {

/// The sign rule of NormalOrientation::AwayFromLocalCentroid for the normal `nrm` of point i:
/// +1 keeps it, -1 flips it. `idx` / `d2` are scratch of at least 30 * max_neighbors entries.
double sign_away_from_local_centroid(const KdTree& tree, std::size_t i, const Eigen::Vector3d& nrm,
                                     std::size_t max_neighbors, const Eigen::Vector3d& cloud_centroid,
                                     std::vector<std::uint32_t>& idx, std::vector<double>& d2) {
  const std::vector<Eigen::Vector3d>& points = tree.points();
  const Eigen::Vector3d& p = points[i];
  for (const std::size_t factor : {3, 10, 30}) {
    const std::size_t found = tree.knn_unordered(p, factor * max_neighbors, idx.data(), d2.data());
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    for (std::size_t j = 0; j < found; ++j) offset += points[idx[j]] - p;
    offset /= static_cast<double>(std::max<std::size_t>(found, 1));
    const double along = nrm.dot(offset);
    if (std::abs(along) > 0.05 * offset.norm()) return along > 0.0 ? -1.0 : 1.0;
  }
  return nrm.dot(cloud_centroid - p) > 0.0 ? -1.0 : 1.0;
}

Eigen::Vector3d centroid(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : points) sum += p;
  return points.empty() ? sum : Eigen::Vector3d(sum / static_cast<double>(points.size()));
}

}  // namespace

std::vector<Eigen::Vector3d> estimate_normals(const KdTree& tree, const NormalOptions& options) {
  validate_as("NormalOptions", options);
  const std::vector<Eigen::Vector3d>& points = tree.points();
  const long n = static_cast<long>(points.size());
  const std::size_t k = static_cast<std::size_t>(options.max_neighbors);
  const double r2 = options.radius * options.radius;
  const bool by_shape = options.orientation == NormalOrientation::AwayFromLocalCentroid;
  const Eigen::Vector3d cloud_centroid = by_shape ? centroid(points) : Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> normals(points.size(), Eigen::Vector3d::Zero());
#pragma omp parallel num_threads(options.threads)
  {
    std::vector<std::uint32_t> idx(by_shape ? 30 * k : k);
    std::vector<double> d2(idx.size());
#pragma omp for schedule(static)
    for (long i = 0; i < n; ++i) {
      const std::size_t found = tree.knn_unordered(points[i], k, idx.data(), d2.data(), r2);
      if (found < 3) continue;
      Eigen::Vector3d nrm = plane_normal(neighbourhood_covariance(points, points[i], idx.data(), found));
      if (by_shape) {
        nrm *= sign_away_from_local_centroid(tree, static_cast<std::size_t>(i), nrm, k, cloud_centroid, idx, d2);
      } else if (nrm.dot(options.viewpoint - points[i]) < 0.0) {
        nrm = -nrm;
      }
      normals[i] = nrm;
    }
  }
  return normals;
}

namespace {

constexpr float kPi = 3.14159265358979323846f;

/// atan(a) for a in [0, 1]: a P(a^2), P of degree 7 fitted here (least squares, reweighted towards
/// minimax) to 3.8e-8 rad, 1.2e-7 rad in float; a theta bin is 0.57 rad wide, so about one pair in
/// 10^6 may fall in the neighbouring bin compared with std::atan2.
inline float atan_unit(float a) {
  const float s = a * a;
  float p = -4.0545511618e-03f;
  p = p * s + 2.1862911562e-02f;
  p = p * s - 5.5912283318e-02f;
  p = p * s + 9.6421965755e-02f;
  p = p * s - 1.3908630661e-01f;
  p = p * s + 1.9946566316e-01f;
  p = p * s - 3.3329860910e-01f;
  p = p * s + 9.9999933565e-01f;
  return p * a;
}

/// atan2(y, x) in [-pi, pi], branch-free so that the loop below vectorises.
inline float atan2_approx(float y, float x) {
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float hi = std::max(ax, ay), lo = std::min(ax, ay);
  float r = atan_unit(hi > 0.0f ? lo / hi : 0.0f);
  r = ay > ax ? 0.5f * kPi - r : r;
  r = x < 0.0f ? kPi - r : r;
  return y < 0.0f ? -r : r;
}

inline std::int32_t bin_of(float value, float lo, float hi) {
  const auto b = static_cast<std::int32_t>(kFpfhBins * (value - lo) / (hi - lo));
  return std::clamp<std::int32_t>(b, 0, kFpfhBins - 1);
}

/// The neighbours of one point, relative to it, as float arrays (structure of arrays).
struct NeighbourBatch {
  std::vector<float> dx, dy, dz, nx, ny, nz;
  std::vector<std::int32_t> theta, alpha, phi;  ///< bins; theta < 0: pair undefined
  explicit NeighbourBatch(std::size_t k) : dx(k), dy(k), dz(k), nx(k), ny(k), nz(k), theta(k), alpha(k), phi(k) {}
};

/// |c2| - |c1| below this is a tie (float rounding of unit-vector dot products is ~2e-7).
constexpr float kTie = 1e-6f;

/// The three angle features of Rusu 2009 sec. III, binned, for the point (origin, normal n) and
/// each of the m neighbours of `b`; theta bin -1 where a pair is undefined (coincident points, or
/// the connecting line parallel to the chosen normal). One branch-free loop, vectorised.
GEOREG_MULTIVERSION
void pair_feature_bins(float n0x, float n0y, float n0z, std::size_t m, NeighbourBatch& b) {
  const float* __restrict dx = b.dx.data();
  const float* __restrict dy = b.dy.data();
  const float* __restrict dz = b.dz.data();
  const float* __restrict nx = b.nx.data();
  const float* __restrict ny = b.ny.data();
  const float* __restrict nz = b.nz.data();
  std::int32_t* __restrict bt = b.theta.data();
  std::int32_t* __restrict ba = b.alpha.data();
  std::int32_t* __restrict bp = b.phi.data();
  for (std::size_t j = 0; j < m; ++j) {
    const float dist = std::sqrt(dx[j] * dx[j] + dy[j] * dy[j] + dz[j] * dz[j]);
    const float inv = dist > 0.0f ? 1.0f / dist : 0.0f;
    float ex = dx[j] * inv, ey = dy[j] * inv, ez = dz[j] * inv;
    const float c1 = n0x * ex + n0y * ey + n0z * ez, c2 = nx[j] * ex + ny[j] * ey + nz[j] * ez;
    // The source is the point whose normal is closer to the connecting line, so the frame does
    // not depend on the (arbitrary) order in which the pair is met. Near-ties (|c1| = |c2| to
    // kTie: equal normals, common on planes where neighbourhoods coincide) keep the given order;
    // deciding them by the last bits would flip phi's sign with rounding.
    const bool swap = std::fabs(c2) - std::fabs(c1) > kTie;
    const float ux = swap ? nx[j] : n0x, uy = swap ? ny[j] : n0y, uz = swap ? nz[j] : n0z;
    const float tx = swap ? n0x : nx[j], ty = swap ? n0y : ny[j], tz = swap ? n0z : nz[j];
    ex = swap ? -ex : ex, ey = swap ? -ey : ey, ez = swap ? -ez : ez;
    const float phi = swap ? -c2 : c1;
    // Darboux frame u = n_s, v = d x u (PCL's sign), w = u x v.
    float vx = ey * uz - ez * uy, vy = ez * ux - ex * uz, vz = ex * uy - ey * ux;
    const float vn = std::sqrt(vx * vx + vy * vy + vz * vz);
    const bool defined = dist > 0.0f && vn > 1e-6f;
    const float vinv = defined ? 1.0f / vn : 0.0f;
    vx *= vinv, vy *= vinv, vz *= vinv;
    const float wx = uy * vz - uz * vy, wy = uz * vx - ux * vz, wz = ux * vy - uy * vx;
    const float alpha = vx * tx + vy * ty + vz * tz;
    const float theta = atan2_approx(wx * tx + wy * ty + wz * tz, ux * tx + uy * ty + uz * tz);
    bt[j] = defined ? bin_of(theta, -kPi, kPi) : -1;
    ba[j] = bin_of(alpha, -1.0f, 1.0f);
    bp[j] = bin_of(phi, -1.0f, 1.0f);
  }
}

/// Every point's neighbours within the radius (self included): k slots per point, `count` used.
struct NeighbourLists {
  NeighbourLists(std::size_t n, std::size_t k) : k(k), index(n * k), dist(n * k), count(n, 0) {}
  std::size_t k;
  std::vector<std::uint32_t> index;
  std::vector<float> dist;  // distances [m]
  std::vector<std::uint32_t> count;
};

/// Point i's neighbours that have a normal, relative to it, into `batch` (returns how many);
/// `undefined` counts those without a normal.
std::size_t batch_neighbours(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals,
                             std::size_t i, const std::uint32_t* idx, std::size_t found, NeighbourBatch& batch,
                             int& undefined) {
  std::size_t m = 0;
  for (std::size_t j = 0; j < found; ++j) {
    const std::uint32_t q = idx[j];
    if (q == i) continue;
    if (normals[q].squaredNorm() == 0.0) {
      ++undefined;
      continue;
    }
    const Eigen::Vector3d d = points[q] - points[i];
    batch.dx[m] = static_cast<float>(d.x()), batch.dy[m] = static_cast<float>(d.y());
    batch.dz[m] = static_cast<float>(d.z());
    batch.nx[m] = static_cast<float>(normals[q].x()), batch.ny[m] = static_cast<float>(normals[q].y());
    batch.nz[m] = static_cast<float>(normals[q].z());
    ++m;
  }
  return m;
}

/// Adds the binned features of the first m pairs of `batch` to `h`, counting defined and
/// undefined pairs.
void count_bins(const NeighbourBatch& batch, std::size_t m, std::array<std::int32_t, kFpfhDim>& h, int& pairs,
                int& undefined) {
  for (std::size_t j = 0; j < m; ++j) {
    if (batch.theta[j] < 0) {
      ++undefined;
      continue;
    }
    ++h[batch.theta[j]];
    ++h[kFpfhBins + batch.alpha[j]];
    ++h[2 * kFpfhBins + batch.phi[j]];
    ++pairs;
  }
}

/// SPFH (Rusu 2009 sec. IV step 1) of point i: the point against each of its `found` neighbours
/// with a normal, scaled to 100 per block by the convention's count.
void point_spfh(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals, std::size_t i,
                const std::uint32_t* idx, std::size_t found, FpfhConvention convention, NeighbourBatch& batch,
                FpfhDescriptor& out) {
  std::array<std::int32_t, kFpfhDim> h{};
  int pairs = 0, undefined = 0;
  if (normals[i].squaredNorm() > 0.0) {
    const std::size_t m = batch_neighbours(points, normals, i, idx, found, batch, undefined);
    pair_feature_bins(static_cast<float>(normals[i].x()), static_cast<float>(normals[i].y()),
                      static_cast<float>(normals[i].z()), m, batch);
    count_bins(batch, m, h, pairs, undefined);
  }
  int count = pairs;  // Paper: per defined pair
  if (convention != FpfhConvention::Paper && pairs > 0) {
    count = pairs + undefined;  // the libraries: per neighbour
    if (convention == FpfhConvention::Open3D)
      for (int blk = 0; blk < 3; ++blk) h[blk * kFpfhBins + kFpfhBins / 2] += undefined;  // zero features
  }
  const float scale = count > 0 ? 100.0f / count : 0.0f;
  for (int b = 0; b < kFpfhDim; ++b) out[b] = static_cast<float>(h[b]) * scale;
}

/// First pass, in parallel: every point's neighbour list (into `nbr`) and its SPFH.
std::vector<FpfhDescriptor> spfh_pass(const KdTree& tree, const std::vector<Eigen::Vector3d>& normals,
                                      const FpfhOptions& options, NeighbourLists& nbr) {
  const std::vector<Eigen::Vector3d>& points = tree.points();
  const std::size_t n = points.size();
  const std::size_t k = nbr.k;
  const double r2 = options.radius * options.radius;
  const long ln = static_cast<long>(n);
  std::vector<FpfhDescriptor> spfh(n);
#pragma omp parallel num_threads(options.threads)
  {
    std::vector<double> d2(k);
    NeighbourBatch batch(k);
#pragma omp for schedule(static)
    for (long il = 0; il < ln; ++il) {
      const std::size_t i = static_cast<std::size_t>(il);
      std::uint32_t* idx = nbr.index.data() + i * k;
      const std::size_t found = tree.knn_unordered(points[i], k, idx, d2.data(), r2);
      nbr.count[i] = static_cast<std::uint32_t>(found);
      for (std::size_t j = 0; j < found; ++j) nbr.dist[i * k + j] = static_cast<float>(std::sqrt(d2[j]));
      point_spfh(points, normals, i, idx, found, options.convention, batch, spfh[i]);
    }
  }
  return spfh;
}

/// FPFH of point i: its own SPFH (not for PCL) plus the distance-weighted mean of the neighbours'
/// SPFH, each block of the weighted part renormalised to 100.
void point_fpfh(const std::vector<FpfhDescriptor>& spfh, std::size_t i, const NeighbourLists& nbr,
                const FpfhOptions& options, FpfhDescriptor& out) {
  const bool own = options.convention != FpfhConvention::Pcl;
  out.fill(0.0f);
  if (is_empty_descriptor(spfh[i])) return;
  std::array<double, kFpfhDim> acc{};
  const std::uint32_t* idx = nbr.index.data() + i * nbr.k;
  const float* dist = nbr.dist.data() + i * nbr.k;
  for (std::uint32_t j = 0; j < nbr.count[i]; ++j) {
    if (idx[j] == i || dist[j] <= 0.0f) continue;
    const double w = options.convention == FpfhConvention::Paper ? 1.0 / dist[j] : 1.0 / (double(dist[j]) * dist[j]);
    const FpfhDescriptor& s = spfh[idx[j]];
    for (int b = 0; b < kFpfhDim; ++b) acc[b] += w * s[b];
  }
  for (int blk = 0; blk < 3; ++blk) {
    double sum = 0.0;
    for (int b = 0; b < kFpfhBins; ++b) sum += acc[blk * kFpfhBins + b];
    const double scale = sum > 0.0 ? 100.0 / sum : 0.0;
    for (int b = 0; b < kFpfhBins; ++b) {
      const int m = blk * kFpfhBins + b;
      out[m] = static_cast<float>((own ? spfh[i][m] : 0.0) + acc[m] * scale);
    }
  }
}

}  // namespace

std::vector<FpfhDescriptor> compute_fpfh(const KdTree& tree, const std::vector<Eigen::Vector3d>& normals,
                                         const FpfhOptions& options) {
  validate_as("FpfhOptions", options);
  const std::vector<Eigen::Vector3d>& points = tree.points();
  if (normals.size() != points.size()) {
    throw std::invalid_argument("compute_fpfh: " + std::to_string(normals.size()) + " normals for " +
                                std::to_string(points.size()) + " points");
  }
  const std::size_t n = points.size();
  const std::size_t k = static_cast<std::size_t>(options.max_neighbors);
  const long ln = static_cast<long>(n);

  // Neighbour lists of every point (self included), found once and used by both passes.
  NeighbourLists nbr(n, k);
  const std::vector<FpfhDescriptor> spfh = spfh_pass(tree, normals, options, nbr);

  // FPFH (eq. 3): own SPFH plus the distance-weighted mean of the neighbours' SPFH, each block of
  // the weighted part renormalised to 100 so the two terms have the same scale.
  std::vector<FpfhDescriptor> fpfh(n);
#pragma omp parallel for schedule(static) num_threads(options.threads)
  for (long il = 0; il < ln; ++il) {
    const std::size_t i = static_cast<std::size_t>(il);
    point_fpfh(spfh, i, nbr, options, fpfh[i]);
  }
  return fpfh;
}

}  // namespace georeg::registration
