#include "registration/targets/checkerboard_target.hpp"

#include "core/constants.hpp"
#include "core/options.hpp"
#include "registration/search/kdtree.hpp"
#include "registration/search/voxel_hash.hpp"

#include <Eigen/Eigenvalues>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

namespace georeg::registration {

namespace {


bool positive(double v) { return v > 0.0 && std::isfinite(v); }

void check_input(const io::PointCloud& cloud, const CheckerboardDetectionOptions& options) {
  validate_as("CheckerboardDetectionOptions", options);
  if (!cloud.has_intensity()) throw std::invalid_argument("checkerboard detection: the cloud has no intensity");
  cloud.check_consistent("checkerboard detection cloud");
}

double search_radius(const CheckerboardDetectionOptions& o) {
  return o.search_radius_m > 0.0 ? o.search_radius_m : 0.75 * o.board_side_m;
}

/// Total least squares plane (PCA) of points[idx] relative to `ref`: returns the centroid (relative)
/// and the unit normal; `rms` gets the RMS of the orthogonal residuals.
void fit_plane(const std::vector<Eigen::Vector3d>& rel, const std::vector<std::size_t>& idx, Eigen::Vector3d& centroid,
               Eigen::Vector3d& normal, double& rms) {
  centroid.setZero();
  for (const std::size_t i : idx) centroid += rel[i];
  centroid /= static_cast<double>(idx.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (const std::size_t i : idx) C += (rel[i] - centroid) * (rel[i] - centroid).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(C);
  normal = eig.eigenvectors().col(0);
  rms = std::sqrt(std::max(0.0, eig.eigenvalues()(0)) / static_cast<double>(idx.size()));
}

/// The X-junction test (Bennett & Lasenby 2014, ChESS): around a circle of `radius` pixels about
/// (qx, qy), the intensity must cross its median exactly four times, in arcs of 90 +- 40 degrees.
/// `contrast` gets the Michelson contrast (bright - dark) / (bright + dark) of the two sides in the
/// recorded intensities (image value 0 = lo, 1 = hi), so a painted mark on a grey wall scores lower
/// than black on white.
bool ring_test(const cv::Mat& image, double qx, double qy, double radius, double lo, double hi, double& contrast) {
  constexpr int kSamples = 72;
  std::array<float, kSamples> ring{};
  for (int s = 0; s < kSamples; ++s) {
    const double a = 2.0 * kPi * s / kSamples;
    cv::Mat patch;
    cv::getRectSubPix(image, cv::Size(1, 1),
                      cv::Point2f(static_cast<float>(qx + radius * std::cos(a)), static_cast<float>(qy + radius * std::sin(a))),
                      patch, CV_32F);
    ring[s] = patch.at<float>(0, 0);
  }
  std::array<float, kSamples> sorted = ring;
  std::nth_element(sorted.begin(), sorted.begin() + kSamples / 2, sorted.end());
  const float mid = sorted[kSamples / 2];
  std::vector<int> changes;
  for (int s = 0; s < kSamples; ++s)
    if ((ring[s] > mid) != (ring[(s + 1) % kSamples] > mid)) changes.push_back(s);
  contrast = 0.0;
  if (changes.size() != 4) return false;
  for (int k = 0; k < 4; ++k) {
    const int arc = (changes[(k + 1) % 4] - changes[k] + kSamples) % kSamples;
    if (arc < kSamples * 50 / 360 || arc > kSamples * 130 / 360) return false;
  }
  double bright = 0.0, dark = 0.0;
  int nb = 0, nd = 0;
  for (const float r : ring) (r > mid ? (bright += r, ++nb) : (dark += r, ++nd));
  const double bright_i = std::max(0.0, lo + bright / std::max(nb, 1) * (hi - lo));
  const double dark_i = std::max(0.0, lo + dark / std::max(nd, 1) * (hi - lo));
  contrast = (bright_i - dark_i) / std::max(1e-9, bright_i + dark_i);
  return true;
}

/// A plane through the board points, in coordinates relative to the rough position.
struct Plane {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double rms = 0.0;  // of the orthogonal residuals [m]
};

/// The points within `rho` of `approx`: their indices in `near`, their offsets from it in `rel`
/// (indexed like the cloud, set for the points found only).
void gather_near(const io::PointCloud& cloud, const Eigen::Vector3d& approx, double rho, std::vector<std::size_t>& near,
                 std::vector<Eigen::Vector3d>& rel) {
  rel.resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3d d = cloud.points[i] - approx;
    if (d.squaredNorm() <= rho * rho) near.push_back(i), rel[i] = d;
  }
}

/// RANSAC over planes through three near points, each scored on at most 2000 of them (evenly
/// strided); the engine is seeded by the options' seed and `stream`, so seeds are independent.
Plane ransac_plane(const std::vector<Eigen::Vector3d>& rel, const std::vector<std::size_t>& near,
                   const CheckerboardDetectionOptions& o, std::uint64_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(o.seed), static_cast<std::uint32_t>(o.seed >> 32),
                    static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(stream >> 32)};
  std::mt19937_64 rng(seq);
  std::uniform_int_distribution<std::size_t> pick(0, near.size() - 1);
  const std::size_t stride = std::max<std::size_t>(1, near.size() / 2000);
  Eigen::Vector3d best_n = Eigen::Vector3d::UnitZ(), best_p = Eigen::Vector3d::Zero();
  std::size_t best_score = 0;
  for (int it = 0; it < o.ransac_iterations; ++it) {
    const Eigen::Vector3d &a = rel[near[pick(rng)]], &b = rel[near[pick(rng)]], &c = rel[near[pick(rng)]];
    const Eigen::Vector3d nrm = (b - a).cross(c - a);
    if (nrm.norm() < 1e-12) continue;
    const Eigen::Vector3d nu = nrm.normalized();
    std::size_t s = 0;
    for (std::size_t k = 0; k < near.size(); k += stride) s += std::abs((rel[near[k]] - a).dot(nu)) <= o.plane_band_m;
    if (s > best_score) best_score = s, best_n = nu, best_p = a;
  }
  Plane plane;
  plane.centroid = best_p;
  plane.normal = best_n;
  return plane;
}

/// Two rounds of TLS on the near points within the plane band of `plane`; `in` gets the inliers.
/// False when fewer than min_points are in the band.
bool refine_plane(const std::vector<Eigen::Vector3d>& rel, const std::vector<std::size_t>& near,
                  const CheckerboardDetectionOptions& o, Plane& plane, std::vector<std::size_t>& in) {
  for (int round = 0; round < 2; ++round) {
    in.clear();
    for (const std::size_t i : near)
      if (std::abs((rel[i] - plane.centroid).dot(plane.normal)) <= o.plane_band_m) in.push_back(i);
    if (in.size() < o.min_points) return false;
    fit_plane(rel, in, plane.centroid, plane.normal, plane.rms);
  }
  return true;
}

/// The board image: u, v span the plane; pixel (x, y) has its centre at
/// centroid + (x px - half) u + (y px - half) v.
struct BoardImage {
  Eigen::Vector3d u, v;
  double px = 0.0;            // pixel size [m]
  int size = 0;               // pixels per side
  double half = 0.0;          // pixel 0's centre sits at -half along u and v from the centroid
  double lo = 0.0, hi = 0.0;  // recorded intensities of image values 0 and 1
  cv::Mat weight;             // blurred point count per pixel (CV_64F)
  cv::Mat image;              // normalised intensity (CV_32F)
};

/// Median nearest-neighbour spacing of (at most 500 of) the plane points.
double median_spacing(const std::vector<Eigen::Vector3d>& rel, const std::vector<std::size_t>& in) {
  std::vector<Eigen::Vector3d> plane_pts;
  plane_pts.reserve(in.size());
  for (const std::size_t i : in) plane_pts.push_back(rel[i]);
  const KdTree tree(plane_pts);
  std::vector<double> spacing;
  const std::size_t step = std::max<std::size_t>(1, in.size() / 500);
  std::array<std::uint32_t, 2> idx{};
  std::array<double, 2> sq{};
  for (std::size_t k = 0; k < plane_pts.size(); k += step)
    if (tree.knn(plane_pts[k], 2, idx.data(), sq.data()) == 2) spacing.push_back(std::sqrt(sq[1]));
  std::nth_element(spacing.begin(), spacing.begin() + spacing.size() / 2, spacing.end());
  return spacing[spacing.size() / 2];
}

/// The image's axes, pixel and size: the pixel is the options' or the point spacing, and the image
/// spans the search ball; the pixel grows when that would exceed max_image_pixels.
BoardImage image_frame(const std::vector<Eigen::Vector3d>& rel, const std::vector<std::size_t>& in,
                       const Eigen::Vector3d& normal, double rho, const CheckerboardDetectionOptions& o) {
  BoardImage img;
  const Eigen::Vector3d seed_axis =
      std::abs(normal.z()) < 0.9 ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  img.u = seed_axis.cross(normal).normalized();
  img.v = normal.cross(img.u);
  double px = o.pixel_m;
  if (px <= 0.0) px = median_spacing(rel, in);
  px = std::max(px, 2.0 * rho / (o.max_image_pixels - 1));
  img.size = std::min(2 * static_cast<int>(std::ceil(rho / px)) + 1, o.max_image_pixels);
  img.px = px;
  img.half = 0.5 * (img.size - 1) * px;
  return img;
}

/// Per pixel, the sum of the inliers' intensities and their count; `levels` gets the intensities
/// of the inliers that fall in the image.
void rasterise(const io::PointCloud& cloud, const std::vector<Eigen::Vector3d>& rel, const std::vector<std::size_t>& in,
               const Eigen::Vector3d& centroid, const BoardImage& img, cv::Mat& sum, cv::Mat& weight,
               std::vector<float>& levels) {
  const int size = img.size;
  const double px = img.px, half = img.half;
  sum = cv::Mat::zeros(size, size, CV_64F);
  weight = cv::Mat::zeros(size, size, CV_64F);
  for (const std::size_t i : in) {
    const Eigen::Vector3d d = rel[i] - centroid;
    const int x = static_cast<int>(std::lround((d.dot(img.u) + half) / px));
    const int y = static_cast<int>(std::lround((d.dot(img.v) + half) / px));
    if (x < 0 || y < 0 || x >= size || y >= size) continue;
    sum.at<double>(y, x) += cloud.intensity[i];
    weight.at<double>(y, x) += 1.0;
    levels.push_back(cloud.intensity[i]);
  }
}

/// The 5th and 95th percentile of `levels` (sorted in place).
void intensity_percentiles(std::vector<float>& levels, double& lo, double& hi) {
  std::sort(levels.begin(), levels.end());
  lo = levels[levels.size() / 20];
  hi = levels[levels.size() - 1 - levels.size() / 20];
}

/// Normalised convolution: blur(sum) / blur(weight) fills the gaps between points without
/// shifting edges; where no point is near, the mid grey (0.5) is used.
void normalised_image(const cv::Mat& sum, const cv::Mat& weight, BoardImage& img) {
  const int size = img.size;
  const double lo = img.lo, hi = img.hi;
  cv::Mat bs;
  img.image = cv::Mat(size, size, CV_32F);
  cv::GaussianBlur(sum, bs, cv::Size(0, 0), 1.0);
  cv::GaussianBlur(weight, img.weight, cv::Size(0, 0), 1.0);
  const cv::Mat& bw = img.weight;
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double w = bw.at<double>(y, x);
      img.image.at<float>(y, x) = w > 0.05 ? static_cast<float>((bs.at<double>(y, x) / w - lo) / (hi - lo)) : 0.5f;
    }
}

