#include "registration/targets/sphere_target.hpp"

#include "core/options.hpp"
#include "registration/preprocess/covariance.hpp"
#include "registration/search/kdtree.hpp"
#include "registration/search/voxel_hash.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace georeg::registration {

namespace {

bool positive(double v) { return v > 0.0 && std::isfinite(v); }

/// Items (points or votes) bucketed by voxel: a counting sort, so a cell's items are one
/// contiguous, index-ordered range (deterministic iteration).
struct CellGrid {
  double cell = 1.0;
  VoxelHash hash;
  std::vector<VoxelKey> keys;          // dense cell index -> key
  std::vector<std::uint32_t> start;    // dense cell index -> first item in `items` (size cells + 1)
  std::vector<std::uint32_t> items;    // item indices, cell by cell

  CellGrid(const std::vector<Eigen::Vector3d>& pts, double cell_m) : cell(cell_m), hash(pts.size() / 4 + 16) {
    const double inv = 1.0 / cell;
    std::vector<std::uint32_t> of(pts.size());
    std::vector<std::uint32_t> count;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      bool inserted = false;
      const VoxelKey k = voxel_key(pts[i], inv);
      of[i] = hash.insert(k, inserted);
      if (inserted) keys.push_back(k), count.push_back(0);
      ++count[of[i]];
    }
    start.assign(keys.size() + 1, 0);
    for (std::size_t c = 0; c < keys.size(); ++c) start[c + 1] = start[c] + count[c];
    items.resize(pts.size());
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < pts.size(); ++i) items[fill[of[i]]++] = static_cast<std::uint32_t>(i);
  }

  std::uint32_t size_of(std::uint32_t c) const { return start[c + 1] - start[c]; }

  /// Calls visit(dense cell) for every occupied cell within `reach` cells of `key` (a cube).
  template <typename Visit>
  void around(const VoxelKey& key, int reach, const Visit& visit) const {
    for (int dx = -reach; dx <= reach; ++dx)
      for (int dy = -reach; dy <= reach; ++dy)
        for (int dz = -reach; dz <= reach; ++dz) {
          const std::uint32_t c = hash.find({key.x + dx, key.y + dy, key.z + dz});
          if (c != VoxelHash::kNone) visit(c);
        }
  }

  /// Indices of the items within `radius` of `q` (exact distance test), in cell order.
  void within(const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& q, double radius,
              std::vector<std::size_t>& out) const {
    out.clear();
    const int reach = static_cast<int>(std::ceil(radius / cell));
    const double r2 = radius * radius;
    around(voxel_key(q, 1.0 / cell), reach, [&](std::uint32_t c) {
      for (std::uint32_t j = start[c]; j < start[c + 1]; ++j)
        if ((pts[items[j]] - q).squaredNorm() <= r2) out.push_back(items[j]);
    });
  }
};

/// Schnabel et al. 2007, sec. 4.2: sphere from two points with normals. The centre is the midpoint
/// of the shortest segment between the normal lines p1 + t n1 and p2 + s n2; false if the lines are
/// (nearly) parallel.
bool sphere_from_two_normals(const Eigen::Vector3d& p1, const Eigen::Vector3d& n1, const Eigen::Vector3d& p2,
                             const Eigen::Vector3d& n2, Eigen::Vector3d& centre, double& radius, double& gap) {
  const Eigen::Vector3d w = p1 - p2;
  const double b = n1.dot(n2), d = n1.dot(w), e = n2.dot(w);
  const double den = 1.0 - b * b;
  if (den < 1e-4) return false;
  const double t = (b * e - d) / den, s = (e - b * d) / den;
  const Eigen::Vector3d q1 = p1 + t * n1, q2 = p2 + s * n2;
  centre = 0.5 * (q1 + q2);
  gap = (q1 - q2).norm();
  radius = 0.5 * ((p1 - centre).norm() + (p2 - centre).norm());
  return true;
}

/// splitmix64 (Steele et al. 2014): decorrelates the per-candidate RANSAC seeds.
std::uint64_t mix_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

enum class Verdict { Accepted, TooFewPoints, NotConverged, RadiusMisfit, Rms, Coverage, Surroundings };

