#include "pipeline/simulation/simulate_scanner.hpp"

#include "core/constants.hpp"
#include "pipeline/simulation/simulate_path.hpp"  // simulation_engine, detail::throw_bad_option

#include <algorithm>
#include <cmath>
#include <exception>
#include <map>
#include <random>
#include <thread>

namespace georeg::simulation {
namespace {


/// simulation_engine streams (trajectory/ uses small numbers for its sensors): one per TLS scan,
/// one per LiDAR sweep index.
constexpr std::uint64_t kTlsStream = 1000;
constexpr std::uint64_t kLidarStreamBase = std::uint64_t{1} << 20;

using detail::require_option;

/// One ray of a scan: its direction in the scanner frame, which pose it is cast from, when, ring.
struct Firing {
  Eigen::Vector3d direction;
  std::size_t pose;
  double time_s;
  std::uint16_t ring;
};

/// The cast result of one ray, before noise (kept small: a TLS scan has millions).
struct Cast {
  double range = 0.0;
  int primitive = -1;  ///< -1: no return within max range
  float cos_incidence = 0.0f;
  float reflectance = 0.0f;
};

struct ReturnModel {
  double range_noise_sigma_m, min_range_m, max_range_m, dropout_probability;
  IntensityModel intensity;
  int threads;
  bool with_ring;
};

/// Casts rays 0..n-1 (firing(i) gives each) on `threads` threads in contiguous chunks, then draws
/// noise serially in ray order, so the output does not depend on the thread count.
template <class FiringAt>
SimulatedScan run_scan(const Scene& scene, std::size_t n, const FiringAt& firing,
                       const std::vector<Eigen::Isometry3d>& poses, const ReturnModel& m, std::mt19937_64& rng) {
  std::vector<Cast> casts(n);
  auto cast_range = [&](std::size_t begin, std::size_t end) {
    SceneHit hit;
    for (std::size_t i = begin; i < end; ++i) {
      const Firing f = firing(i);
      const Eigen::Isometry3d& T = poses[f.pose];
      const Ray ray{T.translation(), T.linear() * f.direction};
      // Cast from 0, not from min_range: a surface inside min_range still blocks the ray.
      if (!scene.intersect(ray, 0.0, m.max_range_m, hit) || hit.range < m.min_range_m) continue;
      casts[i] = {hit.range, hit.primitive, static_cast<float>(std::abs(hit.normal.dot(ray.direction))),
                  static_cast<float>(hit.reflectance)};
    }
  };
  const std::size_t threads = std::max<std::size_t>(1, std::min<std::size_t>(m.threads, n / 1024 + 1));
  if (threads == 1) {
    cast_range(0, n);
  } else {
    std::vector<std::thread> pool;
    std::vector<std::exception_ptr> errors(threads);
    for (std::size_t k = 0; k < threads; ++k)
      pool.emplace_back([&, k] {
        try {
          cast_range(n * k / threads, n * (k + 1) / threads);
        } catch (...) {
          errors[k] = std::current_exception();
        }
      });
    for (auto& t : pool) t.join();
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
  }

  SimulatedScan scan;
  scan.rays = n;
  const std::size_t returns = static_cast<std::size_t>(
      std::count_if(casts.begin(), casts.end(), [](const Cast& c) { return c.primitive >= 0; }));
  io::PointCloud& cloud = scan.cloud;
  cloud.points.reserve(returns);
  cloud.intensity.reserve(returns);
  cloud.time.reserve(returns);
  if (m.with_ring) cloud.ring.reserve(returns);
  scan.truth.point_world.reserve(returns);
  scan.truth.primitive.reserve(returns);
  scan.truth.range_m.reserve(returns);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const Cast& c = casts[i];
    if (c.primitive < 0) continue;
    if (m.dropout_probability > 0.0 && uniform(rng) < m.dropout_probability) continue;
    const Firing f = firing(i);
    const double noise = m.range_noise_sigma_m > 0.0 ? m.range_noise_sigma_m * gauss(rng) : 0.0;
    double intensity = m.intensity.evaluate(c.reflectance, c.cos_incidence, c.range);
    if (m.intensity.noise_sigma > 0.0) intensity = std::max(0.0, intensity * (1.0 + m.intensity.noise_sigma * gauss(rng)));
    cloud.points.push_back((c.range + noise) * f.direction);
    cloud.intensity.push_back(static_cast<float>(intensity));
    cloud.time.push_back(f.time_s);
    if (m.with_ring) cloud.ring.push_back(f.ring);
    // The exact point, recomputed from the same ray as the cast (bit-identical to hit.point).
    const Eigen::Isometry3d& T = poses[f.pose];
    scan.truth.point_world.push_back(T.translation() + c.range * (T.linear() * f.direction));
    scan.truth.primitive.push_back(c.primitive);
    scan.truth.range_m.push_back(c.range);
  }
  scan.targets = target_truth(scene, scan.truth.primitive);
  return scan;
}

}  // namespace