/// Saddle response (Ixy^2 - Ixx Iyy, positive at an X-junction) on a smoothing of about a quarter
/// square.
cv::Mat saddle_response(const cv::Mat& image, double square_px) {
  cv::Mat smooth, ixx, iyy, ixy;
  cv::GaussianBlur(image, smooth, cv::Size(0, 0), std::max(1.0, 0.25 * square_px));
  cv::Sobel(smooth, ixx, CV_32F, 2, 0, 3);
  cv::Sobel(smooth, iyy, CV_32F, 0, 2, 3);
  cv::Sobel(smooth, ixy, CV_32F, 1, 1, 3);
  return ixy.mul(ixy) - ixx.mul(iyy);
}

/// The strongest positive response at least `border` pixels inside the image, then suppressed (a
/// disc of `radius`) for the next call; false when none is left.
bool next_peak(cv::Mat& response, int size, int border, double radius, cv::Point& at) {
  double peak = 0.0;
  cv::Mat inner = response(cv::Rect(border, border, size - 2 * border, size - 2 * border));
  if (inner.empty()) return false;
  cv::minMaxLoc(inner, nullptr, &peak, nullptr, &at);
  if (!(peak > 0.0)) return false;
  at += cv::Point(border, border);
  cv::circle(response, at, static_cast<int>(std::ceil(radius)), cv::Scalar(0.0), -1);
  return true;
}

