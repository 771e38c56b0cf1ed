#include "pipeline/simulation/simulate_targets.hpp"

#include "core/constants.hpp"
#include "pipeline/simulation/simulate_path.hpp"  // simulation_engine

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>

namespace georeg::simulation {
namespace {

/// simulation_engine stream of target insertion (simulate_scanner.cpp uses 1000 and 2^20 + sweep).
constexpr std::uint64_t kInsertionStream = 1001;

using detail::require_option;

void require_reflectance(double v, const std::string& field) {
  require_option(v >= 0.0 && v <= 1.0, field, v, "in [0, 1]");
}

/// Angle wrapped to [-pi, pi).
double wrap(double a) { return a - 2.0 * kPi * std::floor((a + kPi) / (2.0 * kPi)); }

/// A target's bounding cone seen from the scanner origin.
struct Cone {
  Eigen::Vector3d axis;  ///< unit
  double half_angle;     ///< [rad]
};

/// A real point near a target, in scanner-frame angles.
struct NearPoint {
  double azimuth, elevation, range;
  std::size_t index;  ///< in the input scan
  bool kept;
};

}  // namespace

void SphereTarget::validate() const {
  const std::string o = "SphereTarget[" + std::to_string(id) + "]";
  require_option(id >= 0, o + ".id", id, ">= 0");
  require_option(centre.allFinite(), o + ".centre", centre.norm(), "finite coordinates");
  require_option(radius_m > 0.0 && std::isfinite(radius_m), o + ".radius_m", radius_m, "> 0 m");
  require_reflectance(reflectance, o + ".reflectance");
}

void CheckerboardTarget::validate() const {
  const std::string o = "CheckerboardTarget[" + std::to_string(id) + "]";
  require_option(id >= 0, o + ".id", id, ">= 0");
  require_option(centre.allFinite(), o + ".centre", centre.norm(), "finite coordinates");
  require_option(normal.allFinite() && std::abs(normal.norm() - 1.0) < 1e-9, o + ".normal", normal.norm(), "a unit vector");
  require_option(up_hint.allFinite() && up_hint.cross(normal).norm() > 1e-6 * up_hint.norm(), o + ".up_hint",
          up_hint.norm(), "a vector not parallel to normal");
  require_option(side_m > 0.0 && std::isfinite(side_m), o + ".side_m", side_m, "> 0 m");
  require_option(squares >= 1, o + ".squares", squares, ">= 1");
  require_reflectance(black_reflectance, o + ".black_reflectance");
  require_reflectance(white_reflectance, o + ".white_reflectance");
}

Primitive CheckerboardTarget::primitive() const {
  validate();
  Rectangle r;
  r.centre = centre;
  r.axis_u = up_hint.cross(normal).normalized();
  r.axis_v = normal.cross(r.axis_u);  // unit: normal and axis_u are orthonormal
  r.half_u = r.half_v = 0.5 * side_m;
  Primitive p;
  p.shape = r;
  p.surface = SurfaceClass::CheckerboardTarget;
  p.reflectance = white_reflectance;
  p.checker = CheckerPattern{side_m / squares, black_reflectance, white_reflectance};
  p.target_id = id;
  return p;
}

int add_target(Scene& scene, const SphereTarget& target) {
  target.validate();
  Primitive p;
  p.shape = Sphere{target.centre, target.radius_m};
  p.surface = SurfaceClass::SphereTarget;
  p.reflectance = target.reflectance;
  p.target_id = target.id;
  return scene.add(p);
}

int add_target(Scene& scene, const CheckerboardTarget& target) { return scene.add(target.primitive()); }

void TargetInsertionOptions::validate() const {
  const std::string o = "TargetInsertionOptions";
  pattern.validate(o);
  require_option(T_cloud_scanner.matrix().allFinite(), o + ".T_cloud_scanner", 0.0, "finite");
  require_option(range_noise_sigma_m >= 0.0 && std::isfinite(range_noise_sigma_m), o + ".range_noise_sigma_m",
          range_noise_sigma_m, ">= 0 m");
  require_option(min_range_m >= 0.0, o + ".min_range_m", min_range_m, ">= 0 m");
  require_option(max_range_m > min_range_m && std::isfinite(max_range_m), o + ".max_range_m", max_range_m,
          "finite and > min_range_m");
  require_option(occluder_footprint_rad >= 0.0 && occluder_footprint_rad < kPi, o + ".occluder_footprint_rad",
          occluder_footprint_rad, "in [0, pi)");
  intensity.validate(o);
  require_option(std::isfinite(time_s), o + ".time_s", time_s, "finite");
}

namespace {

/// The targets as a scene in the scanner frame, and their bounding cones seen from its origin.
struct ScannerTargets {
  Scene scene;
  std::vector<Cone> cones;
};

void add_cone(std::vector<Cone>& cones, const Eigen::Vector3d& c, double radius, int id) {
  const double D = c.norm();
  if (!(D > radius))
    throw std::invalid_argument("insert_targets: scanner origin inside the bounding sphere of target " +
                                std::to_string(id));
  cones.push_back({c / D, std::asin(radius / D)});
}

ScannerTargets scanner_frame_targets(const std::vector<SphereTarget>& spheres,
                                     const std::vector<CheckerboardTarget>& checkerboards,
                                     const Eigen::Isometry3d& T_scanner_cloud) {
  ScannerTargets out;
  for (const SphereTarget& s : spheres) {
    SphereTarget local = s;
    local.centre = T_scanner_cloud * s.centre;
    add_target(out.scene, local);
    add_cone(out.cones, local.centre, s.radius_m, s.id);
  }
  for (const CheckerboardTarget& b : checkerboards) {
    CheckerboardTarget local = b;
    local.centre = T_scanner_cloud * b.centre;
    local.normal = T_scanner_cloud.linear() * b.normal;
    local.up_hint = T_scanner_cloud.linear() * b.up_hint;
    add_target(out.scene, local);
    add_cone(out.cones, local.centre, b.side_m * std::sqrt(0.5), b.id);
  }
  out.scene.build();
  return out;
}

/// Each pattern row's pixel half height below and above it, and the largest pixel extent.
struct PixelRows {
  std::vector<double> half_below, half_above;
  double max_pixel;
};

/// Rows sorted by elevation: a pixel reaches half the gap to the next row on either side; the
/// outer rows mirror their one neighbour.
PixelRows pixel_rows(const ScanPattern& pat) {
  const std::size_t n_rows = pat.elevations_rad.size();
  std::vector<std::size_t> order(n_rows);
  for (std::size_t r = 0; r < n_rows; ++r) order[r] = r;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pat.elevations_rad[a] < pat.elevations_rad[b]; });
  PixelRows out{std::vector<double>(n_rows, pat.azimuth_step_rad / 2),
                std::vector<double>(n_rows, pat.azimuth_step_rad / 2), pat.azimuth_step_rad};
  std::vector<double>& half_below = out.half_below;
  std::vector<double>& half_above = out.half_above;
  for (std::size_t k = 0; k + 1 < n_rows; ++k) {
    const double gap = 0.5 * (pat.elevations_rad[order[k + 1]] - pat.elevations_rad[order[k]]);
    half_above[order[k]] = half_below[order[k + 1]] = gap;
  }
  if (n_rows > 1) half_below[order[0]] = half_above[order[0]], half_above[order[n_rows - 1]] = half_below[order[n_rows - 1]];
  for (std::size_t r = 0; r < n_rows; ++r)
    out.max_pixel = std::max({out.max_pixel, 2 * half_below[r], 2 * half_above[r]});
  return out;
}

