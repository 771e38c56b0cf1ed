#pragma once
// Sensor models of the simulator: IMU, odometer and GNSS readings generated from a ReferencePath
// with the error models of trajectory/calibration/sensor_error_model.hpp, seeded and with every realised error returned as truth.
//
// IMU (Groves 2013, "Principles of GNSS, Inertial, and Multisensor Integrated Navigation Systems",
// 2nd ed., sec. 4.4 "error characteristics", eqs. 4.16/4.17, without g-dependent gyro errors):
//   omega_meas = Q( b_g(t) + (I + M_g) omega_ib^b + w_g )
//   f_meas     = Q( b_a(t) + (I + M_a) f_ib^b     + w_a )
// - omega_ib^b = omega_tb^b + C_bt omega_ie^t and f^b = C_bt (a^t + 2 omega_ie^t x v^t - g^t(r)) are
//   the exact rates of the path at the sample time (rates, not increments), so integrating the
//   error-free output with the mechanisation of trajectory/geodesy/earth_model.hpp gives the path back.
// - b(t): turn-on bias drawn once per axis (N(0, bias_sigma)), then a random walk with density
//   bias_random_walk (the in-run "bias instability" modelled as drift).
// - M = diag(scale errors) + off-diagonal cross-coupling (misalignment, small angles, not forced
//   orthogonal), each entry drawn once.
// - w: white noise of density N (ARW, VRW) sampled at rate f: sigma = N sqrt(f).
// - Q: quantisation to a step (LSB) per sample; 0 = off. Rounding each rate sample (no residual
//   carried over, which a sensor integrating increments would do).
//
// Odometer: forward speed of a point at `lever_arm_body` (w.r.t. the Earth, in body x),
//   speed_meas = Q( (1 + scale_error) v_fwd + w ).
// GNSS: antenna position r + C_tb lever_arm_body, plus white noise (sigma_h per horizontal axis,
// sigma_v vertical, in the local ENU at the antenna), plus an optional first-order Gauss-Markov
// error (Brown & Hwang 2012, "Introduction to Random Signals and Applied Kalman Filtering",
// ch. 2: the slowly varying atmosphere / multipath part of a position error), optional
// latency (fix stamped t, position of t - latency), outage intervals without fixes, and outliers.
//
// Scale convention for every simulated sensor: measured = (1 + scale_error) * true (+ bias). The
// existing trajectory::LinearErrorModel (trajectory/calibration/sensor_error_model.hpp) corrects the other way round:
// corrected = (1 + m) raw + offset, so m = 1 / (1 + scale_error) - 1 (see correction_model()).
//
// Randomness: every stream has its own std::mt19937_64, seeded from (seed, stream tag) through
// std::seed_seq, so changing one sensor's options leaves the others' noise unchanged. The engine is
// portable; std::normal_distribution is not specified bit for bit by the standard, so runs are
// reproducible for one standard library (libstdc++ here), not across libraries.

#include "trajectory/calibration/sensor_error_model.hpp"
#include "pipeline/simulation/simulate_path.hpp"
#include "trajectory/time/time_series.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace georeg::simulation {

/// Error specification of one sensor triad (three gyros or three accelerometers). Units: the
/// reading's unit u (rad/s for a gyro, m/s^2 for an accelerometer); all 1-sigma.
struct TriadErrorSpec {
  double bias_sigma = 0.0;         ///< turn-on bias [u]
  double bias_random_walk = 0.0;   ///< bias drift density [u / sqrt(s)]: sigma of b(t)-b(0) = this * sqrt(t)
  double noise_density = 0.0;      ///< white noise [u / sqrt(Hz)]: ARW [rad/s/sqrt(Hz)], VRW [m/s^2/sqrt(Hz)]
  double scale_sigma = 0.0;        ///< scale error [-] per axis
  double misalignment_sigma = 0.0; ///< cross-coupling [rad] per off-diagonal entry
  double quantisation = 0.0;       ///< output step (LSB) [u]; 0 = not quantised