/// Normal equations of the current inlier set (Franaszek et al. 2009, eq. 7:
/// J_i = [-(p_i - c)^T / |p_i - c|, -1]), with the centre relative to the initial one.
struct SphereNormalEquations {
  SphereNormalEquations(const std::vector<Eigen::Vector3d>& points, const std::vector<std::size_t>& indices,
                        const Eigen::Vector3d& initial_centre, int unknowns, double band)
      : points(points), indices(indices), initial_centre(initial_centre), u(unknowns), band(band) {}

  /// Rebuilds N, g and ss at centre offset c and radius R; `inliers` gets the points within the band.
  void build(const Eigen::Vector3d& c, double R, std::vector<std::size_t>& inliers) {
    N.setZero();
    g.setZero();
    ss = 0.0;
    inliers.clear();
    for (const std::size_t i : indices) {
      const Eigen::Vector3d v = points[i] - initial_centre - c;
      const double dist = v.norm();
      const double r = dist - R;
      if (std::abs(r) > band || dist < 1e-12) continue;
      Eigen::Vector4d J;
      J << -v / dist, -1.0;
      N.topLeftCorner(u, u) += J.head(u) * J.head(u).transpose();
      g.head(u) += J.head(u) * r;
      ss += r * r;
      inliers.push_back(i);
    }
  }

  const std::vector<Eigen::Vector3d>& points;
  const std::vector<std::size_t>& indices;
  const Eigen::Vector3d& initial_centre;
  int u;        // unknowns [cx, cy, cz(, R)]
  double band;  // inlier band [m]
  Eigen::Matrix4d N;
  Eigen::Vector4d g;
  double ss = 0.0;  // sum of squared residuals of the inliers
};

/// Gauss-Newton from (c, R) until the step falls below convergence_m, the inliers run out or N is
/// singular; records the iterations, convergence and termination in `fit`.
void gauss_newton(SphereNormalEquations& eq, const SphereFitOptions& options, Eigen::Vector3d& c, double& R,
                  SphereFit& fit) {
  const int u = eq.u;
  for (fit.iterations = 0; fit.iterations < options.max_iterations;) {
    eq.build(c, R, fit.inliers);
    if (fit.inliers.size() < static_cast<std::size_t>(u + 1)) {
      fit.termination = "too_few_points";
      break;
    }
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(eq.N.topLeftCorner(u, u));
    if (lu.rank() < u) {
      fit.termination = "singular";
      break;
    }
    const Eigen::VectorXd step = -lu.solve(eq.g.head(u));
    c += step.head<3>();
    if (options.estimate_radius) R += step(3);
    ++fit.iterations;
    if (step.head<3>().norm() < options.convergence_m && (u == 3 || std::abs(step(3)) < options.convergence_m)) {
      fit.converged = true;
      fit.termination = "converged";
      break;
    }
  }
}

/// Precision at the solution: sigma0 and RMS of the inliers, covariance sigma0^2 N^-1.
void set_precision(const SphereNormalEquations& eq, bool estimate_radius, SphereFit& fit) {
  const int u = eq.u;
  const std::size_t n = fit.inliers.size();
  const double sigma0_sq = eq.ss / static_cast<double>(n - u);
  fit.sigma0_m = std::sqrt(sigma0_sq);
  fit.rms_m = std::sqrt(eq.ss / static_cast<double>(n));
  const Eigen::MatrixXd Ninv = eq.N.topLeftCorner(u, u).inverse();
  fit.covariance = sigma0_sq * Ninv.topLeftCorner<3, 3>();
  if (estimate_radius) fit.radius_sigma_m = std::sqrt(sigma0_sq * Ninv(3, 3));
}

/// Coverage: spread of the inliers' directions across the plane normal to their mean direction
/// (left as it is when the directions cancel).
void set_coverage(const std::vector<Eigen::Vector3d>& points, SphereFit& fit) {
  const std::size_t n = fit.inliers.size();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const std::size_t i : fit.inliers) mean += (points[i] - fit.centre).normalized();
  if (mean.norm() > 1e-12) {
    const Eigen::Vector3d m = mean.normalized();
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (const std::size_t i : fit.inliers) {
      const Eigen::Vector3d d = (points[i] - fit.centre).normalized();
      const Eigen::Vector3d t = d - d.dot(m) * m;
      S += t * t.transpose();
    }
    S /= static_cast<double>(n);
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(S, Eigen::EigenvaluesOnly);
    fit.coverage = std::min(1.0, 2.0 * std::sqrt(std::max(0.0, eig.eigenvalues()(1))));
  }
}

