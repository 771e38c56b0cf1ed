#pragma once
// Automatic detection of sphere targets of known radius in a scan, and the least-squares fit of a
// sphere's centre with its precision.
//
// Detection runs in three steps:
//  1. Candidates by normal-based Hough voting (Rabbani & van den Heuvel 2005, "Efficient Hough
//     transform for automatic detection of cylinders in point clouds": a surface normal reduces the
//     Hough space to one vote per point): a point p with unit normal n (facing the scanner) on a
//     sphere of radius R votes for the centre p - R n. A sphere's votes pile up in one place while
//     a plane's votes spread as densely as the plane itself, so a vote cell is a candidate only if
//     its votes are a large share of the points within R of it (`min_vote_ratio`): a test that is
//     independent of the point density, so near planes and far spheres are told apart alike.
//  2. Per candidate, RANSAC (Fischler & Bolles 1981) over 2-point-with-normal samples (Schnabel,
//     Wahl & Klein 2007, "Efficient RANSAC for point-cloud shape detection": the centre is the
//     midpoint of the shortest segment between the two normal lines, the radius the mean distance)
//     on the points near the candidate, plus the candidate's mean vote as one more hypothesis; a
//     sample is kept only if its radius is within `ransac_radius_tolerance_m` of the known radius.
//  3. Geometric (orthogonal-distance) least squares refinement by Gauss-Newton on
//     r_i = |p_i - c| - R (Franaszek, Cheok, Saidi & Witzgall 2009, "Fitting spheres to range data
//     from 3-D imaging systems", IEEE TIM 58(10)), radius known or free, with inliers re-selected
//     around each new centre; the centre covariance is sigma0^2 N^-1 with the a posteriori variance
//     factor sigma0^2 = sum r^2 / (n - u). Candidates are rejected for too few points, a radius
//     misfit (free-radius estimate vs the known radius), residual RMS, poor coverage (inliers on a
//     small band, as where a sphere of radius R touches a pole or a plane; see SphereFit::coverage),
//     or surroundings (a surface continuing just in front of the sphere: part of a larger object).
//
// Determinism: candidates are ordered by their vote cell; each candidate draws its RANSAC samples
// from its own std::mt19937_64 seeded by (seed, candidate order), candidates are verified in
// parallel, and duplicates are removed serially afterwards: results are identical for every thread
// count.

#include "io/point_cloud.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace georeg::registration {

/// Gauss-Newton sphere fit settings (also used by detection, as SphereDetectionOptions::fit).
struct SphereFitOptions {
  double radius_m = 0.0725;          ///< known radius [m], > 0 (a common 145 mm TLS sphere)
  bool estimate_radius = false;      ///< true: radius is a fourth unknown (SphereFit::radius_m)
  double inlier_band_m = 0.008;      ///< |r_i| kept as inliers around each centre estimate [m], > 0 (~4 sigma)
  int max_iterations = 20;           ///< Gauss-Newton iterations, >= 1
  double convergence_m = 1e-7;       ///< stop when the centre step is below this [m], > 0
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// A fitted sphere. Covariances in m^2; the point set is `inliers` (indices into the cloud given).
struct SphereFit {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< [m], in the cloud frame
  double radius_m = 0.0;             ///< known radius, or the estimate (estimate_radius)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< of the centre, sigma0^2 N^-1 [m^2]
  double radius_sigma_m = 0.0;       ///< std dev of the radius estimate (estimate_radius), else 0
  double sigma0_m = 0.0;             ///< a posteriori std dev of unit weight, sqrt(sum r^2 / (n - u)) [m]
  double rms_m = 0.0;                ///< RMS of the residuals |p_i - c| - R [m]
  /// How much of the visible hemisphere the inliers cover, in [0, 1]: 2 sqrt(lambda_min) of the
  /// scatter of the inliers' unit directions from the centre, projected onto the plane normal to
  /// their mean. A uniformly seen hemisphere gives ~1; a band (pole, plane touching) gives ~0.3.
  double coverage = 0.0;
  std::vector<std::size_t> inliers;  ///< cloud indices of the points used
  int iterations = 0;
  bool converged = false;
  std::string termination;           ///< "converged", "max_iterations", "too_few_points", "singular"
};

/// Gauss-Newton fit from `initial_centre` on points[indices] (all of them are candidates; inliers
/// are those within options.inlier_band_m of the current sphere). Throws std::invalid_argument for
/// bad options; non-convergence is reported in the result.
SphereFit fit_sphere(const std::vector<Eigen::Vector3d>& points, const std::vector<std::size_t>& indices,
                     const Eigen::Vector3d& initial_centre, const SphereFitOptions& options = {});

struct SphereDetectionOptions {
  SphereFitOptions fit;                      ///< radius, free radius, inlier band, iterations
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  ///< scanner origin in the cloud frame [m] (orients normals)
  int normal_neighbors = 12;                 ///< k of the k-NN normals, >= 5
  double vote_cell_m = 0.0;                  ///< Hough cell edge [m], >= 0; 0 = radius / 3
  double min_vote_ratio = 0.3;               ///< votes near a cell / points within R + 2 cells of it, in (0, 1]
  int ransac_iterations = 64;                ///< 2-point samples per candidate, >= 1
  double ransac_radius_tolerance_m = 0.015;  ///< |sample radius - R| accepted [m], > 0
  std::size_t min_points = 30;               ///< inliers a detection needs, >= 5 (about 0.03 deg TLS spacing at 30 m)
  double max_rms_m = 0.006;                  ///< residual RMS accepted [m], > 0
  /// |free-radius estimate - R| accepted [m], > 0; the estimate's own std dev must also be below
  /// half of it (a small cap, which any curved surface fits, does not determine a radius).
  double max_radius_misfit_m = 0.005;
  double min_coverage = 0.65;                ///< SphereFit::coverage accepted, in [0, 1]
  /// Points in front of the sphere (on the viewpoint's side of the centre) between R + inlier band
  /// and 1.5 R from it, per inlier, accepted; in [0, 1]. Nothing stands just in front of a free
  /// target, while a cap-shaped part of a larger surface (a corner, a bump) continues there.
  double max_front_shell_ratio = 0.1;
  std::size_t max_candidates = 5000;         ///< strongest vote cells verified, >= 1
  std::uint64_t seed = 1;
  int threads = 1;                           ///< >= 1
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// Why candidates were not reported (each candidate counted once, at its first failed test).
struct SphereRejections {
  std::size_t too_few_points = 0;
  std::size_t not_converged = 0;
  std::size_t radius_misfit = 0;
  std::size_t rms = 0;
  std::size_t coverage = 0;
  std::size_t surroundings = 0;   ///< too many points just in front of the sphere (max_front_shell_ratio)
  std::size_t duplicate = 0;      ///< centre within one radius of a stronger detection
};

struct SphereDetectionResult {
  std::vector<SphereFit> spheres;  ///< ordered by decreasing inlier count
  std::size_t candidates = 0;      ///< vote cells verified
  SphereRejections rejected;
  double time_ms = 0.0;
};

/// Detects spheres of radius options.fit.radius_m in `cloud` (points only; normals are estimated).
/// Throws std::invalid_argument naming the bad option, or for a cloud with non-finite points.
SphereDetectionResult detect_spheres(const io::PointCloud& cloud, const SphereDetectionOptions& options = {});

}  // namespace georeg::registration