  /// Throws std::invalid_argument naming `prefix`.field for a negative or non-finite value.
  void validate(const char* prefix) const;
};

/// IMU error specification, with two presets of typical grades (Groves 2013, table 4.1). Numbers (1 sigma):
///
/// | quantity              | tactical (FOG / tactical MEMS) | consumer (automotive / phone MEMS) |
/// |-----------------------|--------------------------------|------------------------------------|
/// | gyro bias             | 1 deg/h                        | 0.1 deg/s (360 deg/h)              |
/// | gyro bias random walk | 0.1 deg/h/sqrt(h)              | 20 deg/h/sqrt(h)                   |
/// | ARW                   | 0.1 deg/sqrt(h)                | 0.5 deg/sqrt(h)                    |
/// | gyro scale error      | 100 ppm                        | 3000 ppm                           |
/// | gyro misalignment     | 0.1 mrad                       | 1 mrad                             |
/// | gyro quantisation     | 1e-6 rad/s                     | 2.66e-4 rad/s (16 bit, +-500 deg/s)|
/// | accel bias            | 1 mg                           | 20 mg                              |
/// | accel bias random walk| 0.1 mg/sqrt(h)                 | 1 mg/sqrt(h)                       |
/// | VRW                   | 0.05 m/s/sqrt(h)               | 0.15 m/s/sqrt(h)                   |
/// | accel scale error     | 100 ppm                        | 3000 ppm                           |
/// | accel misalignment    | 0.1 mrad                       | 1 mrad                             |
/// | accel quantisation    | 1e-5 m/s^2                     | 2.39e-3 m/s^2 (16 bit, +-8 g)      |
///
/// (1 mg = 9.80665e-3 m/s^2; 1 deg/sqrt(h) = pi/180/60 rad/s/sqrt(Hz); 1 m/s/sqrt(h) = 1/60
/// m/s^2/sqrt(Hz).) Groves 2013 sec. 4.4 gives the ranges per grade these sit in.
struct ImuGrade {
  TriadErrorSpec gyro;   ///< rad/s units
  TriadErrorSpec accel;  ///< m/s^2 units

  static ImuGrade tactical();
  static ImuGrade consumer();
  /// No errors at all: the exact rates of the path.
  static ImuGrade ideal() { return {}; }
  void validate() const;
};

struct ImuOptions {
  ImuGrade grade = ImuGrade::tactical();
  double rate_hz = 200.0;  ///< sample rate [Hz], > 0; samples at k / rate_hz from t = 0
  void validate() const;
};

/// The realised errors of one triad (truth).
struct TriadErrors {
  /// M: scale errors on the diagonal, cross-coupling off it; measured = b + (I + M) true + w.
  Eigen::Matrix3d scale_misalignment = Eigen::Matrix3d::Zero();
  Eigen::Vector3d scale_error() const { return scale_misalignment.diagonal(); }
  trajectory::Vector3Series bias;  ///< b(t) at every sample [u]
};

struct ImuSimulation {
  trajectory::Vector3Series gyro_radps;    ///< omega_ib^b measured (FLU body axes) [rad/s]
  trajectory::Vector3Series accel_mps2;    ///< specific force f^b measured [m/s^2]
  TriadErrors gyro_errors;     ///< truth
  TriadErrors accel_errors;    ///< truth
  double rate_hz = 0.0;
};

/// Exact (error-free) IMU rates of a path state: {omega_ib^b [rad/s], f^b [m/s^2]}.
std::pair<Eigen::Vector3d, Eigen::Vector3d> ideal_imu(const trajectory::TangentFrame& frame, const PathState& state);

/// Samples the IMU at k / rate_hz for k = 0 .. floor(duration * rate_hz).
ImuSimulation simulate_imu(const ReferencePath& path, const ImuOptions& options, std::uint64_t seed);