void detail::require_option(bool ok, const std::string& field, double value, const std::string& expected) {
  if (!ok) detail::throw_bad_option(field, value, expected);
}

double IntensityModel::evaluate(double reflectance, double cos_incidence, double range_m) const {
  const double falloff = range_falloff_m > 0.0 ? 1.0 / (1.0 + (range_m / range_falloff_m) * (range_m / range_falloff_m)) : 1.0;
  return scale * reflectance * std::clamp(cos_incidence, 0.0, 1.0) * falloff;
}

void IntensityModel::validate(const std::string& owner) const {
  require_option(scale > 0.0 && std::isfinite(scale), owner + ".intensity.scale", scale, "> 0");
  require_option(range_falloff_m >= 0.0 && std::isfinite(range_falloff_m), owner + ".intensity.range_falloff_m",
          range_falloff_m, ">= 0 m");
  require_option(noise_sigma >= 0.0 && std::isfinite(noise_sigma), owner + ".intensity.noise_sigma", noise_sigma, ">= 0");
}

void ScanPattern::validate(const std::string& owner) const {
  require_option(!elevations_rad.empty(), owner + ".pattern.elevations_rad.size()", 0.0, "at least one row");
  for (double e : elevations_rad)
    require_option(e > -kPi / 2 && e <= kPi / 2, owner + ".pattern.elevations_rad", e, "in (-pi/2, pi/2]");
  require_option(azimuth_step_rad > 0.0 && azimuth_step_rad <= kPi, owner + ".pattern.azimuth_step_rad",
          azimuth_step_rad, "in (0, pi]");
  require_option(std::isfinite(azimuth_offset_rad), owner + ".pattern.azimuth_offset_rad", azimuth_offset_rad, "finite");
}

Eigen::Vector3d scanner_direction(double azimuth_rad, double elevation_rad) {
  const double ce = std::cos(elevation_rad);
  return {ce * std::cos(azimuth_rad), ce * std::sin(azimuth_rad), std::sin(elevation_rad)};
}

std::vector<TargetTruth> target_truth(const Scene& scene, const std::vector<int>& primitive) {
  std::map<int, std::size_t> counts;
  for (int p : primitive) ++counts[p];
  std::vector<TargetTruth> out;
  for (std::size_t i = 0; i < scene.size(); ++i) {
    const Primitive& p = scene.primitives()[i];
    if (p.target_id < 0) continue;
    TargetTruth t;
    t.id = p.target_id;
    t.surface = p.surface;
    if (const auto* s = std::get_if<Sphere>(&p.shape)) {
      t.centre = s->centre, t.radius_m = s->radius;
    } else if (const auto* r = std::get_if<Rectangle>(&p.shape)) {
      t.centre = r->centre, t.radius_m = std::max(r->half_u, r->half_v);
    } else {
      t.centre = bounds(p.shape).center();
    }
    const auto it = counts.find(static_cast<int>(i));
    t.points = it == counts.end() ? 0 : it->second;
    out.push_back(t);
  }
  return out;
}

// --- LiDAR ----------------------------------------------------------------------------------

std::vector<double> LidarOptions::hdl32e_elevations() {
  std::vector<double> e(32);
  for (int i = 0; i < 32; ++i) e[i] = (-30.67 + 1.33 * i) * kRadPerDeg;
  return e;
}

std::vector<double> LidarOptions::hdl64e_elevations() {
  std::vector<double> e(64);
  for (int i = 0; i < 32; ++i) e[i] = (-24.9 + (24.9 - 8.83) * i / 31.0) * kRadPerDeg;       // lower block
  for (int i = 0; i < 32; ++i) e[32 + i] = (-8.33 + (8.33 + 2.0) * i / 31.0) * kRadPerDeg;   // upper block
  return e;
}

LidarOptions LidarOptions::hdl32e() { return LidarOptions{}; }

