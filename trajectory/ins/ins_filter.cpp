#include "trajectory/ins/ins_filter.hpp"

#include "core/constants.hpp"
#include "core/enum_names.hpp"
#include "core/options.hpp"
#include "core/so3.hpp"
#include "trajectory/poses/navigation_solution.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace georeg::trajectory {

using namespace ins;

namespace {

void require_non_negative(double value, const char* name) {
  if (!(value >= 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("ins options: ") + name + " must be finite and >= 0, got " +
                                std::to_string(value));
}

void require_positive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string("ins options: ") + name + " must be finite and > 0, got " +
                                std::to_string(value));
}

/// Which states the options let move (non-zero initial sigma). Position, velocity and attitude
/// always move.
std::array<bool, kNumStates> moving_states(const InsOptions& o) {
  std::array<bool, kNumStates> m{};
  auto set = [&](int first, int n, bool on) {
    for (int i = 0; i < n; ++i) m[first + i] = on;
  };
  set(kPos, 9, true);
  set(kGyroBias, 3, o.initial_gyro_bias_sigma > 0.0);
  set(kAccelBias, 3, o.initial_accel_bias_sigma > 0.0);
  set(kOdoScale, 1, o.initial_odometer_scale_sigma > 0.0);
  set(kLeverArm, 3, o.initial_lever_arm_sigma_m > 0.0);
  set(kGnssLatency, 1, o.initial_gnss_latency_sigma_s > 0.0);
  set(kMount, 2, o.initial_mount_sigma_rad > 0.0);
  return m;
}

/// Odometer samples averaged over windows: one update per window keeps the covariance epochs at
/// the window rate (a CAN bus at 80 Hz would otherwise set the pace of the whole filter).
struct SpeedWindow {
  double t_s, speed_mps;
  std::size_t first_index;
};

std::vector<SpeedWindow> speed_windows(const std::vector<InsInputs::Speed>& odo, double interval_s) {
  std::vector<SpeedWindow> windows;
  std::size_t i = 0;
  while (i < odo.size()) {
    const double t0 = odo[i].t_s;
    double sum_t = 0.0, sum_v = 0.0;
    std::size_t j = i;
    for (; j < odo.size() && odo[j].t_s < t0 + interval_s; ++j) {
      sum_t += odo[j].t_s;
      sum_v += odo[j].speed_mps;
    }
    const double n = static_cast<double>(j - i);
    windows.push_back({sum_t / n, sum_v / n, i});
    i = j;
  }
  return windows;
}

/// The first window at or after `t`, or odo.end().
std::vector<SpeedWindow>::const_iterator window_at_or_after(const std::vector<SpeedWindow>& odo, double t) {
  return std::lower_bound(odo.begin(), odo.end(), t, [](const SpeedWindow& w, double x) { return w.t_s < x; });
}

/// The odometer speed at `t`: linear between the windows around it, the first or last window's
/// speed outside their span. `odo` must not be empty.
double odometer_speed_at(const std::vector<SpeedWindow>& odo, double t) {
  const auto after = window_at_or_after(odo, t);
  if (after == odo.begin()) return after->speed_mps;
  if (after == odo.end()) return std::prev(after)->speed_mps;
  const auto before = std::prev(after);
  const double span = after->t_s - before->t_s;
  const double w = span > 0.0 ? (t - before->t_s) / span : 0.0;
  return (1.0 - w) * before->speed_mps + w * after->speed_mps;
}

class ForwardFilter {
 public:
  ForwardFilter(const InsInputs& in, const InsOptions& opt, InsSolution& sol)
      : in_(in), opt_(opt), sol_(sol), frame_(sol.frame), moving_(moving_states(opt)),
        gnss_(increasing(in.gnss, sol.gnss_dropped)), vel_(increasing(in.gnss_velocity, sol.gnss_velocity_dropped)),
        odo_(speed_windows(increasing(in.odometer, sol.odometer_dropped), opt.odometer_interval_s)),
        vce_(opt.variance_components) {}

  void run(const Progress& progress) {
    const std::vector<ImuSample> imu = increasing(in_.imu, sol_.imu_samples_dropped, [](const ImuSample& s) {
      return s.gyro.allFinite() && s.accel.allFinite();
    });
    if (imu.size() < 2) throw std::invalid_argument("ins: fewer than 2 IMU samples with increasing time");
    // One epoch per covariance step and at most one per update event: reserved, so the ~8 KB
    // epochs (P and Phi) are never copied by reallocation (11 % of an hour's run otherwise).
    const double span_s = imu.back().t_s - imu.front().t_s;
    sol_.epochs.reserve(static_cast<std::size_t>(span_s / opt_.max_covariance_step_s) + gnss_.size() + vel_.size() +
                        odo_.size() + 2);
    std::size_t i = align(imu);
    const double nominal_dt = (imu.back().t_s - imu.front().t_s) / static_cast<double>(imu.size() - 1);
    ImuSample raw_cur = imu[i];
    const std::size_t report_every = std::max<std::size_t>(1, imu.size() / 100);
    for (++i; i < imu.size(); ++i) {
      const ImuSample& raw_next = imu[i];
      if (raw_next.t_s - raw_cur.t_s > 5.0 * nominal_dt) ++sol_.imu_gaps;
      const ImuSample raw_prev = raw_cur;
      for (;;) {
        const double te = next_event_time();
        if (te > raw_next.t_s) break;
        const double t_event = std::max(te, x_.nav.t_s);
        const ImuSample raw_event = interpolate_sample(raw_prev, raw_next, t_event);
        strapdown_step(x_.nav, corrected(raw_cur), corrected(raw_event), frame_);
        raw_cur = raw_event;
        propagate_covariance(corrected(raw_cur));
        process_events(t_event, corrected(raw_cur));
      }
      strapdown_step(x_.nav, corrected(raw_cur), corrected(raw_next), frame_);
      raw_cur = raw_next;
      ++sol_.imu_samples_used;
      if (x_.nav.t_s - t_cov_ >= opt_.max_covariance_step_s) propagate_covariance(corrected(raw_cur));
      if (progress && i % report_every == 0) progress(static_cast<double>(i) / static_cast<double>(imu.size()));
    }
    if (x_.nav.t_s > t_cov_) propagate_covariance(corrected(raw_cur));
    if (opt_.variance_components.enabled) {
      vce_.finish(x_.nav.t_s);
      sol_.variance_components = vce_.windows();
    }
    if (progress) progress(1.0);
  }