/// Real points inside a cone (with `margin`): occluded ones go to `removed`, the others are kept
/// as possible blockers of the pattern rays. Every point not removed goes to `kept`.
std::vector<NearPoint> points_near_targets(const io::PointCloud& scan, const Eigen::Isometry3d& T_scanner_cloud,
                                           const ScannerTargets& targets, double margin, std::vector<std::size_t>& kept,
                                           std::vector<std::size_t>& removed) {
  std::vector<NearPoint> near;
  kept.reserve(scan.size());
  SceneHit hit;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d q = T_scanner_cloud * scan.points[i];
    const double r = q.norm();
    bool inside = false;
    if (r > 0.0 && std::isfinite(r)) {
      const Eigen::Vector3d u = q / r;
      for (const Cone& c : targets.cones)
        inside = inside || u.dot(c.axis) >= std::cos(std::min(kPi, c.half_angle + margin));
      if (inside) {
        const bool occluded = targets.scene.intersect(Ray{Eigen::Vector3d::Zero(), u}, 0.0, r, hit);
        near.push_back({std::atan2(u.y(), u.x()), std::asin(std::clamp(u.z(), -1.0, 1.0)), r, i, !occluded});
        if (occluded) {
          removed.push_back(i);
          continue;
        }
      }
    }
    kept.push_back(i);
  }
  return near;
}

