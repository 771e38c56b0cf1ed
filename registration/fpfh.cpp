#include "registration/fpfh.hpp"

#include "registration/covariance.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace georeg::registration {

std::string NormalOptions::validate() const {
  if (!(radius > 0.0) || !std::isfinite(radius)) return "radius must be finite and > 0 [m]";
  if (max_neighbors < 3) return "max_neighbors must be >= 3";
  if (!viewpoint.allFinite()) return "viewpoint must be finite";
  if (threads < 1) return "threads must be >= 1";
  return {};
}

std::string FpfhOptions::validate() const {
  if (!(radius > 0.0) || !std::isfinite(radius)) return "radius must be finite and > 0 [m]";
  if (max_neighbors < 2) return "max_neighbors must be >= 2";
  if (threads < 1) return "threads must be >= 1";
  return {};
}

bool is_empty_descriptor(const FpfhDescriptor& d) {
  return std::all_of(d.begin(), d.end(), [](float v) { return v == 0.0f; });
}

std::vector<Eigen::Vector3d> estimate_normals(const KdTree& tree, const NormalOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) {
    throw std::invalid_argument("NormalOptions." + why);
  }
  const std::vector<Eigen::Vector3d>& points = tree.points();
  const long n = static_cast<long>(points.size());
  const std::size_t k = static_cast<std::size_t>(options.max_neighbors);
  const double r2 = options.radius * options.radius;
  std::vector<Eigen::Vector3d> normals(points.size(), Eigen::Vector3d::Zero());
#pragma omp parallel num_threads(options.threads)
  {
    std::vector<std::uint32_t> idx(k);
    std::vector<double> d2(k);
#pragma omp for schedule(static)
    for (long i = 0; i < n; ++i) {
      const std::size_t found = tree.knn(points[i], k, idx.data(), d2.data(), r2);
      if (found < 3) continue;
      Eigen::Vector3d nrm = plane_normal(neighbourhood_covariance(points, points[i], idx.data(), found));
      if (nrm.dot(options.viewpoint - points[i]) < 0.0) nrm = -nrm;
      normals[i] = nrm;
    }
  }
  return normals;
}

namespace {

constexpr double kPi = 3.14159265358979323846;

inline int bin_of(double value, double lo, double hi) {
  const int b = static_cast<int>(std::floor(kFpfhBins * (value - lo) / (hi - lo)));
  return std::clamp(b, 0, kFpfhBins - 1);
}

// The three angle features of Rusu 2009 sec. III for one pair; false if undefined (coincident
// points, or the connecting line parallel to the chosen normal).
inline bool pair_features(const Eigen::Vector3d& p1, const Eigen::Vector3d& n1, const Eigen::Vector3d& p2,
                          const Eigen::Vector3d& n2, double& theta, double& alpha, double& phi) {
  Eigen::Vector3d d = p2 - p1;
  const double dist = d.norm();
  if (dist <= 0.0) return false;
  d /= dist;
  // The source is the point whose normal is closer to the connecting line, so the frame does not
  // depend on the (arbitrary) order in which the pair is met.
  const double c1 = n1.dot(d), c2 = n2.dot(d);
  const Eigen::Vector3d* u = &n1;
  const Eigen::Vector3d* nt = &n2;
  phi = c1;
  if (std::abs(c1) < std::abs(c2)) {  // acos(|c1|) > acos(|c2|)
    u = &n2;
    nt = &n1;
    d = -d;
    phi = -c2;
  }
  Eigen::Vector3d v = d.cross(*u);
  const double vn = v.norm();
  if (vn <= 1e-12) return false;
  v /= vn;
  const Eigen::Vector3d w = u->cross(v);
  alpha = v.dot(*nt);
  theta = std::atan2(w.dot(*nt), u->dot(*nt));
  return true;
}

}  // namespace