 private:
  /// The samples whose time is finite and later than the previous kept one, and which `usable`
  /// accepts; `dropped` counts the rest (a stream that steps back in time is reported and handled,
  /// never trusted).
  template <class Sample, class Usable>
  static std::vector<Sample> increasing(const std::vector<Sample>& in, std::size_t& dropped, const Usable& usable) {
    std::vector<Sample> out;
    out.reserve(in.size());
    for (const Sample& s : in) {
      if (!std::isfinite(s.t_s) || !usable(s) || (!out.empty() && s.t_s <= out.back().t_s)) {
        ++dropped;
        continue;
      }
      out.push_back(s);
    }
    return out;
  }
  template <class Sample>
  static std::vector<Sample> increasing(const std::vector<Sample>& in, std::size_t& dropped) {
    return increasing(in, dropped, [](const Sample&) { return true; });
  }

  ImuSample corrected(const ImuSample& raw) const {
    return {raw.t_s, raw.gyro - x_.gyro_bias, raw.accel - x_.accel_bias};
  }

  bool in_outage(double t) const { return t >= opt_.gnss_outage_start_s && t < opt_.gnss_outage_end_s; }

  /// Static levelling: when the odometer shows the vehicle standing for at least the levelling
  /// window before it drove off, roll and pitch come from the mean specific force of the standing
  /// period alone (no acceleration to remove) and are carried to t0 by the gyro; the mean gyro
  /// there is bias plus Earth rate, whose vertical part Omega sin(lat) is known without a heading,
  /// so the z bias is initialised to the rate noise over the window and x, y to within the Earth
  /// rate's horizontal part Omega cos(lat) (Groves 2013 sec. 5.6.2, levelling; 14.2, alignment).
  struct StaticLevelling {
    bool found = false;
    Eigen::Vector2d roll_pitch_t0 = Eigen::Vector2d::Zero();
    Eigen::Vector3d gyro_bias = Eigen::Vector3d::Zero(), gyro_bias_sigma = Eigen::Vector3d::Zero();
  };

  StaticLevelling static_levelling(const std::vector<ImuSample>& imu, double t0) const {
    StaticLevelling st;
    if (!opt_.use_zupt || odo_.empty()) return st;
    std::size_t j = static_cast<std::size_t>(window_at_or_after(odo_, t0) - odo_.begin());
    // The last standing window before t0, then back to where the standing began.
    while (j > 0 && std::abs(odo_[j - 1].speed_mps) > opt_.zupt_speed_threshold_mps) --j;
    if (j == 0) return st;
    const std::size_t end = j - 1;
    std::size_t begin = end;
    while (begin > 0 && std::abs(odo_[begin - 1].speed_mps) <= opt_.zupt_speed_threshold_mps) --begin;
    const double t_end = odo_[end].t_s;
    const double t_begin = std::max(odo_[begin].t_s, t_end - 10.0);  // at most 10 s of averaging
    if (t_end - t_begin < opt_.alignment_window_s || t0 - t_end > 60.0) return st;
    Eigen::Vector3d f = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
    std::size_t n = 0;
    for (const ImuSample& s : imu)
      if (s.t_s >= t_begin && s.t_s <= t_end) {
        f += s.accel - opt_.accel_bias;
        w += s.gyro;
        ++n;
      }
    if (n < 10) return st;
    f /= static_cast<double>(n);
    w /= static_cast<double>(n);
    const double roll = std::atan2(f.y(), f.z()), pitch = std::atan2(f.x(), std::hypot(f.y(), f.z()));
    const Eigen::Matrix3d R_level_body = R_level_body_from_rph(Eigen::Vector3d(roll, pitch, 0.0));
    const double lat = frame_.origin().lat_rad;
    const Eigen::Vector3d earth_up_body = R_level_body.transpose() * Eigen::Vector3d(0.0, 0.0, kEarthRotationRate * std::sin(lat));
    st.gyro_bias = w - earth_up_body;
    const double noise = opt_.gyro_noise_rad_per_sqrt_s / std::sqrt(t_end - t_begin);
    const double horizontal = kEarthRotationRate * std::cos(lat);
    st.gyro_bias_sigma = Eigen::Vector3d(std::hypot(horizontal, noise), std::hypot(horizontal, noise), std::hypot(noise, 1e-9));
    // Carry the attitude from the standing period to t0 with the bias-corrected gyro.
    Eigen::Quaterniond q(R_level_body);
    for (std::size_t k = 1; k < imu.size() && imu[k].t_s <= t0; ++k)
      if (imu[k - 1].t_s >= t_end)
        q = (q * so3_exp((0.5 * (imu[k - 1].gyro + imu[k].gyro) - st.gyro_bias) * (imu[k].t_s - imu[k - 1].t_s))).normalized();
    const Eigen::Vector3d rph = rph_from_R_level_body(q.toRotationMatrix());
    st.roll_pitch_t0 = rph.head<2>();
    st.found = true;
    return st;
  }