void check_finite(const io::PointCloud& cloud) {
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.points[i].allFinite()) {
      throw std::invalid_argument("detect_spheres: point " + std::to_string(i) + " is not finite");
    }
  }
}

/// A peak of the Hough votes: its cell in the vote grid, the votes in its block and their mean.
struct Candidate {
  std::uint32_t cell;
  std::uint32_t votes;
  Eigen::Vector3d seed;
};

/// Votes in the 3x3x3 cells around each cell.
std::vector<std::uint32_t> block_counts(const CellGrid& vote_grid) {
  const std::size_t cells = vote_grid.keys.size();
  std::vector<std::uint32_t> block(cells, 0);
  for (std::uint32_t c = 0; c < cells; ++c)
    vote_grid.around(vote_grid.keys[c], 1, [&](std::uint32_t o) { block[c] += vote_grid.size_of(o); });
  return block;
}

/// Whether cell c's block count is a local maximum (ties to the lower cell index).
bool is_block_maximum(const CellGrid& vote_grid, const std::vector<std::uint32_t>& block, std::uint32_t c) {
  bool is_max = true;
  vote_grid.around(vote_grid.keys[c], 1, [&](std::uint32_t o) {
    if (block[o] > block[c] || (block[o] == block[c] && o < c)) is_max = false;
  });
  return is_max;
}

/// Mean of the votes in the block around cell c.
Eigen::Vector3d block_mean(const CellGrid& vote_grid, const std::vector<Eigen::Vector3d>& votes,
                           const std::vector<std::uint32_t>& block, std::uint32_t c) {
  Eigen::Vector3d seed = Eigen::Vector3d::Zero();
  vote_grid.around(vote_grid.keys[c], 1, [&](std::uint32_t o) {
    for (std::uint32_t j = vote_grid.start[o]; j < vote_grid.start[o + 1]; ++j) seed += votes[vote_grid.items[j]];
  });
  seed /= static_cast<double>(block[c]);
  return seed;
}

/// Points in the cells whose centre lies within R + 2 cells of `seed`.
std::size_t points_around(const CellGrid& point_grid, const Eigen::Vector3d& seed, double R, double cell) {
  const int reach = static_cast<int>(std::ceil((R + 2.0 * cell) / cell));
  const double reach2 = std::pow(R + 2.0 * cell, 2);
  std::size_t near = 0;
  const VoxelKey sk = voxel_key(seed, 1.0 / cell);
  point_grid.around(sk, reach, [&](std::uint32_t o) {
    const VoxelKey& k = point_grid.keys[o];
    const Eigen::Vector3d mid((k.x + 0.5) * cell, (k.y + 0.5) * cell, (k.z + 0.5) * cell);
    if ((mid - seed).squaredNorm() <= reach2) near += point_grid.size_of(o);
  });
  return near;
}

/// Local maxima of the block counts that pass the concentration test, most votes first, at most
/// max_candidates.
std::vector<Candidate> find_candidates(const CellGrid& vote_grid, const CellGrid& point_grid,
                                       const std::vector<Eigen::Vector3d>& votes, double R, double cell,
                                       const SphereDetectionOptions& options) {
  const std::size_t cells = vote_grid.keys.size();
  const std::vector<std::uint32_t> block = block_counts(vote_grid);
  std::vector<Candidate> candidates;
  const auto min_block = static_cast<std::uint32_t>(std::max<std::size_t>(5, options.min_points / 2));
  for (std::uint32_t c = 0; c < cells; ++c) {
    if (block[c] < min_block) continue;
    if (!is_block_maximum(vote_grid, block, c)) continue;
    const Eigen::Vector3d seed = block_mean(vote_grid, votes, block, c);
    // Density-free concentration test: a sphere's votes are most of the points within R of its
    // centre; a plane's votes near any cell are a small share of the plane points there.
    const std::size_t near = points_around(point_grid, seed, R, cell);
    if (near == 0 || static_cast<double>(block[c]) < options.min_vote_ratio * static_cast<double>(near)) continue;
    candidates.push_back({c, block[c], seed});
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.votes > b.votes; });
  if (candidates.size() > options.max_candidates) candidates.resize(options.max_candidates);
  return candidates;
}