/// The sub-pixel corner near pixel `at` (a win x win search window).
cv::Point2f refine_corner(const cv::Mat& image, const cv::Point& at, int win) {
  std::vector<cv::Point2f> corner{cv::Point2f(static_cast<float>(at.x), static_cast<float>(at.y))};
  cv::cornerSubPix(image, corner, cv::Size(win, win), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  return corner[0];
}

/// The X-junction test on circles of `circle_r` and 1.6 `circle_r`; `contrast` gets the lower of
/// their contrasts.
bool x_junction_on_two_circles(const BoardImage& img, double qx, double qy, double circle_r, double& contrast) {
  contrast = 1.0;
  bool x_junction = true;
  for (const double radius : {circle_r, 1.6 * circle_r}) {
    double c = 0.0;
    x_junction = x_junction && ring_test(img.image, qx, qy, radius, img.lo, img.hi, c);
    contrast = std::min(contrast, c);
  }
  return x_junction;
}

/// Whether at least `min_fill` of the pixels within `fill_r` of (qx, qy) have a point within about
/// a pixel.
bool board_is_sampled(const BoardImage& img, double qx, double qy, double fill_r, double min_fill) {
  const int size = img.size;
  const int x0 = std::max(0, static_cast<int>(qx - fill_r)), x1 = std::min(size - 1, static_cast<int>(qx + fill_r));
  const int y0 = std::max(0, static_cast<int>(qy - fill_r)), y1 = std::min(size - 1, static_cast<int>(qy + fill_r));
  int filled = 0, total = 0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if ((x - qx) * (x - qx) + (y - qy) * (y - qy) > fill_r * fill_r) continue;
      ++total;
      filled += img.weight.at<double>(y, x) > 0.05;  // a point within about a pixel
    }
  return !(total == 0 || filled < min_fill * total);
}