  /// The GNSS chord from fix `a` to fix `fix` the alignment starts from, and its horizontal
  /// velocity (z left at 0).
  struct AlignmentChord {
    std::size_t a = 0, fix = 0;
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
  };

  /// The first fix (after the levelling window, outside outages) whose chord back to an earlier
  /// fix shows the vehicle moving at alignment_min_speed_mps.
  AlignmentChord find_alignment_chord(const std::vector<ImuSample>& imu) const {
    const auto& fixes = gnss_;
    if (fixes.size() < 2) throw std::invalid_argument("ins: need at least 2 GNSS fixes for the alignment");
    std::size_t a = 0, j = 1;
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    bool found = false;
    // The chord must be long against the fixes' noise: 20 sqrt(2) sigma keeps the course error
    // near 1/20 rad; it may span up to 5 s.
    for (; j < fixes.size() && !found; ++j) {
      if (fixes[j].t_s < imu.front().t_s + opt_.alignment_window_s || in_outage(fixes[j].t_s)) continue;
      const double min_chord = 20.0 * std::sqrt(2.0) * fixes[j].sigma_m.head<2>().maxCoeff();
      for (a = j; a-- > 0;) {
        if (fixes[j].t_s - fixes[a].t_s > 5.0 || in_outage(fixes[a].t_s)) break;
        const Eigen::Vector3d chord = fixes[j].p_t - fixes[a].p_t;
        if (chord.head<2>().norm() < min_chord) continue;
        const double dt = fixes[j].t_s - fixes[a].t_s;
        v = chord / dt;
        v.z() = 0.0;  // GNSS heights are too noisy for a vertical speed; the odometer constraints set it
        found = v.head<2>().norm() >= opt_.alignment_min_speed_mps;
        break;
      }
    }
    if (!found)
      throw std::invalid_argument("ins: no alignment: GNSS never shows a speed of " +
                                  std::to_string(opt_.alignment_min_speed_mps) + " m/s within the IMU data");
    return {a, j - 1, v};
  }

  /// Index of the first IMU sample at or after `t_start`, where the filter starts.
  static std::size_t alignment_start_index(const std::vector<ImuSample>& imu, double t_start) {
    auto it = std::lower_bound(imu.begin(), imu.end(), t_start,
                               [](const ImuSample& s, double t) { return s.t_s < t; });
    if (it == imu.end()) throw std::invalid_argument("ins: alignment fix is after the last IMU sample");
    return static_cast<std::size_t>(it - imu.begin());
  }

  /// Horizontal speed and forward acceleration at the start.
  struct StartSpeed {
    double chord_speed = 0.0;  ///< of the alignment chord
    double speed_now = 0.0, accel_fwd = 0.0;
    bool from_odometer = false;
  };

  /// Speed and forward acceleration at the start t0: from the odometer when there is one (its
  /// noise is centimetres per second, a GNSS chord's decimetres), else from two GNSS chords.
  StartSpeed start_speed(const AlignmentChord& c, double t0) const {
    const auto& fixes = gnss_;
    StartSpeed s;
    s.chord_speed = c.v.head<2>().norm();
    s.speed_now = s.chord_speed;
    if (odo_.size() >= 2) {
      const auto after = window_at_or_after(odo_, t0);
      if (after != odo_.begin() && after != odo_.end()) {
        s.speed_now = (1.0 + opt_.odometer_scale_error) * odometer_speed_at(odo_, t0);
        // Acceleration over the levelling window.
        const auto back = window_at_or_after(odo_, t0 - opt_.alignment_window_s);
        if (back != odo_.end() && after->t_s > back->t_s)
          s.accel_fwd = (1.0 + opt_.odometer_scale_error) * (after->speed_mps - back->speed_mps) / (after->t_s - back->t_s);
        s.from_odometer = true;
      }
    }
    if (!s.from_odometer) {
      for (std::size_t k = c.a; k > 0; --k) {
        const double dt = fixes[c.a].t_s - fixes[k - 1].t_s;
        if (dt >= 1.0) {
          const double speed_before = (fixes[c.a].p_t - fixes[k - 1].p_t).norm() / dt;
          s.accel_fwd = (s.chord_speed - speed_before) / (0.5 * (fixes[c.fix].t_s - fixes[k - 1].t_s));
          break;
        }
      }
    }
    return s;
  }

  /// Levelling: roll and pitch from the mean specific force over the window before imu[i0], which
  /// is the gravity reaction plus the vehicle's acceleration, forward (speed change) and to the
  /// left (centripetal, speed x yaw rate: 1.6 m/s^2, i.e. 9 deg of false roll, in a 50 m circle at
  /// 9 m/s).
  Eigen::Vector2d levelled_roll_pitch(const std::vector<ImuSample>& imu, std::size_t i0, const StartSpeed& s) const {
    Eigen::Vector3d f_mean = Eigen::Vector3d::Zero(), w_mean = Eigen::Vector3d::Zero();
    std::size_t n = 0;
    for (std::size_t k = i0 + 1; k-- > 0 && imu[k].t_s >= imu[i0].t_s - opt_.alignment_window_s;) {
      f_mean += imu[k].accel - opt_.accel_bias;
      w_mean += imu[k].gyro - opt_.gyro_bias;
      ++n;
    }
    f_mean /= static_cast<double>(n);
    w_mean /= static_cast<double>(n);
    f_mean.x() -= s.accel_fwd;
    f_mean.y() -= s.speed_now * w_mean.z();
    const double roll = std::atan2(f_mean.y(), f_mean.z());
    const double pitch = std::atan2(f_mean.x(), std::hypot(f_mean.y(), f_mean.z()));
    return Eigen::Vector2d(roll, pitch);
  }