LidarOptions LidarOptions::hdl64e() {
  LidarOptions o;
  o.beam_elevations_rad = hdl64e_elevations();
  o.azimuth_resolution_rad = 0.1728 * kRadPerDeg;
  o.max_range_m = 120.0;
  return o;
}

std::size_t LidarOptions::columns() const {
  return static_cast<std::size_t>(std::max(1.0, std::round(2.0 * kPi / azimuth_resolution_rad)));
}

ScanPattern LidarOptions::pattern() const {
  return {beam_elevations_rad, 2.0 * kPi / static_cast<double>(columns()), azimuth_start_rad};
}

void LidarOptions::validate() const {
  const std::string o = "LidarOptions";
  require_option(!beam_elevations_rad.empty() && beam_elevations_rad.size() <= 65535, o + ".beam_elevations_rad.size()",
          static_cast<double>(beam_elevations_rad.size()), "1 .. 65535 beams");
  for (double e : beam_elevations_rad)
    require_option(e > -kPi / 2 && e < kPi / 2, o + ".beam_elevations_rad", e, "in (-pi/2, pi/2)");
  require_option(rotation_rate_hz > 0.0 && std::isfinite(rotation_rate_hz), o + ".rotation_rate_hz", rotation_rate_hz, "> 0 Hz");
  require_option(azimuth_resolution_rad > 0.0 && azimuth_resolution_rad <= kPi, o + ".azimuth_resolution_rad",
          azimuth_resolution_rad, "in (0, pi]");
  require_option(std::isfinite(azimuth_start_rad), o + ".azimuth_start_rad", azimuth_start_rad, "finite");
  require_option(range_noise_sigma_m >= 0.0 && std::isfinite(range_noise_sigma_m), o + ".range_noise_sigma_m",
          range_noise_sigma_m, ">= 0 m");
  require_option(min_range_m >= 0.0, o + ".min_range_m", min_range_m, ">= 0 m");
  require_option(max_range_m > min_range_m && std::isfinite(max_range_m), o + ".max_range_m", max_range_m,
          "finite and > min_range_m");
  require_option(dropout_probability >= 0.0 && dropout_probability < 1.0, o + ".dropout_probability",
          dropout_probability, "in [0, 1)");
  intensity.validate(o);
  require_option(threads >= 1, o + ".threads", threads, ">= 1");
}

SimulatedScan simulate_lidar_sweep(const Scene& scene, const LidarOptions& options,
                                   const ScannerPoseAt& T_world_scanner, double t_start_s,
                                   std::uint64_t sweep_index) {
  options.validate();
  if (!T_world_scanner) throw std::invalid_argument("simulate_lidar_sweep: T_world_scanner is empty");
  const std::size_t columns = options.columns(), beams = options.beam_elevations_rad.size();
  // The column step is 2 pi / columns (not the nominal resolution) so one sweep closes on itself.
  const double step = (options.clockwise ? -1.0 : 1.0) * 2.0 * kPi / static_cast<double>(columns);
  const double column_period_s = options.sweep_duration_s() / static_cast<double>(columns);
  std::vector<Eigen::Isometry3d> poses(columns);
  std::vector<double> cos_az(columns), sin_az(columns);
  for (std::size_t c = 0; c < columns; ++c) {
    poses[c] = T_world_scanner(t_start_s + static_cast<double>(c) * column_period_s);
    const double az = options.azimuth_start_rad + static_cast<double>(c) * step;
    cos_az[c] = std::cos(az), sin_az[c] = std::sin(az);
  }
  std::vector<double> cos_el(beams), sin_el(beams);
  for (std::size_t b = 0; b < beams; ++b)
    cos_el[b] = std::cos(options.beam_elevations_rad[b]), sin_el[b] = std::sin(options.beam_elevations_rad[b]);
  auto firing = [&](std::size_t i) {
    const std::size_t c = i / beams, b = i % beams;
    return Firing{{cos_el[b] * cos_az[c], cos_el[b] * sin_az[c], sin_el[b]}, c,
                  t_start_s + static_cast<double>(c) * column_period_s, static_cast<std::uint16_t>(b)};
  };
  std::mt19937_64 rng = simulation_engine(options.seed, kLidarStreamBase + sweep_index);
  const ReturnModel model{options.range_noise_sigma_m, options.min_range_m, options.max_range_m,
                          options.dropout_probability, options.intensity, options.threads, true};
  return run_scan(scene, columns * beams, firing, poses, model, rng);
}

