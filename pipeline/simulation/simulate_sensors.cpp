#include "pipeline/simulation/simulate_sensors.hpp"

#include "core/constants.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace georeg::simulation {

namespace {

constexpr double kMilliG = 1e-3 * trajectory::kStandardGravity;  // [m/s^2]
constexpr double kSqrtHour = 60.0;                    // sqrt(3600 s)

/// simulation_engine streams (simulate_path.cpp uses 1 for the urban grid).
constexpr std::uint64_t kImuStream = 2, kOdometerStream = 3, kGnssNoiseStream = 4, kGnssOutlierStream = 5;

void require(bool ok, const std::string& field, double value, const char* expected) {
  if (!ok) detail::throw_bad_option(field, value, expected);
}
void require_non_negative(const std::string& field, double value) {
  require(std::isfinite(value) && value >= 0.0, field, value, "a finite value >= 0");
}
void require_positive(const std::string& field, double value) {
  require(std::isfinite(value) && value > 0.0, field, value, "a finite value > 0");
}

double quantise(double x, double step) { return step > 0.0 ? step * std::round(x / step) : x; }

Eigen::Vector3d normal3(std::mt19937_64& rng, std::normal_distribution<double>& n) {
  const double x = n(rng), y = n(rng), z = n(rng);  // named: argument order is unspecified
  return {x, y, z};
}

/// Uniform in [0, 1) from the top 53 bits: portable, unlike std::uniform_real_distribution.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

/// Number of samples at k / rate_hz within [0, duration_s].
std::size_t sample_count(double duration_s, double rate_hz) {
  return static_cast<std::size_t>(std::floor(duration_s * rate_hz + 1e-9)) + 1;
}

/// One triad: realised errors drawn at turn-on, then the per-sample bias walk, noise and rounding.
class TriadModel {
 public:
  TriadModel(const TriadErrorSpec& spec, double rate_hz, std::mt19937_64& rng) : spec_(spec), rate_hz_(rate_hz) {
    std::normal_distribution<double> n;
    bias_ = spec.bias_sigma * normal3(rng, n);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const double z = n(rng);
        errors_.scale_misalignment(r, c) = z * (r == c ? spec.scale_sigma : spec.misalignment_sigma);
      }
  }

  /// The reading of true value `x` at sample k; the bias walks one step before every sample but the first.
  Eigen::Vector3d measure(std::size_t k, double t_s, const Eigen::Vector3d& x, std::mt19937_64& rng) {
    std::normal_distribution<double> n;
    const Eigen::Vector3d walk = normal3(rng, n), noise = normal3(rng, n);  // drawn always: streams stay aligned
    if (k > 0) bias_ += spec_.bias_random_walk * std::sqrt(1.0 / rate_hz_) * walk;
    errors_.bias.push_back(t_s, bias_);
    Eigen::Vector3d y = bias_ + (Eigen::Matrix3d::Identity() + errors_.scale_misalignment) * x +
                        spec_.noise_density * std::sqrt(rate_hz_) * noise;
    for (int i = 0; i < 3; ++i) y(i) = quantise(y(i), spec_.quantisation);
    return y;
  }

  TriadErrors take_errors() { return std::move(errors_); }

 private:
  TriadErrorSpec spec_;
  double rate_hz_;
  Eigen::Vector3d bias_;
  TriadErrors errors_;
};

}  // namespace

void TriadErrorSpec::validate(const char* prefix) const {
  const std::string p = std::string(prefix) + ".";
  require_non_negative(p + "bias_sigma", bias_sigma);
  require_non_negative(p + "bias_random_walk", bias_random_walk);
  require_non_negative(p + "noise_density", noise_density);
  require(std::isfinite(scale_sigma) && scale_sigma >= 0.0 && scale_sigma < 0.1, p + "scale_sigma", scale_sigma,
          "a scale error sigma in [0, 0.1)");
  require(std::isfinite(misalignment_sigma) && misalignment_sigma >= 0.0 && misalignment_sigma < 0.1,
          p + "misalignment_sigma", misalignment_sigma, "a small angle in [0, 0.1) rad");
  require_non_negative(p + "quantisation", quantisation);
}