  /// The course at the start time t0 [rad, clockwise from north] from the chord and the gyro.
  /// The chord is the integral of the velocity over it: chord = R(alpha0) * integral of
  /// s(t) (cos da(t), sin da(t)) dt, with da the yaw turned since the chord's start (gyro) and s
  /// the speed (odometer, else constant). That gives the course at the chord's start exactly,
  /// even in a turn while accelerating (taking the chord's direction as the course at its middle
  /// time is off by several degrees there), and from it the course at the start time t0.
  double course_at_start(const std::vector<ImuSample>& imu, const AlignmentChord& c, const StartSpeed& s,
                         double t0) const {
    const double t_a = gnss_[c.a].t_s, t_f = gnss_[c.fix].t_s;
    auto speed_at = [&](double t) { return s.from_odometer ? odometer_speed_at(odo_, t) : s.chord_speed; };
    double turned = 0.0, turned_at_t0 = 0.0;  // counter-clockwise yaw since t_a [rad]
    Eigen::Vector2d S = Eigen::Vector2d::Zero();
    const double t_end = std::max(t_f, t0);
    for (std::size_t k = 1; k < imu.size() && imu[k - 1].t_s < t_end; ++k) {
      const double lo = std::max(imu[k - 1].t_s, t_a), hi = std::min(imu[k].t_s, t_end);
      if (hi <= lo) continue;
      const double rate = 0.5 * (imu[k - 1].gyro.z() + imu[k].gyro.z()) - opt_.gyro_bias.z();
      const double mid = 0.5 * (lo + hi);
      if (mid < t_f) S += speed_at(mid) * (hi - lo) * Eigen::Vector2d(std::cos(turned + 0.5 * rate * (hi - lo)),
                                                                       std::sin(turned + 0.5 * rate * (hi - lo)));
      turned += rate * (hi - lo);
      if (hi <= t0) turned_at_t0 = turned;
    }
    const double alpha_chord = std::atan2(c.v.y(), c.v.x());  // counter-clockwise from east
    const double alpha0 = alpha_chord - std::atan2(S.y(), S.x());
    return 0.5 * kPi - (alpha0 + turned_at_t0);  // clockwise from north
  }

  /// The nominal state at the start: attitude and velocity from the alignment, position from the
  /// fix (moved by the lever arm and to t0), calibration states at their configured values.
  void init_nominal(const StaticLevelling& st, const Eigen::Vector3d& p_fix, const Eigen::Matrix3d& R_t_body,
                    const Eigen::Vector3d& v, double t0, double t_start) {
    // Per axis, the standing estimate replaces the prior only where it is the better one (for a
    // tactical gyro the Earth rate's unknown horizontal part exceeds the bias prior itself).
    x_.gyro_bias = opt_.gyro_bias;
    for (int k = 0; k < 3; ++k)
      if (st.found && opt_.initial_gyro_bias_sigma > 0.0 && st.gyro_bias_sigma(k) < opt_.initial_gyro_bias_sigma)
        x_.gyro_bias(k) = st.gyro_bias(k);
    x_.accel_bias = opt_.accel_bias;
    x_.odometer_scale_error = opt_.odometer_scale_error;
    x_.gnss_lever_arm = opt_.gnss_lever_arm_m;
    x_.gnss_latency_s = opt_.gnss_latency_s;
    x_.mount_pitch_yaw = opt_.mount_pitch_yaw_rad;
    x_.nav.t_s = t0;
    x_.nav.q_t_body = Eigen::Quaterniond(R_t_body).normalized();
    x_.nav.v_t = v;
    x_.nav.p_t = p_fix - R_t_body * x_.gnss_lever_arm + v * (t0 - t_start);
  }