/// Förstner precision of the corner: residuals g^T (x - q) of the gradient lines in the window
/// give `cov_px` [pixel^2]; false when the window does not determine it.
bool corner_covariance(const cv::Mat& image, int size, double qx, double qy, int win, Eigen::Matrix2d& cov_px) {
  cv::Mat gx, gy;
  cv::Sobel(image, gx, CV_64F, 1, 0, 3, 1.0 / 8.0);
  cv::Sobel(image, gy, CV_64F, 0, 1, 3, 1.0 / 8.0);
  Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
  double ee = 0.0;
  int m = 0;
  for (int y = static_cast<int>(qy) - win; y <= static_cast<int>(qy) + win; ++y)
    for (int x = static_cast<int>(qx) - win; x <= static_cast<int>(qx) + win; ++x) {
      if (x < 0 || y < 0 || x >= size || y >= size) continue;
      const Eigen::Vector2d g(gx.at<double>(y, x), gy.at<double>(y, x));
      A += g * g.transpose();
      const double e = g.dot(Eigen::Vector2d(x - qx, y - qy));
      ee += e * e;
      ++m;
    }
  if (m <= 2 || A.determinant() <= 0.0) return false;
  cov_px = ee / (m - 2) * A.inverse();
  return true;
}

/// A board corner found in the image.
struct Corner {
  double qx = 0.0, qy = 0.0;  // image position [pixel]
  double contrast = 0.0;
  Eigen::Matrix2d cov_px;     // [pixel^2]
};