/// What every candidate's fit reads (shared, read-only, by the threads).
struct SphereSearch {
  const std::vector<Eigen::Vector3d>& pts;  // relative to `origin`
  const std::vector<Eigen::Vector3d>& normals;
  const CellGrid& vote_grid;
  const CellGrid& point_grid;
  const SphereDetectionOptions& options;
  const Eigen::Vector3d& origin;
  double R, cell, band;
  SphereFitOptions free_radius;  // options.fit with the radius estimated
};

/// The votes of the 3x3x3 block around `cell`.
void block_voters(const CellGrid& vote_grid, std::uint32_t cell, std::vector<std::uint32_t>& voters) {
  voters.clear();
  vote_grid.around(vote_grid.keys[cell], 1, [&](std::uint32_t o) {
    for (std::uint32_t k = vote_grid.start[o]; k < vote_grid.start[o + 1]; ++k) voters.push_back(vote_grid.items[k]);
  });
}

/// Points of `hood` within the inlier band of the sphere of radius R about `centre`.
std::size_t shell_count(const SphereSearch& s, const std::vector<std::size_t>& hood, const Eigen::Vector3d& centre) {
  std::size_t count = 0;
  for (const std::size_t i : hood) count += std::abs((s.pts[i] - centre).norm() - s.R) <= s.band;
  return count;
}

/// RANSAC over centres from two voters' points and normals, keeping the one with the most points
/// in the shell (the seed unless beaten); `stream` selects the candidate's own engine.
Eigen::Vector3d ransac_centre(const SphereSearch& s, const Candidate& cand, const std::vector<std::size_t>& hood,
                              const std::vector<std::uint32_t>& voters, std::uint64_t stream) {
  const SphereDetectionOptions& options = s.options;
  Eigen::Vector3d best = cand.seed;
  std::size_t best_score = shell_count(s, hood, best);
  std::mt19937_64 rng(mix_seed(options.seed, stream));
  std::uniform_int_distribution<std::size_t> pick(0, voters.size() - 1);
  for (int it = 0; it < options.ransac_iterations && voters.size() >= 2; ++it) {
    const std::size_t a = voters[pick(rng)], b = voters[pick(rng)];
    if (a == b) continue;
    Eigen::Vector3d centre;
    double radius = 0.0, gap = 0.0;
    if (!sphere_from_two_normals(s.pts[a], s.normals[a], s.pts[b], s.normals[b], centre, radius, gap)) continue;
    if (std::abs(radius - s.R) > options.ransac_radius_tolerance_m || gap > options.ransac_radius_tolerance_m) continue;
    const std::size_t score = shell_count(s, hood, centre);
    if (score > best_score) best_score = score, best = centre;
  }
  return best;
}

/// Points of `hood` beyond the inlier band but within 1.5 R of the fitted centre, on the scanner's
/// side: the surroundings a real sphere on a stand does not have.
std::size_t front_shell_count(const SphereSearch& s, const std::vector<std::size_t>& hood, const SphereFit& fit) {
  const Eigen::Vector3d w = s.options.viewpoint - s.origin - fit.centre;
  std::size_t front = 0;
  for (const std::size_t i : hood) {
    const Eigen::Vector3d d = s.pts[i] - fit.centre;
    const double dist = d.norm();
    front += dist > s.R + s.band && dist < 1.5 * s.R && d.dot(w) > 0.0;
  }
  return front;
}

/// The acceptance tests on a candidate's fit, in order; the first that fails names the verdict.
Verdict judge(const SphereSearch& s, const std::vector<std::size_t>& hood, const SphereFit& fit) {
  const SphereDetectionOptions& options = s.options;
  if (fit.inliers.size() < options.min_points) return Verdict::TooFewPoints;
  if (!fit.converged) return Verdict::NotConverged;
  // Radius misfit: the free-radius estimate on the same neighbourhood must agree with R.
  const SphereFit loose = options.fit.estimate_radius ? fit : fit_sphere(s.pts, hood, fit.centre, s.free_radius);
  const double tol = options.max_radius_misfit_m;
  if (!loose.converged || std::abs(loose.radius_m - s.R) > tol || loose.radius_sigma_m > 0.5 * tol) {
    return Verdict::RadiusMisfit;
  }
  if (fit.rms_m > options.max_rms_m) return Verdict::Rms;
  if (fit.coverage < options.min_coverage) return Verdict::Coverage;
  const std::size_t front = front_shell_count(s, hood, fit);
  if (static_cast<double>(front) > options.max_front_shell_ratio * static_cast<double>(fit.inliers.size()))
    return Verdict::Surroundings;
  return Verdict::Accepted;
}