  /// The initial covariance: the configured sigmas, raised to what the chord's noise implies for
  /// velocity and course, and the position's correlation with lever arm and latency.
  void init_covariance(const AlignmentChord& c, const StartSpeed& s, double speed_h, const StaticLevelling& st,
                       const Eigen::Matrix3d& R_t_body, const Eigen::Vector3d& v) {
    const auto& fixes = gnss_;
    const double sp = opt_.initial_position_sigma_m > 0.0 ? opt_.initial_position_sigma_m
                                                          : fixes[c.fix].sigma_m.maxCoeff();
    StateVector sigma = StateVector::Zero();
    sigma.segment<3>(kPos).setConstant(sp);
    // Velocity and course from the chord carry the fixes' noise (and the acceleration over the
    // chord): the initial sigmas are at least what that implies.
    const double chord_dt = fixes[c.fix].t_s - fixes[c.a].t_s;
    const double chord_len = v.head<2>().norm() * chord_dt;
    const double sigma_h = fixes[c.fix].sigma_m.head<2>().maxCoeff();
    // Across track the chord's direction error times the speed; along track the speed's error.
    const double along = s.from_odometer ? opt_.odometer_sigma_mps + std::abs(opt_.initial_odometer_scale_sigma * s.speed_now)
                                         : std::sqrt(2.0) * sigma_h / chord_dt + std::abs(s.accel_fwd) * 0.5 * chord_dt;
    const double across = speed_h * std::sqrt(2.0) * sigma_h / chord_len;
    sigma.segment<3>(kVel).setConstant(std::max({opt_.initial_velocity_sigma_mps, along, across}));
    sigma(kVel + 2) = std::max(sigma(kVel + 2), 0.5);
    sigma.segment<2>(kAtt).setConstant(opt_.initial_roll_pitch_sigma_rad);
    sigma(kAtt + 2) = std::max(opt_.initial_heading_sigma_rad, std::sqrt(2.0) * sigma_h / chord_len);
    sigma.segment<3>(kGyroBias).setConstant(opt_.initial_gyro_bias_sigma);
    if (st.found && opt_.initial_gyro_bias_sigma > 0.0)
      sigma.segment<3>(kGyroBias) = st.gyro_bias_sigma.cwiseMin(opt_.initial_gyro_bias_sigma);
    sigma.segment<3>(kAccelBias).setConstant(opt_.initial_accel_bias_sigma);
    sigma(kOdoScale) = opt_.initial_odometer_scale_sigma;
    sigma.segment<3>(kLeverArm).setConstant(opt_.initial_lever_arm_sigma_m);
    sigma(kGnssLatency) = opt_.initial_gnss_latency_sigma_s;
    sigma.segment<2>(kMount).setConstant(opt_.initial_mount_sigma_rad);
    P_ = sigma.cwiseAbs2().asDiagonal();
    // p0 = fix - C l + v (t0 - stamp + tau): the initial position inherits the lever-arm and
    // latency uncertainty, correlated with those states.
    const double var_l = opt_.initial_lever_arm_sigma_m * opt_.initial_lever_arm_sigma_m;
    const double var_tau = opt_.initial_gnss_latency_sigma_s * opt_.initial_gnss_latency_sigma_s;
    P_.block<3, 3>(kPos, kPos) += var_l * Eigen::Matrix3d::Identity() + var_tau * v * v.transpose();
    P_.block<3, 3>(kPos, kLeverArm) = -var_l * R_t_body;
    P_.block<3, 3>(kLeverArm, kPos) = -var_l * R_t_body.transpose();
    P_.block<3, 1>(kPos, kGnssLatency) = var_tau * v;
    P_.block<1, 3>(kGnssLatency, kPos) = var_tau * v.transpose();
    // The initial roll/pitch/heading sigmas are local-level; in t axes near the origin they are the same.
  }

  /// The first epoch at the aligned state, and the event queues moved past it.
  void start_at_alignment() {
    t_cov_ = x_.nav.t_s;
    sol_.alignment_time_s = x_.nav.t_s;
    sol_.epochs.push_back({x_, P_, StateMatrix::Identity(), 0.0, 1.0, StateVector::Zero(), false});

    // Skip events before the start.
    while (next_gnss_ < gnss_.size() && gnss_[next_gnss_].t_s - x_.gnss_latency_s <= x_.nav.t_s) ++next_gnss_;
    while (next_vel_ < vel_.size() &&
           vel_[next_vel_].t_s - opt_.gnss_velocity_latency_s <= x_.nav.t_s)
      ++next_vel_;
    while (next_odo_ < odo_.size() && odo_[next_odo_].t_s <= x_.nav.t_s) ++next_odo_;
  }

  /// Initial alignment at the first fix where GNSS shows the vehicle moving: heading from the GNSS
  /// course, roll and pitch from the mean specific force of the window before it with the forward
  /// acceleration (from the fixes' speed change) removed. Returns the IMU index to start from.
  std::size_t align(const std::vector<ImuSample>& imu) {
    const AlignmentChord chord = find_alignment_chord(imu);
    const double t_start = gnss_[chord.fix].t_s - opt_.gnss_latency_s;
    const std::size_t i0 = alignment_start_index(imu, t_start);
    const double t0 = imu[i0].t_s;
    const StartSpeed speed = start_speed(chord, t0);

    Eigen::Vector2d roll_pitch = levelled_roll_pitch(imu, i0, speed);
    const StaticLevelling st = static_levelling(imu, t0);
    if (st.found) {
      roll_pitch = st.roll_pitch_t0;
      sol_.static_alignment = true;
    }

    const double course = course_at_start(imu, chord, speed, t0);
    const double t_a = gnss_[chord.a].t_s, t_f = gnss_[chord.fix].t_s;
    const double speed_h =
        speed.from_odometer ? speed.speed_now : speed.chord_speed + speed.accel_fwd * (t0 - 0.5 * (t_a + t_f));
    Eigen::Vector3d v = chord.v;
    v.head<2>() = speed_h * Eigen::Vector2d(std::sin(course), std::cos(course));
    const double heading = course + opt_.mount_pitch_yaw_rad.y();

    const Eigen::Vector3d p_fix = gnss_[chord.fix].p_t;
    const Eigen::Matrix3d R_t_body = frame_.R_enu_t(p_fix).transpose() *
                                     R_level_body_from_rph(Eigen::Vector3d(roll_pitch.x(), roll_pitch.y(), heading));
    init_nominal(st, p_fix, R_t_body, v, t0, t_start);
    init_covariance(chord, speed, speed_h, st, R_t_body, v);
    start_at_alignment();
    return i0;
  }

  double next_event_time() const {
    double t = std::numeric_limits<double>::infinity();
    if (next_gnss_ < gnss_.size()) t = std::min(t, gnss_[next_gnss_].t_s - x_.gnss_latency_s);
    if (next_vel_ < vel_.size())
      t = std::min(t, vel_[next_vel_].t_s - opt_.gnss_velocity_latency_s);
    if (next_odo_ < odo_.size()) t = std::min(t, odo_[next_odo_].t_s);
    return t;
  }

