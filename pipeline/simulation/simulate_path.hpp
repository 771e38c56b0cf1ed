#pragma once
// Reference trajectories for the sensor simulator (pipeline/simulation/simulate.hpp): a land vehicle driving
// a straight line, a circle, a figure eight or an urban grid, with the exact position, velocity,
// acceleration, attitude and angular rate at any time, so the simulated IMU is consistent with the
// strapdown mechanisation of trajectory/geodesy/earth_model.hpp to rounding error.
//
// Construction (why it is smooth and exact):
//  - A speed profile v(t): a stationary start (for levelling), then quintic "smootherstep" ramps
//    S(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 between speeds (S', S'' vanish at both ends), so speed,
//    acceleration and jerk are continuous; optional periodic stops. Distance s(t) = int v dt is
//    analytic.
//  - A heading profile psi(s) over distance s (ENU yaw, counter-clockwise from east), analytic:
//    straight psi' = 0; circle psi' = 1/R; figure eight psi(s) = psi_c - A cos(2 pi s / L) with
//    A = j_0,1 = 2.404826 (first zero of the Bessel function J_0, so the mean of cos/sin psi over a
//    period vanishes and the curve closes exactly on itself; minimum radius R = L / (2 pi A));
//    urban grid: straights joined by 90 deg turns with curvature kappa(u) = kappa_max sin^2(pi u/L)
//    (zero curvature and curvature rate at both ends, so lateral acceleration rises smoothly).
//  - Optional terrain: pitch gamma(s) and roll phi(s) sinusoids of small amplitude (zero at s = 0).
//  - The vehicle moves along its body x axis (FLU body: x forward, y left, z up): the velocity is
//    v u(s) with u = (cos gamma cos psi, cos gamma sin psi, sin gamma), so the non-holonomic
//    constraints (no lateral, no vertical body velocity) hold exactly in truth.
//    C_tb = Rz(psi) Ry(-gamma) Rx(phi); the position p(s) = int u ds is the only quantity found by
//    quadrature (5-point Gauss-Legendre on 1 m nodes aligned with the profile's pieces: error
//    below 1e-9 m).
//
// Frames: t is the Earth-fixed ENU tangent frame at `origin` (trajectory::TangentFrame). Heading, pitch and roll
// of the path are angles in t, not in the local level at the point; 1 km from the origin the two
// differ by 0.01 deg, which is truth either way (the truth attitude is stated in t).

#include "trajectory/geodesy/earth_model.hpp"
#include "trajectory/geodesy/geodesy.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace georeg::simulation {

enum class PathShape {
  Straight,     ///< one straight line at `heading_rad`
  Circle,       ///< counter-clockwise (left-turning) circle of `radius_m`
  FigureEight,  ///< closed figure eight, minimum radius of curvature `radius_m`
  UrbanGrid,    ///< blocks of `block_length_m`, seeded random left / right / straight at crossings
};

/// The random engine of one simulated stream: std::mt19937_64 seeded from (seed, stream) through
/// std::seed_seq, so every stream (path, IMU, odometer, GNSS noise, GNSS outliers) draws its own
/// sequence and changing one leaves the others as they were.
std::mt19937_64 simulation_engine(std::uint64_t seed, std::uint64_t stream);

namespace detail {
/// Throws std::invalid_argument "<field> = <value>: expected <expected>" (the simulator's options).
[[noreturn]] void throw_bad_option(const std::string& field, double value, const std::string& expected);
}  // namespace detail

/// "straight", "circle", "figure_eight", "urban_grid".
const char* to_string(PathShape shape);