ImuGrade ImuGrade::tactical() {
  ImuGrade g;
  g.gyro.bias_sigma = 1.0 * kRadPerDeg / 3600.0;
  g.gyro.bias_random_walk = 0.1 * kRadPerDeg / 3600.0 / kSqrtHour;
  g.gyro.noise_density = 0.1 * kRadPerDeg / kSqrtHour;
  g.gyro.scale_sigma = 100e-6;
  g.gyro.misalignment_sigma = 0.1e-3;
  g.gyro.quantisation = 1e-6;
  g.accel.bias_sigma = 1.0 * kMilliG;
  g.accel.bias_random_walk = 0.1 * kMilliG / kSqrtHour;
  g.accel.noise_density = 0.05 / kSqrtHour;
  g.accel.scale_sigma = 100e-6;
  g.accel.misalignment_sigma = 0.1e-3;
  g.accel.quantisation = 1e-5;
  return g;
}

ImuGrade ImuGrade::consumer() {
  ImuGrade g;
  g.gyro.bias_sigma = 0.1 * kRadPerDeg;
  g.gyro.bias_random_walk = 20.0 * kRadPerDeg / 3600.0 / kSqrtHour;
  g.gyro.noise_density = 0.5 * kRadPerDeg / kSqrtHour;
  g.gyro.scale_sigma = 3000e-6;
  g.gyro.misalignment_sigma = 1e-3;
  g.gyro.quantisation = 500.0 * kRadPerDeg / 32768.0;
  g.accel.bias_sigma = 20.0 * kMilliG;
  g.accel.bias_random_walk = 1.0 * kMilliG / kSqrtHour;
  g.accel.noise_density = 0.15 / kSqrtHour;
  g.accel.scale_sigma = 3000e-6;
  g.accel.misalignment_sigma = 1e-3;
  g.accel.quantisation = 8.0 * trajectory::kStandardGravity / 32768.0;
  return g;
}

void ImuGrade::validate() const {
  gyro.validate("ImuOptions.grade.gyro");
  accel.validate("ImuOptions.grade.accel");
}

void ImuOptions::validate() const {
  grade.validate();
  require_positive("ImuOptions.rate_hz", rate_hz);
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> ideal_imu(const trajectory::TangentFrame& frame, const PathState& x) {
  const Eigen::Matrix3d C_bt = x.q_t_body.toRotationMatrix().transpose();
  const Eigen::Vector3d& w_ie = frame.omega_ie();
  const Eigen::Vector3d omega_ib_b = x.omega_tb_b + C_bt * w_ie;
  const Eigen::Vector3d f_b = C_bt * (x.a_t + 2.0 * w_ie.cross(x.v_t) - frame.gravity(x.p_t));
  return {omega_ib_b, f_b};
}

ImuSimulation simulate_imu(const ReferencePath& path, const ImuOptions& options, std::uint64_t seed) {
  options.validate();
  std::mt19937_64 rng = simulation_engine(seed, kImuStream);
  TriadModel gyro(options.grade.gyro, options.rate_hz, rng);
  TriadModel accel(options.grade.accel, options.rate_hz, rng);
  ImuSimulation out;
  out.rate_hz = options.rate_hz;
  out.gyro_radps.name = "gyro";
  out.accel_mps2.name = "accel";
  const std::size_t n = sample_count(path.duration_s(), options.rate_hz);
  out.gyro_radps.reserve(n);
  out.accel_mps2.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / options.rate_hz;
    const auto [omega, f] = ideal_imu(path.frame(), path.state_at(t));
    out.gyro_radps.push_back(t, gyro.measure(k, t, omega, rng));
    out.accel_mps2.push_back(t, accel.measure(k, t, f, rng));
  }
  out.gyro_errors = gyro.take_errors();
  out.accel_errors = accel.take_errors();
  out.gyro_errors.bias.name = "gyro_bias";
  out.accel_errors.bias.name = "accel_bias";
  return out;
}