  StateMatrix transition(const ImuSample& s, double dt) const {
    const Eigen::Matrix3d C = x_.nav.q_t_body.toRotationMatrix();
    const Eigen::Vector3d g = frame_.gravity(x_.nav.p_t);
    const Eigen::Vector3d up = -g.normalized();
    const double r = 6371000.0 + frame_.to_geodetic(x_.nav.p_t).height_m;
    const Eigen::Matrix3d W = skew(frame_.omega_ie());
    StateMatrix F = StateMatrix::Zero();
    F.block<3, 3>(kPos, kVel).setIdentity();
    F.block<3, 3>(kVel, kPos) = g.norm() / r * (3.0 * up * up.transpose() - Eigen::Matrix3d::Identity());
    F.block<3, 3>(kVel, kVel) = -2.0 * W;
    F.block<3, 3>(kVel, kAtt) = -skew(C * s.accel);
    F.block<3, 3>(kVel, kAccelBias) = -C;
    F.block<3, 3>(kAtt, kAtt) = -W;
    F.block<3, 3>(kAtt, kGyroBias) = -C;
    const StateMatrix Fdt = F * dt;
    return StateMatrix::Identity() + Fdt + 0.5 * Fdt * Fdt;
  }

  void propagate_covariance(const ImuSample& s) {
    const double dt = x_.nav.t_s - t_cov_;
    if (dt <= 0.0) return;  // an event at the time of the last epoch joins that epoch
    const StateMatrix Phi = transition(s, dt);
    P_ = Phi * P_ * Phi.transpose() + masked_noise(dt, 1.0);
    t_cov_ = x_.nav.t_s;
    sol_.epochs.push_back({x_, P_, Phi, dt, 1.0, StateVector::Zero(), false});
  }

  StateMatrix masked_noise(double dt, double factor) const {
    StateMatrix Q = ins_process_noise(opt_, dt) * factor;
    for (int k = 0; k < kNumStates; ++k)
      if (!moving_[k]) Q(k, k) = 0.0;
    return Q;
  }

  void process_events(double t, const ImuSample& s) {
    constexpr double kSameTime = 1e-9;
    while (next_gnss_ < gnss_.size() && gnss_[next_gnss_].t_s - x_.gnss_latency_s <= t + kSameTime) {
      const auto& fix = gnss_[next_gnss_];
      if (!in_outage(fix.t_s)) update_gnss_position(fix, next_gnss_);
      ++next_gnss_;
    }
    while (next_vel_ < vel_.size() &&
           vel_[next_vel_].t_s - opt_.gnss_velocity_latency_s <= t + kSameTime) {
      const auto& vel = vel_[next_vel_];
      if (!in_outage(vel.t_s)) update_gnss_velocity(vel, next_vel_);
      ++next_vel_;
    }
    while (next_odo_ < odo_.size() && odo_[next_odo_].t_s <= t + kSameTime) {
      update_odometer(odo_[next_odo_], s);
      ++next_odo_;
    }
  }