struct PathOptions {
  PathShape shape = PathShape::Circle;
  trajectory::Geodetic origin = trajectory::Geodetic::from_degrees(48.7823, 9.1807, 300.0);  ///< start of the drive, t origin
  double duration_s = 600.0;      ///< simulated time [s], > 0
  double speed_mps = 10.0;        ///< cruise speed [m/s], > 0
  double stationary_s = 10.0;     ///< standstill at the start for levelling [s], >= 0
  double ramp_s = 8.0;            ///< duration of each speed-up and slow-down [s], > 0
  double stop_every_s = 0.0;      ///< cruise time between stops [s]; 0 = no stops
  double stop_duration_s = 10.0;  ///< standstill of each stop [s], > 0 when stops are on
  double radius_m = 50.0;         ///< circle radius; figure-eight minimum radius [m], > 0
  double block_length_m = 120.0;  ///< urban grid: crossing to crossing [m], > 2 x turn extent
  double turn_radius_m = 15.0;    ///< urban grid: minimum radius of curvature of a turn [m], > 0
  double heading_rad = 0.0;       ///< initial azimuth, clockwise from north (t-frame north) [rad]
  double pitch_amplitude_rad = 0.0;  ///< terrain pitch amplitude [rad], in [0, 0.2]
  double roll_amplitude_rad = 0.0;   ///< terrain roll amplitude [rad], in [0, 0.2]
  double terrain_wavelength_m = 200.0;  ///< pitch period over distance [m] (roll: 0.7 of it), > 0
  std::uint64_t seed = 1;         ///< urban grid turn sequence

  /// Throws std::invalid_argument naming the bad field and its value.
  void validate() const;
};

/// The exact kinematic state at one time, all in the tangent frame t unless named _b.
struct PathState {
  double t_s = 0.0;
  double distance_m = 0.0;  ///< distance travelled along the path [m]
  double speed_mps = 0.0;   ///< forward speed [m/s] (= |v_t|)
  Eigen::Vector3d p_t = Eigen::Vector3d::Zero();  ///< body origin position [m]
  Eigen::Vector3d v_t = Eigen::Vector3d::Zero();  ///< velocity w.r.t. the Earth [m/s]
  Eigen::Vector3d a_t = Eigen::Vector3d::Zero();  ///< d v_t / dt [m/s^2]
  Eigen::Quaterniond q_t_body = Eigen::Quaterniond::Identity();  ///< v_t = R(q) v_body
  Eigen::Vector3d omega_tb_b = Eigen::Vector3d::Zero();  ///< body rate w.r.t. t, in body axes [rad/s]
};

class ReferencePath {
 public:
  /// Validates `options` (std::invalid_argument naming the field) and builds the profiles.
  explicit ReferencePath(const PathOptions& options);

  const PathOptions& options() const { return options_; }
  const trajectory::TangentFrame& frame() const { return frame_; }
  double duration_s() const { return options_.duration_s; }
  /// Path length driven in [0, duration_s] [m].
  double length_m() const;

  /// The exact state at t in [0, duration_s]; throws std::invalid_argument outside.
  PathState state_at(double t_s) const;

  /// Speed profile pieces (smootherstep from v0 to v1 over [t0, t0 + T]); public for the tests.
  struct SpeedPhase {
    double t0_s, duration_s, v0_mps, v1_mps, s0_m;
  };
  /// Heading profile pieces over distance; see the header comment for the kinds.
  struct HeadingPiece {
    enum class Kind { Constant, Turn, Cosine } kind;
    double s0_m, length_m, psi0_rad;
    double a;  ///< Constant: curvature [1/m]; Turn: peak curvature (signed) [1/m]; Cosine: amplitude [rad]
    double period_m;  ///< Cosine only: period over distance [m]
  };

 private:
  double heading(double s, double& curvature) const;
  Eigen::Vector3d direction(double s) const;
  Eigen::Vector3d integrate_direction(double s0, double s1) const;

  PathOptions options_;
  trajectory::TangentFrame frame_;
  std::vector<SpeedPhase> speed_;
  std::vector<HeadingPiece> heading_;
  std::vector<double> node_s_;            ///< quadrature nodes over distance, piece ends included
  std::vector<Eigen::Vector3d> node_p_;   ///< position at each node
};

}  // namespace georeg::simulation