/// RANSAC and least squares for every candidate, in parallel: its fit and the verdict on it.
void fit_candidates(const SphereSearch& s, const std::vector<Candidate>& candidates, std::vector<SphereFit>& fits,
                    std::vector<Verdict>& verdicts) {
  const double R = s.R, cell = s.cell, band = s.band;
#pragma omp parallel num_threads(s.options.threads)
  {
    std::vector<std::size_t> hood;
    std::vector<std::uint32_t> voters;
#pragma omp for schedule(dynamic, 4)
    for (std::ptrdiff_t j = 0; j < static_cast<std::ptrdiff_t>(candidates.size()); ++j) {
      const Candidate& cand = candidates[static_cast<std::size_t>(j)];
      const double radius = std::max(R + 2.0 * cell + band, 1.5 * R + cell);  // + the front shell
      s.point_grid.within(s.pts, cand.seed, radius, hood);
      block_voters(s.vote_grid, cand.cell, voters);
      const Eigen::Vector3d best = ransac_centre(s, cand, hood, voters, static_cast<std::uint64_t>(j));
      SphereFit fit = fit_sphere(s.pts, hood, best, s.options.fit);
      verdicts[static_cast<std::size_t>(j)] = judge(s, hood, fit);
      fits[static_cast<std::size_t>(j)] = std::move(fit);
    }
  }
}

/// Serial tally and duplicate removal: strongest first (inlier count, then candidate order); the
/// kept centres are shifted back by `origin`.
void tally_and_keep_distinct(const std::vector<Verdict>& verdicts, std::vector<SphereFit>& fits,
                             const Eigen::Vector3d& origin, double R, SphereDetectionResult& result) {
  std::vector<std::size_t> order;
  for (std::size_t j = 0; j < verdicts.size(); ++j) {
    switch (verdicts[j]) {
      case Verdict::Accepted: order.push_back(j); break;
      case Verdict::TooFewPoints: ++result.rejected.too_few_points; break;
      case Verdict::NotConverged: ++result.rejected.not_converged; break;
      case Verdict::RadiusMisfit: ++result.rejected.radius_misfit; break;
      case Verdict::Rms: ++result.rejected.rms; break;
      case Verdict::Coverage: ++result.rejected.coverage; break;
      case Verdict::Surroundings: ++result.rejected.surroundings; break;
    }
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return fits[a].inliers.size() > fits[b].inliers.size(); });
  for (const std::size_t j : order) {
    const bool duplicate = std::any_of(result.spheres.begin(), result.spheres.end(), [&](const SphereFit& s) {
      return (s.centre - origin - fits[j].centre).norm() < R;
    });
    if (duplicate) {
      ++result.rejected.duplicate;
      continue;
    }
    fits[j].centre += origin;
    result.spheres.push_back(std::move(fits[j]));
  }
}

}  // namespace

void SphereFitOptions::validate() const {
  if (!positive(radius_m)) throw std::invalid_argument("radius_m must be > 0 [m]");
  if (!positive(inlier_band_m)) throw std::invalid_argument("inlier_band_m must be > 0 [m]");
  if (max_iterations < 1) throw std::invalid_argument("max_iterations must be >= 1");
  if (!positive(convergence_m)) throw std::invalid_argument("convergence_m must be > 0 [m]");
}