std::vector<FpfhDescriptor> compute_fpfh(const KdTree& tree, const std::vector<Eigen::Vector3d>& normals,
                                         const FpfhOptions& options) {
  if (const std::string why = options.validate(); !why.empty()) {
    throw std::invalid_argument("FpfhOptions." + why);
  }
  const std::vector<Eigen::Vector3d>& points = tree.points();
  if (normals.size() != points.size()) {
    throw std::invalid_argument("compute_fpfh: " + std::to_string(normals.size()) + " normals for " +
                                std::to_string(points.size()) + " points");
  }
  const std::size_t n = points.size();
  const std::size_t k = static_cast<std::size_t>(options.max_neighbors);
  const double r2 = options.radius * options.radius;
  const long ln = static_cast<long>(n);

  // Neighbour lists of every point (self included), found once and used by both passes.
  std::vector<std::uint32_t> nbr(n * k);
  std::vector<float> nbr_dist(n * k);  // distances [m]
  std::vector<std::uint32_t> nbr_count(n, 0);
  std::vector<FpfhDescriptor> spfh(n);
#pragma omp parallel num_threads(options.threads)
  {
    std::vector<double> d2(k);
#pragma omp for schedule(static)
    for (long il = 0; il < ln; ++il) {
      const std::size_t i = static_cast<std::size_t>(il);
      std::uint32_t* idx = nbr.data() + i * k;
      const std::size_t found = tree.knn(points[i], k, idx, d2.data(), r2);
      nbr_count[i] = static_cast<std::uint32_t>(found);
      for (std::size_t j = 0; j < found; ++j) nbr_dist[i * k + j] = static_cast<float>(std::sqrt(d2[j]));

      // SPFH (Rusu 2009 sec. IV step 1): the point against each of its neighbours.
      std::array<double, kFpfhDim> h{};
      int pairs = 0;
      if (normals[i].squaredNorm() > 0.0) {
        for (std::size_t j = 0; j < found; ++j) {
          const std::uint32_t q = idx[j];
          if (q == i || normals[q].squaredNorm() == 0.0) continue;
          double theta, alpha, phi;
          if (!pair_features(points[i], normals[i], points[q], normals[q], theta, alpha, phi)) continue;
          ++h[bin_of(theta, -kPi, kPi)];
          ++h[kFpfhBins + bin_of(alpha, -1.0, 1.0)];
          ++h[2 * kFpfhBins + bin_of(phi, -1.0, 1.0)];
          ++pairs;
        }
      }
      const double scale = pairs > 0 ? 100.0 / pairs : 0.0;
      for (int b = 0; b < kFpfhDim; ++b) spfh[i][b] = static_cast<float>(h[b] * scale);
    }
  }

  // FPFH (eq. 3): own SPFH plus the distance-weighted mean of the neighbours' SPFH, each block of
  // the weighted part renormalised to 100 so the two terms have the same scale.
  std::vector<FpfhDescriptor> fpfh(n);
#pragma omp parallel for schedule(static) num_threads(options.threads)
  for (long il = 0; il < ln; ++il) {
    const std::size_t i = static_cast<std::size_t>(il);
    FpfhDescriptor& out = fpfh[i];
    out.fill(0.0f);
    if (is_empty_descriptor(spfh[i])) continue;
    std::array<double, kFpfhDim> acc{};
    const std::uint32_t* idx = nbr.data() + i * k;
    const float* dist = nbr_dist.data() + i * k;
    for (std::uint32_t j = 0; j < nbr_count[i]; ++j) {
      if (idx[j] == i || dist[j] <= 0.0f) continue;
      const double w = 1.0 / dist[j];
      const FpfhDescriptor& s = spfh[idx[j]];
      for (int b = 0; b < kFpfhDim; ++b) acc[b] += w * s[b];
    }
    for (int blk = 0; blk < 3; ++blk) {
      double sum = 0.0;
      for (int b = 0; b < kFpfhBins; ++b) sum += acc[blk * kFpfhBins + b];
      const double scale = sum > 0.0 ? 100.0 / sum : 0.0;
      for (int b = 0; b < kFpfhBins; ++b) {
        const int m = blk * kFpfhBins + b;
        out[m] = static_cast<float>(spfh[i][m] + acc[m] * scale);
      }
    }
  }
  return fpfh;
}

}  // namespace georeg::registration
