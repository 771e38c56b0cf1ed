#pragma once
// Detection of planar black-and-white checkerboard targets in a scan from its intensity channel.
// The measured point is the board centre where four squares meet (an even number of squares per
// side, e.g. the common 2 x 2 TLS target), a saddle point of the intensity.
//
// Per board (detect_checkerboard_at, from a rough position):
//  1. the board plane: RANSAC plane (Fischler & Bolles 1981, seeded 3-point samples) on the points
//     near the rough position, refined by total least squares (PCA) on its inliers;
//  2. an intensity image of the plane region, rendered in the plane's own (u, v) axes with pixels
//     about one point spacing wide, holes filled by normalised convolution (Knutsson & Westin 1993);
//     rendering in the plane removes the perspective of an oblique view;
//  3. the saddle point: maximum of the Hessian saddle response Ixy^2 - Ixx Iyy (negative Hessian
//     determinant; Lucchese & Mitra 2002, Chen & Zhang 2005) on the smoothed image, refined to
//     sub-pixel by cv::cornerSubPix (OpenCV; the Förstner & Gülch 1987 operator: the point that
//     minimises the squared distances to the gradient lines around it); its precision is
//     Förstner's sigma0^2 (sum g g^T)^-1 over the same window;
//  4. validation: on two circles around the saddle (0.5 and 0.8 of a square) the intensity must
//     change sides exactly four times in arcs of about 90 degrees (the X-junction test of the ChESS
//     detector, Bennett & Lasenby 2014), with enough contrast, and the board area must be densely
//     sampled (min_fill);
//  5. back-projection of the image point onto the fitted plane (3-D centre).
// detect_checkerboards() finds rough positions itself: clusters of points with a high local
// intensity contrast, each tried with detect_checkerboard_at, refined once more at the found
// centre, duplicates removed.
//
// OpenCV is used only in checkerboard_target.cpp. Determinism: each rough position draws its RANSAC
// samples from its own engine seeded by (seed, position order); positions are processed in parallel
// and merged serially, so results are identical for every thread count.

#include "io/point_cloud.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace georeg::registration {

struct CheckerboardDetectionOptions {
  double board_side_m = 0.3;      ///< board side [m], > 0
  int squares = 2;                ///< squares per side, even, >= 2
  Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();  ///< scanner origin in the cloud frame [m] (orients the normal)
  double search_radius_m = 0.0;   ///< points used around a rough position [m], >= 0; 0 = 0.75 board_side_m
  double plane_band_m = 0.01;     ///< RANSAC plane inlier band [m], > 0 (~4 sigma of the range noise)
  int ransac_iterations = 100;    ///< plane samples, >= 1
  double pixel_m = 0.0;           ///< image pixel [m], >= 0; 0 = the median point spacing on the plane
  int max_image_pixels = 400;     ///< image side cap (the pixel grows to fit), >= 32
  std::size_t min_points = 40;    ///< plane inliers a board needs, >= 10
  double max_plane_rms_m = 0.006; ///< RMS of the plane residuals accepted [m], > 0
  double min_contrast = 0.25;     ///< (bright - dark) / (bright + dark) of the X-junction test, in (0, 1)
  /// Share of the image pixels within half a board side of the centre that hold points, in (0, 1]:
  /// a board is densely sampled, while the gaps between a sparse scanner's rings render as stripes.
  double min_fill = 0.9;
  int contrast_neighbors = 10;    ///< k for the local contrast of detect_checkerboards, >= 3
  std::uint64_t seed = 1;
  int threads = 1;                ///< >= 1
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

struct CheckerboardDetection {
  bool valid = false;
  std::string termination;        ///< "detected", or why not: "too_few_points", "plane_rms", "no_saddle", "not_a_checkerboard"
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< [m], cloud frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); ///< unit plane normal, towards the viewpoint
  /// Centre covariance [m^2]: Förstner's in-plane precision of the saddle plus the plane's offset
  /// variance sigma_plane^2 / n along the normal.
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double plane_rms_m = 0.0;       ///< RMS of the plane residuals of the inliers [m]
  double pixel_m = 0.0;           ///< image pixel used [m]
  double contrast = 0.0;          ///< (bright - dark) / (bright + dark) around the centre
  std::vector<std::size_t> inliers;  ///< cloud indices of the plane points
};

struct CheckerboardDetectionResult {
  std::vector<CheckerboardDetection> boards;  ///< valid detections, by decreasing inlier count
  std::size_t candidates = 0;                 ///< rough positions tried
  std::size_t rejected = 0;                   ///< positions that gave no valid board
  std::size_t duplicates = 0;                 ///< valid detections within half a side of a stronger one
  double time_ms = 0.0;
};

/// Measures the board near `approx_centre` (within search_radius_m). The cloud needs intensity.
/// Throws std::invalid_argument for bad options or a cloud without intensity; a board not found is
/// a result with valid = false and the reason in `termination`.
CheckerboardDetection detect_checkerboard_at(const io::PointCloud& cloud, const Eigen::Vector3d& approx_centre,
                                             const CheckerboardDetectionOptions& options = {});

/// Finds every checkerboard in `cloud` (see the header comment). Throws as detect_checkerboard_at.
CheckerboardDetectionResult detect_checkerboards(const io::PointCloud& cloud,
                                                 const CheckerboardDetectionOptions& options = {});

}  // namespace georeg::registration