/// Stages 3 and 4: the first of up to five saddle peaks, strongest first, that passes the
/// X-junction, contrast and sampling tests and has a determined precision.
bool find_corner(const BoardImage& img, const CheckerboardDetectionOptions& o, Corner& corner) {
  const int size = img.size;
  const double px = img.px;
  // 3. Saddle response on a smoothing of about a quarter square, strongest first.
  const double square_px = o.board_side_m / o.squares / px;
  cv::Mat response = saddle_response(img.image, square_px);
  const int win = std::max(3, static_cast<int>(std::lround(0.4 * square_px)));
  const int border = win + 2;
  const double circle_r = std::max(2.0, 0.5 * square_px);

  for (int attempt = 0; attempt < 5; ++attempt) {
    cv::Point at;
    if (!next_peak(response, size, border, circle_r, at)) break;
    const cv::Point2f refined = refine_corner(img.image, at, win);
    const double qx = refined.x, qy = refined.y;
    if (!(qx >= border && qy >= border && qx < size - border && qy < size - border)) continue;

    // 4. X-junction test on two circles, then the sampling density over the board.
    double contrast = 1.0;
    if (!x_junction_on_two_circles(img, qx, qy, circle_r, contrast) || contrast < o.min_contrast) continue;
    if (!board_is_sampled(img, qx, qy, 0.5 * o.board_side_m / px, o.min_fill)) continue;
    Eigen::Matrix2d cov_px;
    if (!corner_covariance(img.image, size, qx, qy, win, cov_px)) continue;
    corner.qx = qx;
    corner.qy = qy;
    corner.contrast = contrast;
    corner.cov_px = cov_px;
    return true;
  }
  return false;
}

/// One board measurement from the points near a rough position (coordinates relative to the rough
/// position, so the image geometry stays exact at UTM scale).
CheckerboardDetection measure(const io::PointCloud& cloud, const Eigen::Vector3d& approx,
                              const CheckerboardDetectionOptions& o, std::uint64_t stream) {
  CheckerboardDetection det;
  const double rho = search_radius(o);
  std::vector<std::size_t> near;
  std::vector<Eigen::Vector3d> rel;
  gather_near(cloud, approx, rho, near, rel);
  if (near.size() < o.min_points) {
    det.termination = "too_few_points";
    return det;
  }

  // 1. RANSAC plane, scored on at most 2000 of the points (evenly strided), then TLS refinement.
  Plane plane = ransac_plane(rel, near, o, stream);
  std::vector<std::size_t>& in = det.inliers;
  if (!refine_plane(rel, near, o, plane, in)) {
    det.termination = "too_few_points";
    return det;
  }
  const Eigen::Vector3d& centroid = plane.centroid;
  Eigen::Vector3d& normal = plane.normal;
  const double rms = plane.rms;
  if (normal.dot(o.viewpoint - approx - centroid) < 0.0) normal = -normal;
  det.normal = normal;
  det.plane_rms_m = rms;
  if (rms > o.max_plane_rms_m) {
    det.termination = "plane_rms";
    return det;
  }

  // 2. The image: u, v span the plane; pixel (x, y) has its centre at centroid + (x px - half) u + ...
  BoardImage img = image_frame(rel, in, normal, rho, o);
  det.pixel_m = img.px;
  cv::Mat sum, weight;
  std::vector<float> levels;
  rasterise(cloud, rel, in, centroid, img, sum, weight, levels);
  // Intensities scaled by the 5th..95th percentile, so contrast thresholds are unit-free.
  if (levels.size() < o.min_points) {
    det.termination = "too_few_points";
    return det;
  }
  intensity_percentiles(levels, img.lo, img.hi);
  if (!(img.hi > img.lo)) {
    det.termination = "not_a_checkerboard";
    return det;
  }
  normalised_image(sum, weight, img);

  // 3 + 4. The corner.
  Corner corner;
  if (!find_corner(img, o, corner)) {
    det.termination = "no_saddle";
    return det;
  }

  // 5. Back to 3-D on the plane.
  const double px = img.px, half = img.half, qx = corner.qx, qy = corner.qy;
  const Eigen::Vector3d &u = img.u, &v = img.v;
  Eigen::Matrix<double, 3, 2> B;
  B << u, v;
  det.centre = approx + centroid + (qx * px - half) * u + (qy * px - half) * v;
  det.covariance = px * px * B * corner.cov_px * B.transpose() +
                   (rms * rms / static_cast<double>(in.size())) * normal * normal.transpose();
  det.contrast = corner.contrast;
  det.valid = true;
  det.termination = "detected";
  return det;
}

