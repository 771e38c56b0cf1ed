#include "pipeline/simulation/simulate_path.hpp"

#include "core/constants.hpp"
#include "core/enum_names.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>

namespace georeg::simulation {

namespace {

/// First zero of the Bessel function J_0: the figure-eight heading amplitude that closes the curve.
constexpr double kBesselJ0Zero = 2.404825557695773;
/// Quadrature node spacing over distance [m] (see the header: error far below 1 um).
constexpr double kNodeSpacing_m = 1.0;
/// Share of crossings where the urban grid turns left / right (the rest go straight), in fifths.
constexpr unsigned kGridLeftFifths = 2, kGridRightFifths = 2;
/// simulation_engine stream of the urban grid's turn sequence.
constexpr std::uint64_t kPathStream = 1;

[[noreturn]] void bad_option(const std::string& field, double value, const std::string& expected) {
  detail::throw_bad_option("PathOptions." + field, value, expected);
}

// Smootherstep and its derivative and integral: S(0) = 0, S(1) = 1, S' and S'' vanish at 0 and 1.
double smoother(double x) { return x * x * x * (10.0 + x * (-15.0 + 6.0 * x)); }
double smoother_rate(double x) { return 30.0 * x * x * (1.0 - x) * (1.0 - x); }
double smoother_integral(double x) { return x * x * x * x * (2.5 + x * (-3.0 + x)); }

// 5-point Gauss-Legendre on [-1, 1] (Abramowitz & Stegun 25.4.30).
constexpr std::array<double, 5> kGaussX{-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                                        0.9061798459386640};
constexpr std::array<double, 5> kGaussW{0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                        0.4786286704993665, 0.2369268850561891};

template <class Result, class F>
Result gauss_legendre(double a, double b, F&& f) {
  const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
  Result sum = kGaussW[0] * f(mid + half * kGaussX[0]);
  for (std::size_t i = 1; i < kGaussX.size(); ++i) sum += kGaussW[i] * f(mid + half * kGaussX[i]);
  return half * sum;
}

// Heading change and curvature at u along a 90 deg turn of length L: kappa = a sin^2(pi u / L).
double turn_heading(double a, double L, double u) { return a * (0.5 * u - L / (4.0 * kPi) * std::sin(2.0 * kPi * u / L)); }

/// Distance from a turn's start to the crossing of its entry and exit tangents, for a turn of unit
/// length (equal on both sides, the turn being symmetric); multiply by the turn length.
double turn_extent_per_length() {
  const double a = kPi;  // peak curvature of a 90 deg turn of length 1: a L / 2 = pi / 2
  double x = 0.0;
  constexpr int kParts = 64;
  for (int i = 0; i < kParts; ++i)
    x += gauss_legendre<double>(double(i) / kParts, double(i + 1) / kParts,
                                [&](double u) { return std::cos(turn_heading(a, 1.0, u)); });
  return x;
}

}  // namespace

std::mt19937_64 simulation_engine(std::uint64_t seed, std::uint64_t stream) {
  std::seed_seq seq{seed & 0xffffffffu, seed >> 32, stream};
  return std::mt19937_64(seq);
}

namespace detail {
void throw_bad_option(const std::string& field, double value, const std::string& expected) {
  std::ostringstream text;
  text << field << " = " << value << ": expected " << expected;
  throw std::invalid_argument(text.str());
}
}  // namespace detail

namespace {
constexpr EnumName<PathShape> kPathShapeNames[] = {
    {PathShape::Straight, "straight"},
    {PathShape::Circle, "circle"},
    {PathShape::FigureEight, "figure_eight"},
    {PathShape::UrbanGrid, "urban_grid"},
};
}  // namespace

const char* to_string(PathShape value) { return enum_name(kPathShapeNames, value); }

void PathOptions::validate() const {
  auto positive = [](const char* field, double v) {
    if (!(std::isfinite(v) && v > 0.0)) bad_option(field, v, "a finite value > 0");
  };
  auto non_negative = [](const char* field, double v) {
    if (!(std::isfinite(v) && v >= 0.0)) bad_option(field, v, "a finite value >= 0");
  };
  if (!(std::isfinite(origin.lat_rad) && std::abs(origin.lat_rad) < kPi / 2.0 - 1e-6))
    bad_option("origin.lat_rad", origin.lat_rad, "a latitude inside (-pi/2, pi/2) (no pole)");
  if (!std::isfinite(origin.lon_rad)) bad_option("origin.lon_rad", origin.lon_rad, "a finite value");
  if (!std::isfinite(origin.height_m)) bad_option("origin.height_m", origin.height_m, "a finite value");
  positive("duration_s", duration_s);
  positive("speed_mps", speed_mps);
  non_negative("stationary_s", stationary_s);
  positive("ramp_s", ramp_s);
  non_negative("stop_every_s", stop_every_s);
  if (stop_every_s > 0.0) positive("stop_duration_s", stop_duration_s);
  positive("radius_m", radius_m);
  positive("block_length_m", block_length_m);
  positive("turn_radius_m", turn_radius_m);
  if (!std::isfinite(heading_rad)) bad_option("heading_rad", heading_rad, "a finite value");
  for (auto [field, v] : {std::pair{"pitch_amplitude_rad", pitch_amplitude_rad}, {"roll_amplitude_rad", roll_amplitude_rad}})
    if (!(v >= 0.0 && v <= 0.2)) bad_option(field, v, "a small angle in [0, 0.2] rad");
  positive("terrain_wavelength_m", terrain_wavelength_m);
  if (shape == PathShape::UrbanGrid) {
    const double extent = turn_extent_per_length() * kPi * turn_radius_m;
    if (block_length_m < 2.0 * extent)
      bad_option("block_length_m", block_length_m,
                 ">= " + std::to_string(2.0 * extent) + " m, twice the extent of a turn of turn_radius_m = " +
                     std::to_string(turn_radius_m) + " m");
  }
}

ReferencePath::ReferencePath(const PathOptions& options) : options_(options), frame_((options.validate(), options.origin)) {
  const PathOptions& o = options_;
  // Speed: standstill, ramp up, cruise (with optional stop cycles) until the duration is covered.
  double t = 0.0, s = 0.0;
  auto add_phase = [&](double duration, double v0, double v1) {
    speed_.push_back({t, duration, v0, v1, s});
    t += duration;
    s += 0.5 * (v0 + v1) * duration;  // the smootherstep integrates to 1/2 over [0, 1]
  };
  if (o.stationary_s > 0.0) add_phase(o.stationary_s, 0.0, 0.0);
  add_phase(o.ramp_s, 0.0, o.speed_mps);
  while (t < o.duration_s) {
    if (o.stop_every_s <= 0.0) {
      add_phase(o.duration_s - t, o.speed_mps, o.speed_mps);
      break;
    }
    add_phase(o.stop_every_s, o.speed_mps, o.speed_mps);
    add_phase(o.ramp_s, o.speed_mps, 0.0);
    add_phase(o.stop_duration_s, 0.0, 0.0);
    add_phase(o.ramp_s, 0.0, o.speed_mps);
  }
  const double total_m = state_at(o.duration_s).distance_m;  // speed profile only; no heading needed yet

  // Heading (ENU yaw, counter-clockwise from east) from the azimuth (clockwise from north).
  const double psi0 = kPi / 2.0 - o.heading_rad;
  switch (o.shape) {
    case PathShape::Straight: heading_.push_back({HeadingPiece::Kind::Constant, 0.0, total_m, psi0, 0.0, 0.0}); break;
    case PathShape::Circle:
      heading_.push_back({HeadingPiece::Kind::Constant, 0.0, total_m, psi0, 1.0 / o.radius_m, 0.0});
      break;
    case PathShape::FigureEight:
      // Starts at the crossing (zero curvature), first loop to the left.
      heading_.push_back({HeadingPiece::Kind::Cosine, 0.0, total_m, psi0 + kBesselJ0Zero, kBesselJ0Zero,
                          2.0 * kPi * kBesselJ0Zero * o.radius_m});
      break;
    case PathShape::UrbanGrid: {
      std::mt19937_64 rng = simulation_engine(o.seed, kPathStream);
      const double turn_m = kPi * o.turn_radius_m, extent_m = turn_extent_per_length() * turn_m;
      double at = 0.0, psi = psi0, straight = 0.5 * o.block_length_m - extent_m;  // start mid-block
      while (at < total_m) {
        const unsigned pick = static_cast<unsigned>(rng() % 5);  // mt19937_64 output is portable
        if (pick >= kGridLeftFifths + kGridRightFifths) {        // straight on through the crossing
          straight += o.block_length_m;
          continue;
        }
        if (straight > 0.0) heading_.push_back({HeadingPiece::Kind::Constant, at, straight, psi, 0.0, 0.0});
        at += straight;
        const double sign = pick < kGridLeftFifths ? 1.0 : -1.0;
        heading_.push_back({HeadingPiece::Kind::Turn, at, turn_m, psi, sign * kPi / turn_m, 0.0});
        at += turn_m;
        psi += sign * kPi / 2.0;
        straight = o.block_length_m - 2.0 * extent_m;
      }
      break;
    }
  }

  // Position nodes over distance, every piece end among them (the integrand is smooth between).
  node_s_.push_back(0.0);
  node_p_.push_back(Eigen::Vector3d::Zero());
  for (const HeadingPiece& piece : heading_) {
    const double end = std::min(piece.s0_m + piece.length_m, total_m);
    if (end <= piece.s0_m) break;
    const int parts = std::max(1, static_cast<int>(std::ceil((end - piece.s0_m) / kNodeSpacing_m)));
    for (int i = 1; i <= parts; ++i) {
      const double s1 = i == parts ? end : piece.s0_m + (end - piece.s0_m) * i / parts;
      node_p_.push_back(node_p_.back() + integrate_direction(node_s_.back(), s1));
      node_s_.push_back(s1);
    }
  }
}

double ReferencePath::length_m() const { return node_s_.back(); }

double ReferencePath::heading(double s, double& curvature) const {
  auto it = std::upper_bound(heading_.begin(), heading_.end(), s,
                             [](double v, const HeadingPiece& p) { return v < p.s0_m; });
  const HeadingPiece& p = *(it == heading_.begin() ? it : std::prev(it));
  const double u = s - p.s0_m;
  switch (p.kind) {
    case HeadingPiece::Kind::Constant: curvature = p.a; return p.psi0_rad + p.a * u;
    case HeadingPiece::Kind::Turn: {
      const double sn = std::sin(kPi * u / p.length_m);
      curvature = p.a * sn * sn;
      return p.psi0_rad + turn_heading(p.a, p.length_m, u);
    }
    case HeadingPiece::Kind::Cosine: {
      const double w = 2.0 * kPi / p.period_m;
      curvature = p.a * w * std::sin(w * u);
      return p.psi0_rad - p.a * std::cos(w * u);
    }
  }
  return 0.0;
}

Eigen::Vector3d ReferencePath::direction(double s) const {
  double kappa = 0.0;
  const double psi = heading(s, kappa);
  const double gamma = options_.pitch_amplitude_rad * std::sin(2.0 * kPi * s / options_.terrain_wavelength_m);
  return {std::cos(gamma) * std::cos(psi), std::cos(gamma) * std::sin(psi), std::sin(gamma)};
}

Eigen::Vector3d ReferencePath::integrate_direction(double s0, double s1) const {
  return gauss_legendre<Eigen::Vector3d>(s0, s1, [this](double s) { return direction(s); });
}

PathState ReferencePath::state_at(double t_s) const {
  const double tolerance = 1e-9 * std::max(1.0, options_.duration_s);
  if (!(t_s >= -tolerance && t_s <= options_.duration_s + tolerance))
    throw std::invalid_argument("ReferencePath::state_at: t = " + std::to_string(t_s) + " s is outside [0, " +
                                std::to_string(options_.duration_s) + "] s");
  const double t = std::clamp(t_s, 0.0, options_.duration_s);
  PathState x;
  x.t_s = t_s;

  auto phase = std::upper_bound(speed_.begin(), speed_.end(), t,
                                [](double v, const SpeedPhase& p) { return v < p.t0_s; });
  const SpeedPhase& sp = *std::prev(phase);
  const double dt = t - sp.t0_s, tau = std::min(1.0, dt / sp.duration_s), dv = sp.v1_mps - sp.v0_mps;
  x.speed_mps = sp.v0_mps + dv * smoother(tau);
  const double accel = dv * smoother_rate(tau) / sp.duration_s;
  x.distance_m = sp.s0_m + sp.v0_mps * std::min(dt, sp.duration_s) + dv * sp.duration_s * smoother_integral(tau);
  if (heading_.empty()) return x;  // during construction: speed profile only

  const double s = x.distance_m;
  double kappa = 0.0;
  const double psi = heading(s, kappa);
  const double wp = 2.0 * kPi / options_.terrain_wavelength_m, wr = wp / 0.7;
  const double gamma = options_.pitch_amplitude_rad * std::sin(wp * s);
  const double gamma_s = options_.pitch_amplitude_rad * wp * std::cos(wp * s);
  const double phi = options_.roll_amplitude_rad * std::sin(wr * s);
  const double phi_s = options_.roll_amplitude_rad * wr * std::cos(wr * s);

  auto node = std::upper_bound(node_s_.begin(), node_s_.end(), s);
  const std::size_t j = static_cast<std::size_t>(std::distance(node_s_.begin(), node)) - 1;
  x.p_t = node_p_[j] + (s > node_s_[j] ? integrate_direction(node_s_[j], s) : Eigen::Vector3d::Zero());

  const double cg = std::cos(gamma), sg = std::sin(gamma), cp = std::cos(psi), sp_ = std::sin(psi);
  const Eigen::Vector3d u(cg * cp, cg * sp_, sg);
  const Eigen::Vector3d du_ds(-sg * gamma_s * cp - cg * sp_ * kappa, -sg * gamma_s * sp_ + cg * cp * kappa, cg * gamma_s);
  x.v_t = x.speed_mps * u;
  x.a_t = accel * u + x.speed_mps * x.speed_mps * du_ds;

  // C_tb = Rz(psi) Ry(-gamma) Rx(phi): yaw, then nose-up pitch, then roll; Euler-rate kinematics.
  const Eigen::Matrix3d Ry = Eigen::AngleAxisd(-gamma, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  x.q_t_body = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) * Eigen::Quaterniond(Ry) * Eigen::Quaterniond(Rx);
  const double v = x.speed_mps;
  x.omega_tb_b = Rx.transpose() * (Ry.transpose() * Eigen::Vector3d(0.0, 0.0, kappa * v) +
                                   Eigen::Vector3d(0.0, -gamma_s * v, 0.0)) +
                 Eigen::Vector3d(phi_s * v, 0.0, 0.0);
  return x;
}

}  // namespace georeg::simulation