// --- TLS ------------------------------------------------------------------------------------

std::size_t TlsOptions::columns() const {
  return std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(azimuth_span_rad / horizontal_step_rad + 1e-9)));
}

std::size_t TlsOptions::rows() const {
  return static_cast<std::size_t>(std::floor((elevation_max_rad - elevation_min_rad) / vertical_step_rad + 1e-9)) + 1;
}

ScanPattern TlsOptions::pattern() const {
  ScanPattern p;
  p.elevations_rad.resize(rows());
  for (std::size_t r = 0; r < p.elevations_rad.size(); ++r)
    p.elevations_rad[r] = elevation_min_rad + static_cast<double>(r) * vertical_step_rad;
  p.azimuth_step_rad = horizontal_step_rad;
  p.azimuth_offset_rad = azimuth_start_rad;
  return p;
}

void TlsOptions::validate() const {
  const std::string o = "TlsOptions";
  require_option(horizontal_step_rad > 0.0 && horizontal_step_rad <= kPi, o + ".horizontal_step_rad", horizontal_step_rad,
          "in (0, pi]");
  require_option(vertical_step_rad > 0.0 && vertical_step_rad <= kPi, o + ".vertical_step_rad", vertical_step_rad,
          "in (0, pi]");
  require_option(std::isfinite(azimuth_start_rad), o + ".azimuth_start_rad", azimuth_start_rad, "finite");
  require_option(azimuth_span_rad > 0.0 && azimuth_span_rad <= 2.0 * kPi + 1e-12, o + ".azimuth_span_rad",
          azimuth_span_rad, "in (0, 2 pi]");
  require_option(elevation_min_rad >= -kPi / 2 - 1e-12, o + ".elevation_min_rad", elevation_min_rad, ">= -pi/2");
  require_option(elevation_max_rad <= kPi / 2 + 1e-12 && elevation_max_rad > elevation_min_rad, o + ".elevation_max_rad",
          elevation_max_rad, "<= pi/2 and > elevation_min_rad");
  require_option(range_noise_sigma_m >= 0.0 && std::isfinite(range_noise_sigma_m), o + ".range_noise_sigma_m",
          range_noise_sigma_m, ">= 0 m");
  require_option(min_range_m >= 0.0, o + ".min_range_m", min_range_m, ">= 0 m");
  require_option(max_range_m > min_range_m && std::isfinite(max_range_m), o + ".max_range_m", max_range_m,
          "finite and > min_range_m");
  require_option(scan_duration_s >= 0.0 && std::isfinite(scan_duration_s), o + ".scan_duration_s", scan_duration_s, ">= 0 s");
  intensity.validate(o);
  require_option(threads >= 1, o + ".threads", threads, ">= 1");
}

SimulatedScan simulate_tls_scan(const Scene& scene, const TlsOptions& options,
                                const Eigen::Isometry3d& T_world_scanner, double t_start_s) {
  options.validate();
  const ScanPattern pattern = options.pattern();
  const std::size_t columns = options.columns(), rows = pattern.elevations_rad.size();
  std::vector<Eigen::Vector3d> row_dir(rows);  // (cos e, cos e, sin e): scaled per column below
  for (std::size_t r = 0; r < rows; ++r) row_dir[r] = scanner_direction(0.0, pattern.elevations_rad[r]);
  std::vector<double> cos_az(columns), sin_az(columns);
  for (std::size_t c = 0; c < columns; ++c) {
    const double az = options.azimuth_start_rad + static_cast<double>(c) * options.horizontal_step_rad;
    cos_az[c] = std::cos(az), sin_az[c] = std::sin(az);
  }
  const double column_period_s = options.scan_duration_s / static_cast<double>(columns);
  auto firing = [&](std::size_t i) {
    const std::size_t c = i / rows, r = i % rows;
    const double ce = row_dir[r].x();
    return Firing{{ce * cos_az[c], ce * sin_az[c], row_dir[r].z()}, 0,
                  t_start_s + static_cast<double>(c) * column_period_s, static_cast<std::uint16_t>(r)};
  };
  std::mt19937_64 rng = simulation_engine(options.seed, kTlsStream);
  const ReturnModel model{options.range_noise_sigma_m, options.min_range_m, options.max_range_m, 0.0,
                          options.intensity, options.threads, false};
  return run_scan(scene, columns * rows, firing, {T_world_scanner}, model, rng);
}

}  // namespace georeg::simulation