void SphereDetectionOptions::validate() const {
  validate_as("fit", fit);
  if (!viewpoint.allFinite()) throw std::invalid_argument("viewpoint must be finite");
  if (normal_neighbors < 5) throw std::invalid_argument("normal_neighbors must be >= 5");
  if (!(vote_cell_m >= 0.0) || !std::isfinite(vote_cell_m)) throw std::invalid_argument("vote_cell_m must be >= 0 [m]");
  if (!(min_vote_ratio > 0.0 && min_vote_ratio <= 1.0)) throw std::invalid_argument("min_vote_ratio must be in (0, 1]");
  if (ransac_iterations < 1) throw std::invalid_argument("ransac_iterations must be >= 1");
  if (!positive(ransac_radius_tolerance_m)) throw std::invalid_argument("ransac_radius_tolerance_m must be > 0 [m]");
  if (min_points < 5) throw std::invalid_argument("min_points must be >= 5");
  if (!positive(max_rms_m)) throw std::invalid_argument("max_rms_m must be > 0 [m]");
  if (!positive(max_radius_misfit_m)) throw std::invalid_argument("max_radius_misfit_m must be > 0 [m]");
  if (!(min_coverage >= 0.0 && min_coverage <= 1.0)) throw std::invalid_argument("min_coverage must be in [0, 1]");
  if (!(max_front_shell_ratio >= 0.0 && max_front_shell_ratio <= 1.0)) throw std::invalid_argument("max_front_shell_ratio must be in [0, 1]");
  if (max_candidates < 1) throw std::invalid_argument("max_candidates must be >= 1");
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
}

SphereFit fit_sphere(const std::vector<Eigen::Vector3d>& points, const std::vector<std::size_t>& indices,
                     const Eigen::Vector3d& initial_centre, const SphereFitOptions& options) {
  validate_as("SphereFitOptions", options);
  // Unknowns [cx, cy, cz(, R)], relative to the initial centre so sums stay exact at UTM scale.
  const int u = options.estimate_radius ? 4 : 3;
  SphereNormalEquations eq(points, indices, initial_centre, u, options.inlier_band_m);
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  double R = options.radius_m;
  SphereFit fit;
  fit.termination = "max_iterations";
  gauss_newton(eq, options, c, R, fit);

  // Final inlier set and precision at the solution (sigma0^2 N^-1).
  if (fit.termination != "too_few_points" && fit.termination != "singular") eq.build(c, R, fit.inliers);
  const std::size_t n = fit.inliers.size();
  fit.centre = initial_centre + c;
  fit.radius_m = R;
  if (n <= static_cast<std::size_t>(u)) {
    fit.converged = false;
    if (fit.termination != "singular") fit.termination = "too_few_points";
    return fit;
  }
  set_precision(eq, options.estimate_radius, fit);
  set_coverage(points, fit);
  return fit;
}

SphereDetectionResult detect_spheres(const io::PointCloud& cloud, const SphereDetectionOptions& options) {
  validate_as("SphereDetectionOptions", options);
  const auto t0 = std::chrono::steady_clock::now();
  SphereDetectionResult result;
  const std::size_t n = cloud.size();
  if (n < options.min_points) return result;
  check_finite(cloud);
  const double R = options.fit.radius_m;
  const double cell = options.vote_cell_m > 0.0 ? options.vote_cell_m : R / 3.0;

  // Work relative to the first point: keeps 1e-9 m resolution at UTM coordinates.
  const Eigen::Vector3d origin = cloud.points.front();
  std::vector<Eigen::Vector3d> pts(n);
  for (std::size_t i = 0; i < n; ++i) pts[i] = cloud.points[i] - origin;

  const KdTree tree(pts);
  CovarianceOptions co;
  co.num_neighbors = options.normal_neighbors;
  co.threads = options.threads;
  const std::vector<Eigen::Vector3d> normals =
      normals_from_covariances(pts, estimate_covariances(pts, tree, co), options.viewpoint - origin, options.threads);

  // 1. Hough votes c = p - R n (normals face the scanner, the centre lies behind the surface).
  std::vector<Eigen::Vector3d> votes(n);
  for (std::size_t i = 0; i < n; ++i) votes[i] = pts[i] - R * normals[i];
  const CellGrid vote_grid(votes, cell), point_grid(pts, cell);
  const std::vector<Candidate> candidates = find_candidates(vote_grid, point_grid, votes, R, cell, options);
  result.candidates = candidates.size();

  // 2 + 3. RANSAC and least squares per candidate, in parallel; each candidate owns its engine.
  std::vector<SphereFit> fits(candidates.size());
  std::vector<Verdict> verdicts(candidates.size(), Verdict::TooFewPoints);
  SphereFitOptions free_radius = options.fit;
  free_radius.estimate_radius = true;
  const SphereSearch search{pts, normals, vote_grid, point_grid, options, origin, R, cell, options.fit.inlier_band_m,
                            free_radius};
  fit_candidates(search, candidates, fits, verdicts);

  tally_and_keep_distinct(verdicts, fits, origin, R, result);
  result.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace georeg::registration