struct OdometerOptions {
  double rate_hz = 10.0;          ///< [Hz], > 0
  double scale_error = 0.005;     ///< measured = (1 + scale_error) true [-], > -1
  double noise_sigma_mps = 0.02;  ///< white noise per sample [m/s], >= 0
  double quantisation_mps = 0.0;  ///< output step [m/s]; 0 = off
  Eigen::Vector3d lever_arm_body = Eigen::Vector3d::Zero();  ///< measuring point in body axes [m]
  void validate() const;
};

struct OdometerSimulation {
  trajectory::ScalarSeries speed_mps;       ///< measured forward speed [m/s]
  trajectory::ScalarSeries true_speed_mps;  ///< error-free forward speed at the lever arm [m/s] (truth)
  double scale_error = 0.0;     ///< truth, measured = (1 + scale_error) true
  Eigen::Vector3d lever_arm_body = Eigen::Vector3d::Zero();
  /// The trajectory::LinearErrorModel that corrects these readings (corrected = (1 + m) raw).
  trajectory::LinearErrorModel correction_model() const { return {1.0 / (1.0 + scale_error) - 1.0, 0.0}; }
};

OdometerSimulation simulate_odometer(const ReferencePath& path, const OdometerOptions& options, std::uint64_t seed);

/// A time interval [start_s, end_s) (Relative seconds).
struct TimeInterval {
  double start_s = 0.0;
  double end_s = 0.0;
  bool contains(double t) const { return t >= start_s && t < end_s; }
};

struct GnssOptions {
  double rate_hz = 1.0;         ///< [Hz], > 0; epochs at k / rate_hz
  double sigma_h_m = 0.5;       ///< white noise per horizontal axis (east, north) [m], >= 0
  double sigma_v_m = 1.0;       ///< white noise, up [m], >= 0
  double gm_sigma_h_m = 0.0;    ///< Gauss-Markov steady-state sigma per horizontal axis [m], >= 0
  double gm_sigma_v_m = 0.0;    ///< Gauss-Markov steady-state sigma, up [m], >= 0
  double gm_correlation_s = 60.0;  ///< Gauss-Markov correlation time [s], > 0
  double latency_s = 0.0;       ///< fix at stamp t holds the position of t - latency [s], >= 0
  Eigen::Vector3d lever_arm_body{0.0, 0.0, 1.5};  ///< antenna phase centre in body axes [m]
  std::vector<TimeInterval> outages;  ///< no fixes inside these intervals
  std::size_t num_outliers = 0;       ///< fixes displaced at seeded random epochs (outside outages)
  double outlier_min_m = 5.0;         ///< displacement magnitude range [m], 0 < min <= max
  double outlier_max_m = 30.0;
  void validate() const;
};

struct GnssSimulation {
  trajectory::Vector3Series antenna_t;         ///< measured antenna position in t [m]
  trajectory::Series<trajectory::Geodetic> antenna_geodetic;  ///< the same fixes as WGS 84 lat/lon/h
  trajectory::Vector3Series true_antenna_t;    ///< error-free antenna position at the fix's true time (truth)
  trajectory::Vector3Series error_t;           ///< antenna_t - true_antenna_t (white + Gauss-Markov + outlier)
  std::vector<std::size_t> outlier_indices;  ///< indices into the fix series, increasing (truth)
  std::vector<Eigen::Vector3d> outlier_offsets_t;  ///< displacement of each outlier in t [m]
  double sigma_h_m = 0.0, sigma_v_m = 0.0;  ///< the white-noise sigmas used
  double latency_s = 0.0;
  Eigen::Vector3d lever_arm_body = Eigen::Vector3d::Zero();
};

/// Fixes at k / rate_hz, from latency_s (so the true time is >= 0) to the path's end, minus the
/// outages. Throws std::invalid_argument if more outliers are asked for than fixes remain.
GnssSimulation simulate_gnss(const ReferencePath& path, const GnssOptions& options, std::uint64_t seed);

}  // namespace georeg::simulation