/// Pattern rays inside the cones, each (row, column) once, in (row, column) order.
std::set<std::pair<std::size_t, long>> pattern_rays(const std::vector<Cone>& cones, const ScanPattern& pat) {
  const std::size_t n_rows = pat.elevations_rad.size();
  const long n_columns = std::max(1L, std::lround(2.0 * kPi / pat.azimuth_step_rad));
  std::set<std::pair<std::size_t, long>> rays;
  for (const Cone& c : cones) {
    const double el_c = std::asin(std::clamp(c.axis.z(), -1.0, 1.0)), az_c = std::atan2(c.axis.y(), c.axis.x());
    // Widest azimuth deviation inside a cone of half angle a about elevation e: asin(sin a / cos e).
    const bool polar = std::abs(el_c) + c.half_angle >= kPi / 2 - 1e-9;
    const double daz = polar ? kPi : std::asin(std::min(1.0, std::sin(c.half_angle) / std::cos(el_c)));
    for (std::size_t r = 0; r < n_rows; ++r) {
      if (std::abs(pat.elevations_rad[r] - el_c) > c.half_angle) continue;
      const long k0 = static_cast<long>(std::floor((az_c - daz - pat.azimuth_offset_rad) / pat.azimuth_step_rad));
      const long k1 = static_cast<long>(std::ceil((az_c + daz - pat.azimuth_offset_rad) / pat.azimuth_step_rad));
      for (long k = k0; k <= std::min(k1, k0 + n_columns - 1); ++k) rays.insert({r, ((k % n_columns) + n_columns) % n_columns});
    }
  }
  return rays;
}

/// What the real points near a pattern ray say about it: blocked by a kept point in front of the
/// target within the ray's pixel footprint, else the angularly closest near point (it lends its time).
struct RayFootprint {
  bool blocked = false;
  const NearPoint* closest = nullptr;
};

RayFootprint ray_footprint(const std::vector<NearPoint>& near, double el, double az, double half_below,
                           double half_above, double hit_range, const TargetInsertionOptions& options) {
  RayFootprint out;
  double closest_angle = kPi;
  for (const NearPoint& p : near) {
    const double de = p.elevation - el, da = wrap(p.azimuth - az);
    const double angle = std::hypot(de, da * std::cos(el));
    const bool in_footprint = options.occluder_footprint_rad > 0.0
                                  ? angle <= options.occluder_footprint_rad
                                  : de >= -half_below && de <= half_above &&
                                        std::abs(da) <= 0.5 * options.pattern.azimuth_step_rad;
    if (p.kept && p.range < hit_range && in_footprint) {
      out.blocked = true;
      return out;
    }
    if (angle < closest_angle) closest_angle = angle, out.closest = &p;
  }
  return out;
}