/// The spread of the scan's intensities: 99th minus 1st percentile.
double intensity_range(const io::PointCloud& cloud) {
  const std::size_t n = cloud.size();
  std::vector<float> sorted_i(cloud.intensity);
  std::sort(sorted_i.begin(), sorted_i.end());
  return sorted_i[n - 1 - n / 100] - sorted_i[n / 100];
}

/// Edge points: those whose k neighbours (within a quarter board side) span a large share of the
/// scan's intensity range, an edge between a dark and a bright surface.
std::vector<char> edge_points(const io::PointCloud& cloud, const std::vector<Eigen::Vector3d>& rel,
                              const CheckerboardDetectionOptions& options) {
  const std::size_t n = rel.size();
  const double range = intensity_range(cloud);
  const KdTree tree(rel);
  const auto k = static_cast<std::size_t>(options.contrast_neighbors);
  const double reach = 0.25 * options.board_side_m;
  std::vector<char> edge(n, 0);
#pragma omp parallel num_threads(options.threads)
  {
    std::vector<std::uint32_t> idx(k);
    std::vector<double> sq(k);
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(n); ++i) {
      const std::size_t found = tree.knn(rel[static_cast<std::size_t>(i)], k, idx.data(), sq.data(), reach * reach);
      if (found < 3) continue;
      float lo = cloud.intensity[idx[0]], hi = lo;
      for (std::size_t j = 1; j < found; ++j) lo = std::min(lo, cloud.intensity[idx[j]]), hi = std::max(hi, cloud.intensity[idx[j]]);
      // The Michelson contrast of the X-junction test, and a step of a fair share of the scan's
      // range (so intensity noise on dark surfaces is no edge).
      const double step = double(hi) - double(lo);
      edge[static_cast<std::size_t>(i)] =
          step > options.min_contrast * range && step / std::max(1e-9, double(hi) + double(lo)) > options.min_contrast;
    }
  }
  return edge;
}

/// The mean edge point of every cell of `cell` metres holding at least four, in cloud coordinates.
std::vector<Eigen::Vector3d> edge_cell_means(const std::vector<Eigen::Vector3d>& rel, const std::vector<char>& edge,
                                             const Eigen::Vector3d& origin, double cell) {
  VoxelHash hash(1024);
  std::vector<Eigen::Vector3d> cell_sum;
  std::vector<std::size_t> cell_count;
  for (std::size_t i = 0; i < rel.size(); ++i) {
    if (!edge[i]) continue;
    bool inserted = false;
    const std::uint32_t c = hash.insert(voxel_key(rel[i], 1.0 / cell), inserted);
    if (inserted) cell_sum.emplace_back(Eigen::Vector3d::Zero()), cell_count.push_back(0);
    cell_sum[c] += rel[i];
    ++cell_count[c];
  }
  std::vector<Eigen::Vector3d> seeds;
  for (std::size_t c = 0; c < cell_sum.size(); ++c)
    if (cell_count[c] >= 4) seeds.push_back(origin + cell_sum[c] / static_cast<double>(cell_count[c]));
  return seeds;
}