  void update_gnss_position(const InsInputs::Position& fix, std::size_t index) {
    const Eigen::Matrix3d C = x_.nav.q_t_body.toRotationMatrix();
    const Eigen::Vector3d lever_t = C * x_.gnss_lever_arm;
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3, kNumStates);
    H.block<3, 3>(0, kPos).setIdentity();
    H.block<3, 3>(0, kAtt) = -skew(lever_t);
    H.block<3, 3>(0, kLeverArm) = C;
    H.block<3, 1>(0, kGnssLatency) = -x_.nav.v_t;  // z(stamp) = r(stamp - tau): dr = -v dtau
    // Fix sigmas are local east/north/up; rotate them into t (identity near the origin).
    const Eigen::Matrix3d R_t_enu = frame_.R_enu_t(fix.p_t).transpose();
    const Eigen::MatrixXd R = R_t_enu * fix.sigma_m.cwiseAbs2().asDiagonal() * R_t_enu.transpose() *
                              vce_.factor(ObservationGroup::GnssPosition);
    const Eigen::VectorXd d = fix.p_t - (x_.nav.p_t + lever_t);
    update(InsUpdateRecord::Sensor::GnssPosition, index, d, H, R, std::vector<ObservationGroup>(3, ObservationGroup::GnssPosition));
  }

  void update_gnss_velocity(const InsInputs::Velocity& vel, std::size_t index) {
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, kNumStates);
    const Eigen::Matrix3d R_enu_t = frame_.R_enu_t(x_.nav.p_t);
    H.block<2, 3>(0, kVel) = R_enu_t.topRows<2>();
    const Eigen::VectorXd d = vel.v_en - (R_enu_t * x_.nav.v_t).head<2>();
    const Eigen::MatrixXd R = Eigen::Matrix2d::Identity() * (vel.sigma_mps * vel.sigma_mps) *
                              vce_.factor(ObservationGroup::GnssVelocity);
    update(InsUpdateRecord::Sensor::GnssVelocity, index, d, H, R, std::vector<ObservationGroup>(2, ObservationGroup::GnssVelocity));
  }

  /// Odometer speed along the vehicle x axis and the non-holonomic constraints (zero vehicle-frame
  /// lateral and vertical speed) in one 3-row update, or a zero-velocity update when stationary.
  void update_odometer(const SpeedWindow& w, const ImuSample& s) {
    if (opt_.use_zupt && std::abs(w.speed_mps) <= opt_.zupt_speed_threshold_mps) {
      Eigen::MatrixXd H = Eigen::MatrixXd::Zero(3, kNumStates);
      H.block<3, 3>(0, kVel).setIdentity();
      const Eigen::VectorXd d = -x_.nav.v_t;
      const Eigen::MatrixXd R = Eigen::Matrix3d::Identity() * (opt_.zupt_sigma_mps * opt_.zupt_sigma_mps) *
                                vce_.factor(ObservationGroup::Zupt);
      update(InsUpdateRecord::Sensor::Zupt, w.first_index, d, H, R, std::vector<ObservationGroup>(3, ObservationGroup::Zupt));
      return;
    }
    if (!opt_.use_odometer && !opt_.use_nhc) return;
    const Eigen::Matrix3d C = x_.nav.q_t_body.toRotationMatrix();
    const Eigen::Matrix3d C_vb = x_.R_vehicle_body();
    const Eigen::Vector3d& l = opt_.odometer_lever_arm_m;
    const Eigen::Vector3d v_body = C.transpose() * x_.nav.v_t + s.gyro.cross(l);
    const Eigen::Vector3d v_vehicle = C_vb * v_body;
    Eigen::Matrix<double, 3, kNumStates> J = Eigen::Matrix<double, 3, kNumStates>::Zero();
    J.block<3, 3>(0, kVel) = C_vb * C.transpose();
    J.block<3, 3>(0, kAtt) = C_vb * C.transpose() * skew(x_.nav.v_t);
    J.block<3, 3>(0, kGyroBias) = C_vb * skew(l);
    J.block<3, 2>(0, kMount) = skew(v_vehicle).rightCols<2>();
    const double scale = 1.0 + x_.odometer_scale_error;
    // Rows: measured speed = v_x / (1 + k), then v_y = 0 and v_z = 0.
    std::vector<int> rows;
    if (opt_.use_odometer) rows.push_back(0);
    if (opt_.use_nhc) {
      rows.push_back(1);
      rows.push_back(2);
    }
    const Eigen::Index n = static_cast<Eigen::Index>(rows.size());
    Eigen::MatrixXd H(n, kNumStates);
    Eigen::VectorXd d(n);
    Eigen::MatrixXd R = Eigen::MatrixXd::Zero(n, n);
    std::vector<ObservationGroup> groups(static_cast<std::size_t>(n), ObservationGroup::NonHolonomic);
    for (Eigen::Index r = 0; r < n; ++r) {
      const int row = rows[static_cast<std::size_t>(r)];
      if (row == 0) {
        H.row(r) = J.row(0) / scale;
        H(r, kOdoScale) = -v_vehicle.x() / (scale * scale);
        d(r) = w.speed_mps - v_vehicle.x() / scale;
        R(r, r) = opt_.odometer_sigma_mps * opt_.odometer_sigma_mps * vce_.factor(ObservationGroup::OdometerSpeed);
        groups[static_cast<std::size_t>(r)] = ObservationGroup::OdometerSpeed;
      } else {
        H.row(r) = J.row(row);
        d(r) = -v_vehicle(row);
        R(r, r) = opt_.nhc_sigma_mps * opt_.nhc_sigma_mps * vce_.factor(ObservationGroup::NonHolonomic);
      }
    }
    update(InsUpdateRecord::Sensor::Odometer, w.first_index, d, H, R, groups);
  }

  /// The tested update of the current epoch; if its global test fails and data snooping finds no
  /// single culprit, the system model is suspected: the epoch's prediction is repeated with the
  /// process noise inflated and the update done again (once per epoch, before any other update).
  void update(InsUpdateRecord::Sensor sensor, std::size_t index, const Eigen::VectorXd& d, const Eigen::MatrixXd& H,
              const Eigen::MatrixXd& R, const std::vector<ObservationGroup>& groups) {
    InsEpoch& epoch = sol_.epochs.back();
    Eigen::VectorXd dx = Eigen::VectorXd::Zero(kNumStates);
    Eigen::MatrixXd P = P_;
    // A run of GNSS fixes all found outlying is no longer a run of outliers but a filter that has
    // lost the truth: the next fix is then taken without snooping, on an inflated prediction.
    const bool gnss = sensor == InsUpdateRecord::Sensor::GnssPosition;
    const bool recover = gnss && gnss_exclusion_run_ >= kMaxGnssExclusionRun;
    TestLevels levels = opt_.tests;
    if (recover) levels.snooping = false;
    InsUpdateRecord record{epoch.nominal.nav.t_s, sensor, index, tested_update(dx, P, d, H, R, levels), false};
    const bool first_update_here = epoch.correction.isZero(0.0) && epoch.noise_factor == 1.0;
    if (!record.test.global_passed && (record.test.num_excluded == 0 || recover) && first_update_here &&
        sol_.epochs.size() >= 2 && opt_.system_noise_inflation > 1.0) {
      const InsEpoch& previous = sol_.epochs[sol_.epochs.size() - 2];
      P_ = epoch.Phi * previous.P * epoch.Phi.transpose() + masked_noise(epoch.dt_s, opt_.system_noise_inflation);
      epoch.noise_factor = opt_.system_noise_inflation;
      dx.setZero();
      P = P_;
      record.test = tested_update(dx, P, d, H, R, levels);
      record.system_noise_inflated = true;
    }
    if (gnss) gnss_exclusion_run_ = record.test.num_excluded > 0 ? gnss_exclusion_run_ + 1 : 0;
    P_ = 0.5 * (P + P.transpose());
    const StateVector dxs = dx;
    x_.correct(dxs);
    epoch.correction += dxs;
    epoch.nominal = x_;
    epoch.P = P_;
    if (opt_.variance_components.enabled) vce_.add(record.t_s, groups, record.test);
    sol_.updates.push_back(std::move(record));
  }

  const InsInputs& in_;
  const InsOptions& opt_;
  InsSolution& sol_;
  const TangentFrame& frame_;
  std::array<bool, kNumStates> moving_;
  std::vector<InsInputs::Position> gnss_;
  std::vector<InsInputs::Velocity> vel_;
  std::vector<SpeedWindow> odo_;
  Nominal x_;
  StateMatrix P_ = StateMatrix::Zero();
  double t_cov_ = 0.0;
  std::size_t next_gnss_ = 0, next_vel_ = 0, next_odo_ = 0;
  static constexpr std::size_t kMaxGnssExclusionRun = 5;
  std::size_t gnss_exclusion_run_ = 0;
  VarianceComponentEstimator vce_;
};

}  // namespace