/// Appends the target return of pattern row `row` along `d` to out.cloud, with the attributes the
/// scan has, and its truth. Draws the range noise, then the intensity noise.
void append_target_point(const io::PointCloud& scan, const Scene& targets, std::size_t row, const Eigen::Vector3d& d,
                         const SceneHit& hit, const NearPoint* closest, const TargetInsertionOptions& options,
                         std::mt19937_64& rng, std::normal_distribution<double>& gauss, TargetInsertionResult& out) {
  io::PointCloud& cloud = out.cloud;
  const double noise = options.range_noise_sigma_m > 0.0 ? options.range_noise_sigma_m * gauss(rng) : 0.0;
  double intensity = options.intensity.evaluate(hit.reflectance, std::abs(hit.normal.dot(d)), hit.range);
  if (options.intensity.noise_sigma > 0.0)
    intensity = std::max(0.0, intensity * (1.0 + options.intensity.noise_sigma * gauss(rng)));
  cloud.points.push_back(options.T_cloud_scanner * ((hit.range + noise) * d));
  if (scan.has_intensity()) cloud.intensity.push_back(static_cast<float>(intensity));
  if (scan.has_time()) cloud.time.push_back(closest ? scan.time[closest->index] : options.time_s);
  if (scan.has_ring()) cloud.ring.push_back(static_cast<std::uint16_t>(row));
  if (scan.has_rgb()) {
    const auto grey = static_cast<std::uint8_t>(std::clamp(255.0 * intensity / options.intensity.scale, 0.0, 255.0));
    cloud.rgb.push_back({grey, grey, grey});
  }
  if (scan.has_normals()) cloud.normals.push_back(options.T_cloud_scanner.linear() * hit.normal);
  out.truth.point_world.push_back(options.T_cloud_scanner * hit.point);
  out.truth.primitive.push_back(hit.primitive);
  out.truth.range_m.push_back(hit.range);
  out.target_id.push_back(targets.primitives()[static_cast<std::size_t>(hit.primitive)].target_id);
}

}  // namespace

TargetInsertionResult insert_targets(const io::PointCloud& scan, const std::vector<SphereTarget>& spheres,
                                     const std::vector<CheckerboardTarget>& checkerboards,
                                     const TargetInsertionOptions& options) {
  options.validate();
  scan.check_consistent("insert_targets: scan");
  const Eigen::Isometry3d T_scanner_cloud = options.T_cloud_scanner.inverse();
  const ScanPattern& pat = options.pattern;
  const ScannerTargets targets = scanner_frame_targets(spheres, checkerboards, T_scanner_cloud);
  const PixelRows rows = pixel_rows(pat);
  // Blockers reach this far outside a cone.
  const double margin = std::max(rows.max_pixel, options.occluder_footprint_rad);

  TargetInsertionResult out;
  std::vector<std::size_t> kept;
  const std::vector<NearPoint> near = points_near_targets(scan, T_scanner_cloud, targets, margin, kept, out.removed);
  const std::set<std::pair<std::size_t, long>> rays = pattern_rays(targets.cones, pat);

  out.cloud = scan.select(kept);
  out.first_target_point = out.cloud.size();
  std::mt19937_64 rng = simulation_engine(options.seed, kInsertionStream);
  std::normal_distribution<double> gauss(0.0, 1.0);
  // Each pattern ray that hits a target, unless a real point in front of it blocks its footprint.
  SceneHit hit;
  for (const auto& [row, column] : rays) {
    const double el = pat.elevations_rad[row];
    const double az = pat.azimuth_offset_rad + static_cast<double>(column) * pat.azimuth_step_rad;
    const Eigen::Vector3d d = scanner_direction(az, el);
    if (!targets.scene.intersect(Ray{Eigen::Vector3d::Zero(), d}, options.min_range_m, options.max_range_m, hit)) continue;
    const RayFootprint footprint =
        ray_footprint(near, el, az, rows.half_below[row], rows.half_above[row], hit.range, options);
    if (footprint.blocked) continue;
    append_target_point(scan, targets.scene, row, d, hit, footprint.closest, options, rng, gauss, out);
  }

  // Target truth in the cloud frame: the scene's centres were in the scanner frame.
  out.targets = target_truth(targets.scene, out.truth.primitive);
  for (TargetTruth& t : out.targets) t.centre = options.T_cloud_scanner * t.centre;
  return out;
}

}  // namespace georeg::simulation