/// Each seed measured, then measured again at the centre it found (the image then holds the whole
/// board, centred).
std::vector<CheckerboardDetection> measure_seeds(const io::PointCloud& cloud, const std::vector<Eigen::Vector3d>& seeds,
                                                 const CheckerboardDetectionOptions& options) {
  std::vector<CheckerboardDetection> found(seeds.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(options.threads)
  for (std::ptrdiff_t j = 0; j < static_cast<std::ptrdiff_t>(seeds.size()); ++j) {
    const auto s = static_cast<std::uint64_t>(j);
    CheckerboardDetection d = measure(cloud, seeds[static_cast<std::size_t>(j)], options, 2 * s);
    if (d.valid) d = measure(cloud, d.centre, options, 2 * s + 1);
    found[static_cast<std::size_t>(j)] = std::move(d);
  }
  return found;
}

/// The valid detections, most inliers first, each kept unless within half a board side of one kept
/// before; the rejected and duplicates counted.
void keep_distinct(std::vector<CheckerboardDetection>& found, const CheckerboardDetectionOptions& options,
                   CheckerboardDetectionResult& result) {
  std::vector<std::size_t> order;
  for (std::size_t j = 0; j < found.size(); ++j) {
    if (found[j].valid) order.push_back(j);
    else ++result.rejected;
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return found[a].inliers.size() > found[b].inliers.size(); });
  for (const std::size_t j : order) {
    const bool duplicate = std::any_of(result.boards.begin(), result.boards.end(), [&](const CheckerboardDetection& b) {
      return (b.centre - found[j].centre).norm() < 0.5 * options.board_side_m;
    });
    if (duplicate) {
      ++result.duplicates;
      continue;
    }
    result.boards.push_back(std::move(found[j]));
  }
}

}  // namespace

void CheckerboardDetectionOptions::validate() const {
  if (!positive(board_side_m)) throw std::invalid_argument("board_side_m must be > 0 [m]");
  if (squares < 2 || squares % 2 != 0) throw std::invalid_argument("squares must be even and >= 2 (the centre is where four squares meet)");
  if (!viewpoint.allFinite()) throw std::invalid_argument("viewpoint must be finite");
  if (!(search_radius_m >= 0.0) || !std::isfinite(search_radius_m)) throw std::invalid_argument("search_radius_m must be >= 0 [m]");
  if (!positive(plane_band_m)) throw std::invalid_argument("plane_band_m must be > 0 [m]");
  if (ransac_iterations < 1) throw std::invalid_argument("ransac_iterations must be >= 1");
  if (!(pixel_m >= 0.0) || !std::isfinite(pixel_m)) throw std::invalid_argument("pixel_m must be >= 0 [m]");
  if (max_image_pixels < 32) throw std::invalid_argument("max_image_pixels must be >= 32");
  if (min_points < 10) throw std::invalid_argument("min_points must be >= 10");
  if (!positive(max_plane_rms_m)) throw std::invalid_argument("max_plane_rms_m must be > 0 [m]");
  if (!(min_contrast > 0.0 && min_contrast < 1.0)) throw std::invalid_argument("min_contrast must be in (0, 1)");
  if (contrast_neighbors < 3) throw std::invalid_argument("contrast_neighbors must be >= 3");
  if (!(min_fill > 0.0 && min_fill <= 1.0)) throw std::invalid_argument("min_fill must be in (0, 1]");
  if (threads < 1) throw std::invalid_argument("threads must be >= 1");
}

CheckerboardDetection detect_checkerboard_at(const io::PointCloud& cloud, const Eigen::Vector3d& approx_centre,
                                             const CheckerboardDetectionOptions& options) {
  check_input(cloud, options);
  if (!approx_centre.allFinite()) throw std::invalid_argument("detect_checkerboard_at: approx_centre is not finite");
  return measure(cloud, approx_centre, options, 0);
}

CheckerboardDetectionResult detect_checkerboards(const io::PointCloud& cloud, const CheckerboardDetectionOptions& options) {
  check_input(cloud, options);
  const auto t0 = std::chrono::steady_clock::now();
  CheckerboardDetectionResult result;
  const std::size_t n = cloud.size();
  if (n < options.min_points) return result;

  // Rough positions: points whose k neighbours span a large share of the scan's intensity range
  // (an edge between a dark and a bright surface), averaged per cell of half a board side.
  const Eigen::Vector3d origin = cloud.points.front();
  std::vector<Eigen::Vector3d> rel(n);
  for (std::size_t i = 0; i < n; ++i) rel[i] = cloud.points[i] - origin;
  const std::vector<char> edge = edge_points(cloud, rel, options);
  const std::vector<Eigen::Vector3d> seeds = edge_cell_means(rel, edge, origin, 0.5 * options.board_side_m);
  result.candidates = seeds.size();

  std::vector<CheckerboardDetection> found = measure_seeds(cloud, seeds, options);
  keep_distinct(found, options, result);
  result.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace georeg::registration