namespace {
constexpr EnumName<InsUpdateRecord::Sensor> kSensorNames[] = {
    {InsUpdateRecord::Sensor::GnssPosition, "gnss_position"},
    {InsUpdateRecord::Sensor::GnssVelocity, "gnss_velocity"},
    {InsUpdateRecord::Sensor::Odometer, "odometer"},
    {InsUpdateRecord::Sensor::Zupt, "zupt"},
};
}  // namespace

const char* to_string(InsUpdateRecord::Sensor value) { return enum_name(kSensorNames, value); }

void InsOptions::validate() const {
  require_non_negative(gyro_noise_rad_per_sqrt_s, "gyro_noise");
  require_non_negative(accel_noise_mps2_per_sqrt_hz, "accel_noise");
  require_non_negative(gyro_bias_walk, "gyro_bias_walk");
  require_non_negative(accel_bias_walk, "accel_bias_walk");
  require_non_negative(calibration_walk, "calibration_walk");
  require_non_negative(initial_position_sigma_m, "initial_position_sigma");
  require_positive(initial_velocity_sigma_mps, "initial_velocity_sigma");
  require_positive(initial_roll_pitch_sigma_rad, "initial_roll_pitch_sigma");
  require_positive(initial_heading_sigma_rad, "initial_heading_sigma");
  require_non_negative(initial_gyro_bias_sigma, "initial_gyro_bias_sigma");
  require_non_negative(initial_accel_bias_sigma, "initial_accel_bias_sigma");
  require_non_negative(initial_odometer_scale_sigma, "initial_odometer_scale_sigma");
  require_non_negative(initial_lever_arm_sigma_m, "initial_lever_arm_sigma");
  require_non_negative(initial_gnss_latency_sigma_s, "initial_gnss_latency_sigma");
  require_non_negative(initial_mount_sigma_rad, "initial_mount_sigma");
  require_positive(odometer_sigma_mps, "odometer_sigma");
  require_positive(nhc_sigma_mps, "nhc_sigma");
  require_positive(zupt_sigma_mps, "zupt_sigma");
  require_non_negative(zupt_speed_threshold_mps, "zupt_speed_threshold");
  require_positive(odometer_interval_s, "odometer_interval");
  require_positive(max_covariance_step_s, "max_covariance_step");
  require_positive(alignment_window_s, "alignment_window");
  require_positive(alignment_min_speed_mps, "alignment_min_speed");
  validate_as("ins options: variance_components", variance_components);
  if (!(system_noise_inflation >= 1.0))
    throw std::invalid_argument("ins options: system_noise_inflation must be >= 1");
  if (!gyro_bias.allFinite() || !accel_bias.allFinite() || !gnss_lever_arm_m.allFinite() ||
      !mount_pitch_yaw_rad.allFinite() || !odometer_lever_arm_m.allFinite() || !std::isfinite(gnss_latency_s) ||
      !std::isfinite(odometer_scale_error) || !std::isfinite(gnss_velocity_latency_s))
    throw std::invalid_argument("ins options: initial calibration values must be finite");
}

StateMatrix ins_process_noise(const InsOptions& o, double dt) {
  // Isotropic noise densities, so C n C^T = n: the rotation into t drops out of Q.
  StateVector q = StateVector::Zero();
  q.segment<3>(kVel).setConstant(o.accel_noise_mps2_per_sqrt_hz * o.accel_noise_mps2_per_sqrt_hz);
  q.segment<3>(kAtt).setConstant(o.gyro_noise_rad_per_sqrt_s * o.gyro_noise_rad_per_sqrt_s);
  q.segment<3>(kGyroBias).setConstant(o.gyro_bias_walk * o.gyro_bias_walk);
  q.segment<3>(kAccelBias).setConstant(o.accel_bias_walk * o.accel_bias_walk);
  q.segment<kNumStates - kOdoScale>(kOdoScale).setConstant(o.calibration_walk * o.calibration_walk);
  return StateMatrix(q.asDiagonal()) * dt;
}

InsSolution run_ins_filter(const InsInputs& inputs, const InsOptions& options, const TangentFrame& frame,
                           const Progress& progress) {
  options.validate();
  if (inputs.imu.empty()) throw std::invalid_argument("ins: no IMU samples");
  if (inputs.gnss.empty()) throw std::invalid_argument("ins: no GNSS fixes");
  for (const auto& f : inputs.gnss)
    if (!f.p_t.allFinite() || !(f.sigma_m.minCoeff() > 0.0))
      throw std::invalid_argument("ins: GNSS fix at t = " + std::to_string(f.t_s) + " has a non-finite position or a sigma <= 0");
  InsSolution solution(frame);
  ForwardFilter(inputs, options, solution).run(progress);
  return solution;
}

}  // namespace georeg::trajectory