void OdometerOptions::validate() const {
  require_positive("OdometerOptions.rate_hz", rate_hz);
  require(std::isfinite(scale_error) && scale_error > -1.0, "OdometerOptions.scale_error", scale_error,
          "a finite value > -1");
  require_non_negative("OdometerOptions.noise_sigma_mps", noise_sigma_mps);
  require_non_negative("OdometerOptions.quantisation_mps", quantisation_mps);
  if (!lever_arm_body.allFinite())
    throw std::invalid_argument("OdometerOptions.lever_arm_body: expected finite components");
}

OdometerSimulation simulate_odometer(const ReferencePath& path, const OdometerOptions& options, std::uint64_t seed) {
  options.validate();
  std::mt19937_64 rng = simulation_engine(seed, kOdometerStream);
  std::normal_distribution<double> n;
  OdometerSimulation out;
  out.scale_error = options.scale_error;
  out.lever_arm_body = options.lever_arm_body;
  out.speed_mps.name = "odo_speed";
  out.true_speed_mps.name = "odo_true_speed";
  const std::size_t count = sample_count(path.duration_s(), options.rate_hz);
  for (std::size_t k = 0; k < count; ++k) {
    const double t = static_cast<double>(k) / options.rate_hz;
    const PathState x = path.state_at(t);
    // Velocity of the measuring point w.r.t. the Earth in body axes: C_bt v + omega_tb x l.
    const double v_fwd =
        (x.q_t_body.conjugate() * x.v_t + x.omega_tb_b.cross(options.lever_arm_body)).x();
    const double noise = n(rng);
    const double y = quantise((1.0 + options.scale_error) * v_fwd + options.noise_sigma_mps * noise,
                              options.quantisation_mps);
    out.speed_mps.push_back(t, Eigen::Matrix<double, 1, 1>(y));
    out.true_speed_mps.push_back(t, Eigen::Matrix<double, 1, 1>(v_fwd));
  }
  return out;
}

void GnssOptions::validate() const {
  require_positive("GnssOptions.rate_hz", rate_hz);
  require_non_negative("GnssOptions.sigma_h_m", sigma_h_m);
  require_non_negative("GnssOptions.sigma_v_m", sigma_v_m);
  require_non_negative("GnssOptions.gm_sigma_h_m", gm_sigma_h_m);
  require_non_negative("GnssOptions.gm_sigma_v_m", gm_sigma_v_m);
  require_positive("GnssOptions.gm_correlation_s", gm_correlation_s);
  require_non_negative("GnssOptions.latency_s", latency_s);
  if (!lever_arm_body.allFinite())
    throw std::invalid_argument("GnssOptions.lever_arm_body: expected finite components");
  for (std::size_t i = 0; i < outages.size(); ++i) {
    const std::string field = "GnssOptions.outages[" + std::to_string(i) + "]";
    require(std::isfinite(outages[i].start_s), field + ".start_s", outages[i].start_s, "a finite time");
    require(std::isfinite(outages[i].end_s) && outages[i].end_s > outages[i].start_s, field + ".end_s",
            outages[i].end_s, "a finite time after start_s");
  }
  if (num_outliers > 0) {
    require_positive("GnssOptions.outlier_min_m", outlier_min_m);
    require(std::isfinite(outlier_max_m) && outlier_max_m >= outlier_min_m, "GnssOptions.outlier_max_m",
            outlier_max_m, "a finite value >= outlier_min_m");
  }
}

GnssSimulation simulate_gnss(const ReferencePath& path, const GnssOptions& options, std::uint64_t seed) {
  options.validate();
  if (options.latency_s > path.duration_s())
    detail::throw_bad_option("GnssOptions.latency_s", options.latency_s, "at most the path duration");
  std::mt19937_64 rng = simulation_engine(seed, kGnssNoiseStream);
  std::normal_distribution<double> n;
  const trajectory::TangentFrame& frame = path.frame();
  GnssSimulation out;
  out.sigma_h_m = options.sigma_h_m;
  out.sigma_v_m = options.sigma_v_m;
  out.latency_s = options.latency_s;
  out.lever_arm_body = options.lever_arm_body;
  out.antenna_t.name = "gnss";
  out.antenna_geodetic.name = "gnss_geodetic";
  out.true_antenna_t.name = "gnss_true_antenna";
  out.error_t.name = "gnss_error";

  const Eigen::Vector3d white_sigma(options.sigma_h_m, options.sigma_h_m, options.sigma_v_m);
  const Eigen::Vector3d gm_sigma(options.gm_sigma_h_m, options.gm_sigma_h_m, options.gm_sigma_v_m);
  const double dt = 1.0 / options.rate_hz, phi = std::exp(-dt / options.gm_correlation_s);
  Eigen::Vector3d gm = gm_sigma.cwiseProduct(normal3(rng, n));  // stationary from the first epoch

  const auto first = static_cast<std::size_t>(std::ceil(options.latency_s * options.rate_hz - 1e-9));
  const std::size_t end = sample_count(path.duration_s(), options.rate_hz);
  for (std::size_t k = first; k < end; ++k) {
    const double t = static_cast<double>(k) / options.rate_hz;
    // The correlated error evolves through outages too (it is the atmosphere, not the receiver).
    if (k > first) gm = phi * gm + std::sqrt(1.0 - phi * phi) * gm_sigma.cwiseProduct(normal3(rng, n));
    const Eigen::Vector3d white = white_sigma.cwiseProduct(normal3(rng, n));
    if (std::any_of(options.outages.begin(), options.outages.end(), [t](const TimeInterval& o) { return o.contains(t); }))
      continue;
    const PathState x = path.state_at(std::max(0.0, t - options.latency_s));
    const Eigen::Vector3d truth = x.p_t + x.q_t_body * options.lever_arm_body;
    // Noise is specified in the local ENU at the antenna; t differs from it away from the origin.
    const Eigen::Vector3d error = frame.R_enu_t(truth).transpose() * (white + gm);
    out.true_antenna_t.push_back(t, truth);
    out.error_t.push_back(t, error);
  }

  if (options.num_outliers > out.error_t.size())
    detail::throw_bad_option("GnssOptions.num_outliers", static_cast<double>(options.num_outliers),
                             "at most the " + std::to_string(out.error_t.size()) + " fixes outside the outages");
  // Outlier epochs: a partial Fisher-Yates shuffle on their own engine (portable integer draws).
  std::mt19937_64 pick = simulation_engine(seed, kGnssOutlierStream);
  std::vector<std::size_t> order(out.error_t.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t i = 0; i < options.num_outliers; ++i)
    std::swap(order[i], order[i + pick() % (order.size() - i)]);
  out.outlier_indices.assign(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(options.num_outliers));
  std::sort(out.outlier_indices.begin(), out.outlier_indices.end());
  for (std::size_t index : out.outlier_indices) {
    // Horizontal displacement (what the horizontal w-test must catch), random direction.
    const double magnitude = options.outlier_min_m + (options.outlier_max_m - options.outlier_min_m) * uniform01(pick);
    const double azimuth = 2.0 * kPi * uniform01(pick);
    const Eigen::Vector3d enu(magnitude * std::sin(azimuth), magnitude * std::cos(azimuth), 0.0);
    const Eigen::Vector3d offset = frame.R_enu_t(out.true_antenna_t.values[index]).transpose() * enu;
    out.outlier_offsets_t.push_back(offset);
    out.error_t.values[index] += offset;
  }

  for (std::size_t i = 0; i < out.error_t.size(); ++i) {
    const Eigen::Vector3d measured = out.true_antenna_t.values[i] + out.error_t.values[i];
    out.antenna_t.push_back(out.error_t.t_s[i], measured);
    out.antenna_geodetic.push_back(out.error_t.t_s[i], frame.to_geodetic(measured));
  }
  return out;
}

}  // namespace georeg::simulation
