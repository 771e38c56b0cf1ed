// trajectory time series and synchronisation: time checks on crafted series (faults at known
// indices), interpolation exact where truth is exact (linear functions, constant-rate rotations),
// resampling counts, event alignment, latency estimation on simulated signals with known delays
// (including a Monte Carlo check of the stated sigma), the .npy reader, and the comma2k19 CAN
// speed stream as real data. Figures that matter are printed.

#include "support/expect_error.hpp"
#include "core/constants.hpp"
#include "support/scratch_dir.hpp"
#include "trajectory/time/interpolation.hpp"
#include "trajectory/time/latency.hpp"
#include "io/npy.hpp"
#include "trajectory/time/time_checks.hpp"
#include "trajectory/time/time_series.hpp"

#include "io/error.hpp"
#include "support/data.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace gt = georeg::trajectory;

namespace {


/// Rotation angle [rad] between two unit quaternions (q and -q equal).
double angle_between(const Eigen::Quaterniond& p, const Eigen::Quaterniond& q) {
  const Eigen::Quaterniond d = p.conjugate() * q;
  return 2 * std::atan2(d.vec().norm(), std::abs(d.w()));
}

std::vector<double> regular_times(double start_s, double dt_s, std::size_t n) {
  std::vector<double> t(n);
  for (std::size_t i = 0; i < n; ++i) t[i] = start_s + double(i) * dt_s;
  return t;
}

}  // namespace

// ------------------------------------------------------------------ series and time checks ---

TEST(TimeSeries, ValidateNamesStreamAndRecord) {
  gt::Vector3Series s;
  s.name = "gnss_pos";
  s.time_scale = gt::TimeScale::GpsWeekSeconds;
  for (int i = 0; i < 5; ++i) s.push_back(100.0 + i, Eigen::Vector3d::Constant(i));
  EXPECT_NO_THROW(gt::validate_values(s));
  s.values[3](1) = std::numeric_limits<double>::quiet_NaN();
  const std::string msg = georeg::test::invalid_argument_message([&] { gt::validate_values(s); });
  EXPECT_NE(msg.find("gnss_pos"), std::string::npos) << msg;
  EXPECT_NE(msg.find("record 3"), std::string::npos) << msg;
  s.values.pop_back();
  EXPECT_NE(georeg::test::invalid_argument_message([&] { gt::validate_values(s); }).find("5 times but 4 values"),
            std::string::npos);

  gt::AttitudeSeries q;
  q.name = "att";
  q.push_back(0.0, Eigen::Quaterniond::Identity());
  q.push_back(1.0, Eigen::Quaterniond(1, 0.1, 0, 0));  // not unit
  EXPECT_NE(georeg::test::invalid_argument_message([&] { gt::validate_values(q); }).find("record 1"),
            std::string::npos);
  EXPECT_STREQ(gt::to_string(gt::TimeScale::DeviceBoot), "device_boot");
}

TEST(TimeChecks, FindsGapsDuplicatesAndBackwardStepsAtTheirIndices) {
  // 10 Hz with: a 0.5 s gap after record 10, a duplicate at record 20, a backward step at 30,
  // a NaN time at 40.
  std::vector<double> t;
  double now = 0.0;
  for (int i = 0; i < 50; ++i) {
    if (i == 11) now += 0.4;           // step 10 -> 11 is 0.5 s
    if (i == 20) now -= 0.1;           // t[20] == t[19]
    if (i == 30) now -= 0.25;          // t[30] = t[29] - 0.15
    t.push_back(i == 40 ? std::numeric_limits<double>::quiet_NaN() : now);
    now += 0.1;
  }
  const gt::TimeCheckReport r = gt::check_times(t, "crafted", gt::TimeScale::Relative);
  std::printf("  %s\n", r.brief_report().c_str());
  EXPECT_EQ(r.num_samples, 50u);
  EXPECT_NEAR(r.median_dt_s, 0.1, 1e-12);
  EXPECT_NEAR(r.median_rate_hz, 10.0, 1e-9);
  ASSERT_EQ(r.duplicates.size(), 1u);
  EXPECT_EQ(r.duplicates[0], 20u);
  ASSERT_EQ(r.non_monotonic.size(), 1u);
  EXPECT_EQ(r.non_monotonic[0].index, 30u);
  EXPECT_NEAR(r.non_monotonic[0].dt_s, -0.15, 1e-12);
  ASSERT_EQ(r.non_finite.size(), 1u);
  EXPECT_EQ(r.non_finite[0], 40u);
  // The step over the NaN (39 -> 41) is 0.2 s: not a gap at factor 3.
  ASSERT_EQ(r.gaps.size(), 1u);
  EXPECT_EQ(r.gaps[0].index, 10u);
  EXPECT_NEAR(r.gaps[0].start_s, t[10], 1e-12);
  EXPECT_NEAR(r.gaps[0].end_s, t[11], 1e-12);
  EXPECT_NEAR(r.gaps[0].length_s, 0.5, 1e-12);
  EXPECT_FALSE(r.monotonic());

  // min_gap_s raises the threshold above the gap.
  gt::TimeCheckOptions opt;
  opt.min_gap_s = 0.6;
  EXPECT_TRUE(gt::check_times(t, "crafted", gt::TimeScale::Relative, opt).gaps.empty());
  opt.gap_factor = 0.5;
  EXPECT_THROW(opt.validate(), std::invalid_argument);

  // require_monotonic stops at the first fault: the duplicate at record 20.
  const std::string msg = georeg::test::invalid_argument_message([&] { gt::require_monotonic(t, "crafted"); });
  EXPECT_NE(msg.find("'crafted'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("record 20"), std::string::npos) << msg;
  EXPECT_NE(msg.find("equal to record 19"), std::string::npos) << msg;
  std::printf("  require_monotonic: %s\n", msg.c_str());

  std::vector<double> clean = regular_times(5.0, 0.01, 100);
  EXPECT_NO_THROW(gt::require_monotonic(clean, "clean"));
  EXPECT_TRUE(gt::check_times(clean, "clean").monotonic());
  EXPECT_TRUE(gt::check_times(clean, "clean").gaps.empty());
}

// -------------------------------------------------------------------------- interpolation ---

TEST(Interpolation, LinearIsExactForLinearFunctions) {
  // Irregular sample times; a linear function of time in 3-D.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(0.005, 0.05);
  const Eigen::Vector3d p0(4.5e5, 5.4e6, 120.0), v(12.0, -3.0, 0.25);  // UTM-like offsets
  gt::Vector3Series s;
  s.name = "pos";
  double t = 0.0;
  for (int i = 0; i < 2000; ++i, t += step(rng)) s.push_back(t, (p0 + v * t).eval());
  // Relative to the offset the function is exactly linear; compare the interpolated increment.
  std::vector<double> epochs;
  std::uniform_real_distribution<double> in_span(s.start_s(), s.end_s());
  for (int k = 0; k < 5000; ++k) epochs.push_back(in_span(rng));
  epochs.push_back(s.t_s[17]);  // on a sample
  epochs.push_back(s.end_s());  // on the last sample
  std::vector<double> sorted = epochs;
  std::sort(sorted.begin(), sorted.end());

  double worst_m = 0.0;
  for (const auto* e : {&epochs, &sorted}) {
    const auto out = gt::interpolate(s, *e);
    ASSERT_TRUE(out.all_ok());
    for (std::size_t k = 0; k < e->size(); ++k) {
      const Eigen::Vector3d truth = p0 + v * (*e)[k];
      // Relative error: 1e-12 of the value (the 5.4e6 m northing has an ulp of 9e-10 m).
      worst_m = std::max(worst_m, ((out.series.values[k] - truth).cwiseQuotient(truth.cwiseAbs()))
                                      .cwiseAbs().maxCoeff());
    }
  }
  std::printf("  linear: worst relative error %.3g over %zu epochs (sorted and unsorted)\n", worst_m,
              2 * epochs.size());
  EXPECT_LT(worst_m, 1e-12);

  // Exactly linear in small numbers too: absolute 1e-12.
  gt::ScalarSeries lin;
  lin.name = "lin";
  for (std::size_t i = 0; i < s.size(); ++i)
    lin.push_back(s.t_s[i], Eigen::Matrix<double, 1, 1>(2.0 - 0.75 * s.t_s[i]));
  const auto out = gt::interpolate(lin, sorted);
  double worst_abs = 0.0;
  for (std::size_t k = 0; k < sorted.size(); ++k)
    worst_abs = std::max(worst_abs, std::abs(out.series.values[k](0) - (2.0 - 0.75 * sorted[k])));
  EXPECT_LT(worst_abs, 1e-12);

  // A run-time width (Eigen::Dynamic) goes through the same code.
  gt::DynamicSeries dyn;
  dyn.name = "dyn";
  for (double t : {0.0, 1.0, 2.0}) dyn.push_back(t, Eigen::VectorXd::Constant(5, 4.0 * t));
  const auto d = gt::interpolate(dyn, {0.25, 1.5, 3.0}, {gt::RefusePolicy::MarkNaN});
  EXPECT_EQ(d.series.values[0].size(), 5);
  EXPECT_NEAR(d.series.values[1](4), 6.0, 1e-15);
  EXPECT_EQ(d.series.values[2].size(), 5);
  EXPECT_TRUE(std::isnan(d.series.values[2](0)));
}

TEST(Interpolation, OutsideSpanAndGapsFollowTheOptions) {
  gt::ScalarSeries s;
  s.name = "odo";
  for (double t : {0.0, 0.1, 0.2, 1.2, 1.3}) s.push_back(t, Eigen::Matrix<double, 1, 1>(t));
  const std::vector<double> epochs = {-0.05, 0.05, 0.2, 0.7, 1.25, 1.4};

  // Default: outside throws, naming stream and epoch.
  const std::string msg = georeg::test::invalid_argument_message([&] { gt::interpolate(s, epochs); });
  EXPECT_NE(msg.find("'odo'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("epoch 0"), std::string::npos) << msg;

  gt::InterpolationOptions opt;
  opt.outside = gt::RefusePolicy::MarkNaN;
  opt.max_gap_s = 0.5;
  const auto out = gt::interpolate(s, epochs, opt);
  const std::vector<gt::EpochStatus> expected = {gt::EpochStatus::Outside, gt::EpochStatus::Ok,
                                                 gt::EpochStatus::Ok,      gt::EpochStatus::InGap,
                                                 gt::EpochStatus::Ok,      gt::EpochStatus::Outside};
  EXPECT_EQ(out.status, expected);
  EXPECT_EQ(out.num_outside, 2u);
  EXPECT_EQ(out.num_in_gap, 1u);
  EXPECT_TRUE(std::isnan(out.series.values[0](0)));
  EXPECT_TRUE(std::isnan(out.series.values[3](0)));
  EXPECT_NEAR(out.series.values[1](0), 0.05, 1e-15);
  EXPECT_EQ(out.series.values[2](0), 0.2);  // on a sample at the gap's edge: allowed, exact
  EXPECT_NEAR(out.series.values[4](0), 1.25, 1e-15);

  opt.in_gap = gt::RefusePolicy::Throw;
  EXPECT_NE(georeg::test::invalid_argument_message([&] { gt::interpolate(s, epochs, opt); }).find("epoch 3"),
            std::string::npos);

  // A stream that goes back in time is refused with its record.
  gt::ScalarSeries bad = s;
  bad.t_s[3] = 0.15;
  EXPECT_NE(georeg::test::invalid_argument_message([&] { gt::interpolate(bad, {0.05}); }).find("record 3"),
            std::string::npos);
}

TEST(Interpolation, SlerpReproducesConstantRateRotation) {
  // q(t) = q0 * exp(t * omega / 2): a constant body rate about a fixed axis. SLERP between two
  // samples of it is exact, so mid-epochs must agree to rounding.
  const Eigen::Quaterniond q0(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Vector3d axis = Eigen::Vector3d(-0.2, 0.5, 1.0).normalized();
  auto truth = [&](double t, double rate_rad_s) {
    return q0 * Eigen::Quaterniond(Eigen::AngleAxisd(rate_rad_s * t, axis));
  };
  for (const double rate_rad_s : {0.01, 0.8, 25.0}) {  // 25 rad/s at 10 Hz: 2.5 rad per step
    gt::AttitudeSeries s;
    s.name = "attitude";
    std::mt19937 rng(3);
    for (int i = 0; i <= 100; ++i) {
      Eigen::Quaterniond q = truth(0.1 * i, rate_rad_s);
      if (rng() % 2) q.coeffs() = -q.coeffs();  // same rotation, other sign: shortest path needed
      s.push_back(0.1 * i, q);
    }
    gt::validate_values(s);
    std::vector<double> mid;
    for (int i = 0; i < 100; ++i)
      for (double f : {0.5, 0.123, 0.9}) mid.push_back(0.1 * (i + f));
    const auto out = gt::interpolate(s, mid);
    ASSERT_TRUE(out.all_ok());
    double worst_rad = 0.0;
    for (std::size_t k = 0; k < mid.size(); ++k)
      worst_rad = std::max(worst_rad, angle_between(out.series.values[k], truth(mid[k], rate_rad_s)));
    std::printf("  slerp at %.2f rad/s: worst angle error %.3g rad\n", rate_rad_s, worst_rad);
    EXPECT_LT(worst_rad, 1e-12);
  }
  // Endpoints and sign.
  const Eigen::Quaterniond a = truth(0, 1), b = truth(1, 1);
  EXPECT_LT(angle_between(gt::slerp_shortest(a, b, 0.0), a), 1e-15);
  EXPECT_LT(angle_between(gt::slerp_shortest(a, Eigen::Quaterniond(-b.coeffs()), 1.0), b), 1e-15);
  EXPECT_LT(angle_between(gt::slerp_shortest(a, a, 0.5), a), 1e-15);
}

TEST(Interpolation, EquidistantResamplingCounts) {
  EXPECT_EQ(gt::equidistant_epochs(0.0, 10.0, 10.0).size(), 101u);
  EXPECT_EQ(gt::equidistant_epochs(0.0, 9.95, 2.0).size(), 20u);
  EXPECT_EQ(gt::equidistant_epochs(3.0, 3.0, 100.0).size(), 1u);
  const auto e = gt::equidistant_epochs(357697.8, 357697.8 + 60.0, 100.0);
  EXPECT_EQ(e.size(), 6001u);
  EXPECT_EQ(e.back(), 357697.8 + 60.0);
  EXPECT_NEAR(e[4321] - e[4320], 0.01, 1e-9);  // computed from k: no drift
  EXPECT_THROW(gt::equidistant_epochs(0, 1, 0), std::invalid_argument);
  EXPECT_THROW(gt::equidistant_epochs(1, 0, 10), std::invalid_argument);

  gt::ScalarSeries s;
  s.name = "speed";
  const std::vector<double> t = regular_times(1.0, 0.0125, 801);  // 80 Hz over 10 s
  for (double ti : t) s.push_back(ti, Eigen::Matrix<double, 1, 1>(3.0 * ti));
  const auto r = gt::resample(s, 25.0);
  EXPECT_EQ(r.series.size(), 251u);
  ASSERT_TRUE(r.all_ok());
  for (std::size_t k = 0; k < r.series.size(); ++k)
    EXPECT_NEAR(r.series.values[k](0), 3.0 * r.series.t_s[k], 1e-12);
  EXPECT_EQ(r.series.name, "speed");
}

TEST(Interpolation, NearestEventAlignment) {
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3, 1.0};
  const std::vector<double> events = {0.28, -0.01, 0.05, 0.62, 1.02, 2.0, 0.14};
  const gt::EventMatch m = gt::align_nearest(t, "cam", events, 0.03);
  const std::vector<std::ptrdiff_t> expected = {3, 0, -1, -1, 4, -1, -1};
  EXPECT_EQ(m.index, expected);
  EXPECT_EQ(m.num_matched, 3u);
  EXPECT_NEAR(m.dt_s[0], 0.02, 1e-12);
  EXPECT_TRUE(std::isnan(m.dt_s[2]));
  // 0.05 is halfway: the earlier sample wins at a wide tolerance.
  EXPECT_EQ(gt::align_nearest(t, "cam", {0.05}, 0.1).index[0], 0);
  EXPECT_THROW(gt::align_nearest(t, "cam", {0.1}, -1.0), std::invalid_argument);
}

// -------------------------------------------------------------------------------- latency ---

namespace {

/// A band-limited random signal: a uniform cubic B-spline through Gaussian knots 0.4 s apart
/// (spectrum mostly below ~1 Hz), evaluable at any time so delayed copies are exact.
struct SplineSignal {
  double knot_s = 0.4;
  double start_s = -5.0;
  std::vector<double> c;
  SplineSignal(std::uint32_t seed, double duration_s) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 2.0);
    c.resize(std::size_t(duration_s / knot_s) + 10);
    for (double& v : c) v = n(rng);
  }
  double operator()(double t) const {
    const double u = (t - start_s) / knot_s;
    const auto j = long(std::floor(u));
    const double x = u - double(j);
    // Uniform cubic B-spline basis weights (de Boor).
    const double b0 = (1 - x) * (1 - x) * (1 - x) / 6, b1 = (3 * x * x * x - 6 * x * x + 4) / 6;
    const double b2 = (-3 * x * x * x + 3 * x * x + 3 * x + 1) / 6, b3 = x * x * x / 6;
    auto at = [&](long i) { return c[std::size_t(std::clamp(i, 0L, long(c.size()) - 1))]; };
    return b0 * at(j - 1) + b1 * at(j) + b2 * at(j + 1) + b3 * at(j + 2);
  }
};

/// A sum of sinusoids (a speed profile's slow oscillations) with seed-dependent phases.
struct SineSumSignal {
  double phase[3];
  explicit SineSumSignal(std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0, 2 * georeg::kPi);
    for (double& p : phase) p = u(rng);
  }
  double operator()(double t) const {
    return 15.0 + 2.0 * std::sin(2 * georeg::kPi * 0.13 * t + phase[0]) +
           1.0 * std::sin(2 * georeg::kPi * 0.37 * t + phase[1]) + 0.5 * std::sin(2 * georeg::kPi * 0.71 * t + phase[2]);
  }
};

struct Pair {
  gt::ScalarSeries a, b;
};

/// a: 10 Hz, a(t) = 0.3 + 1.01 * s(t - tau) + noise 0.05 (GNSS-like: delayed, scaled, noisy);
/// b: 100 Hz, b(t) = s(t) + noise 0.02 (CAN/IMU-like). 60 s, grids offset by a random fraction.
Pair simulate(const std::function<double(double)>& s, double tau_s, std::uint32_t seed) {
  std::mt19937 rng(seed * 7919u + 1u);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> frac(0.0, 1.0);
  Pair p;
  p.a.name = "sim_gnss_10hz";
  p.b.name = "sim_can_100hz";
  const double a0 = 100.0 + 0.1 * frac(rng), b0 = 100.0 + 0.01 * frac(rng);
  for (int i = 0; i < 600; ++i) {
    const double t = a0 + 0.1 * i;
    p.a.push_back(t, Eigen::Matrix<double, 1, 1>(0.3 + 1.01 * s(t - tau_s) + 0.05 * n(rng)));
  }
  for (int i = 0; i < 6000; ++i) {
    const double t = b0 + 0.01 * i;
    p.b.push_back(t, Eigen::Matrix<double, 1, 1>(s(t) + 0.02 * n(rng)));
  }
  return p;
}

struct Signals {
  const char* name;
  std::function<std::function<double(double)>(std::uint32_t)> make;
};

const Signals kSignals[] = {
    {"band-limited random",
     [](std::uint32_t seed) -> std::function<double(double)> { return SplineSignal(seed, 200.0); }},
    {"sinusoid sum",
     [](std::uint32_t seed) -> std::function<double(double)> { return SineSumSignal(seed); }},
};

}  // namespace

TEST(Latency, RecoversKnownDelays) {
  for (const Signals& sig : kSignals) {
    std::uint32_t seed = 11;  // one noise realisation per case, so the eight cases are independent
    for (const double tau_s : {0.0, 0.07, 0.2, -0.35}) {
      const Pair p = simulate(sig.make(seed), tau_s, seed);
      ++seed;
      const gt::LatencyResult r = gt::estimate_latency(p.a, p.b);
      const double err_s = r.tau_s - tau_s;
      std::printf("  %-19s tau %+.2f s: error %+.3f ms, sigma %.3f ms, xcorr error %+.3f ms, "
                  "peak %.4f, scale %.4f, offset %.3f, %zu samples, %d it\n",
                  sig.name, tau_s, err_s * 1e3, r.sigma_s * 1e3, (r.tau_xcorr_s - tau_s) * 1e3,
                  r.correlation_peak, r.scale, r.offset, r.samples_used, r.iterations);
      ASSERT_TRUE(r.converged) << r.brief_report();
      EXPECT_LT(std::abs(err_s), 3 * r.sigma_s) << r.brief_report();
      EXPECT_LT(std::abs(err_s), 0.005) << r.brief_report();
      EXPECT_GT(r.sigma_s, 1e-5);  // a plausible, non-degenerate sigma
      EXPECT_LT(r.sigma_s, 0.005);
      EXPECT_NEAR(r.scale, 1.01, 0.005);
      EXPECT_NEAR(r.offset, 0.3, sig.name[0] == 's' ? 0.1 : 0.02);  // sine sum: mean 15 couples

      // Roles swapped (the dense stream as a): the same delay with the other sign.
      const gt::LatencyResult s = gt::estimate_latency(p.b, p.a);
      ASSERT_TRUE(s.converged) << s.brief_report();
      EXPECT_LT(std::abs(s.tau_s + tau_s), std::max(3 * s.sigma_s, 1e-4)) << s.brief_report();
      EXPECT_LT(std::abs(s.tau_s + tau_s), 0.005);
    }
  }
}

TEST(Latency, SigmaIsHonestOverSeeds) {
  // Monte Carlo: the formal sigma should cover the true error like a normal sigma does
  // (|err| < 2 sigma in 95 % of runs; >= 80 % demanded over 20 seeds), for every delay.
  for (const Signals& sig : kSignals) {
    for (const double tau_s : {0.0, 0.07, 0.2, -0.35}) {
      int within_2_sigma = 0;
      double sum_err = 0, sum_err2 = 0, sum_sigma = 0;
      const int kSeeds = 20;
      for (int seed = 100; seed < 100 + kSeeds; ++seed) {
        const Pair p = simulate(sig.make(std::uint32_t(seed)), tau_s, std::uint32_t(seed));
        const gt::LatencyResult r = gt::estimate_latency(p.a, p.b);
        ASSERT_TRUE(r.converged) << r.brief_report();
        const double err_s = r.tau_s - tau_s;
        within_2_sigma += std::abs(err_s) < 2 * r.sigma_s;
        sum_err += err_s;
        sum_err2 += err_s * err_s;
        sum_sigma += r.sigma_s;
      }
      std::printf("  %-19s tau %+.2f s, %d seeds: mean error %+.3f ms, rms error %.3f ms, "
                  "mean sigma %.3f ms, within 2 sigma %d\n",
                  sig.name, tau_s, kSeeds, sum_err / kSeeds * 1e3, std::sqrt(sum_err2 / kSeeds) * 1e3,
                  sum_sigma / kSeeds * 1e3, within_2_sigma);
      EXPECT_GE(within_2_sigma, 16);  // 80 %
      // And not absurdly pessimistic: the rms error is at least a third of the mean sigma.
      EXPECT_GT(std::sqrt(sum_err2 / kSeeds), sum_sigma / kSeeds / 3);
    }
  }
}

TEST(Latency, BadInputAndNonConvergence) {
  const Pair p = simulate(SplineSignal(5, 200.0), 0.1, 5);
  gt::ScalarSeries other = p.b;
  other.time_scale = gt::TimeScale::Unix;
  EXPECT_NE(georeg::test::invalid_argument_message([&] { gt::estimate_latency(p.a, other); }).find("time scales"),
            std::string::npos);
  gt::LatencyOptions opt;
  opt.max_lag_s = 40.0;  // the 60 s overlap cannot hold a +-40 s window
  EXPECT_NE(georeg::test::invalid_argument_message([&] { gt::estimate_latency(p.a, p.b, opt); }).find("too short"),
            std::string::npos);
  opt.max_lag_s = -1;
  EXPECT_NE(georeg::test::invalid_argument_message([&] { opt.validate(); }).find("max_lag_s"), std::string::npos);

  // A delay outside the window: reported, not an exception, and not "converged".
  const Pair far = simulate(SplineSignal(5, 200.0), 0.8, 5);
  const gt::LatencyResult r = gt::estimate_latency(far.a, far.b);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.termination.find("edge"), std::string::npos) << r.termination;

  // A NaN value is bad input, named with its record.
  gt::ScalarSeries nan_a = p.a;
  nan_a.values[42](0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(georeg::test::invalid_argument_message([&] { gt::estimate_latency(nan_a, p.b); }).find("record 42"),
            std::string::npos);

  // Constant streams: no correlation.
  gt::ScalarSeries ca = p.a, cb = p.b;
  for (auto& v : ca.values) v(0) = 1.0;
  for (auto& v : cb.values) v(0) = 2.0;
  EXPECT_FALSE(gt::estimate_latency(ca, cb).converged);
}

// ------------------------------------------------------------------------------------ npy ---

namespace {

const georeg::test::ScratchDir& npy_dir() {
  static const georeg::test::ScratchDir dir;
  return dir;
}

std::string write_npy(const std::string& name, const std::string& header_dict,
                      const std::vector<double>& data, int drop_bytes = 0) {
  const std::string path = npy_dir().file(name);
  std::string header = header_dict;
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string bytes = std::string("\x93NUMPY\x01\x00", 8);
  bytes += char(header.size() & 0xff);
  bytes += char(header.size() >> 8);
  bytes += header;
  for (double v : data) {
    std::uint64_t u;
    std::memcpy(&u, &v, 8);
    for (int k = 0; k < 8; ++k) bytes += char((u >> (8 * k)) & 0xff);
  }
  bytes.resize(bytes.size() - std::size_t(drop_bytes));
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

std::string npy_error(const std::string& path) {
  try {
    gt::read_npy(path);
  } catch (const georeg::io::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected io::InputError for " << path;
  return "";
}

}  // namespace

TEST(Npy, ReadsFloat64InBothOrdersAndRefusesTheRest) {
  const auto v1 = gt::read_npy(write_npy("v1.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }",
                                         {1.5, -2.0, 1e300}));
  EXPECT_EQ(v1.shape, (std::vector<std::size_t>{3}));
  EXPECT_EQ(v1.column(), (std::vector<double>{1.5, -2.0, 1e300}));

  // 2 x 3 matrix [[1 2 3] [4 5 6]] stored in C and in Fortran order.
  const auto c = gt::read_npy(write_npy("c.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }",
                                        {1, 2, 3, 4, 5, 6}));
  const auto f = gt::read_npy(write_npy("f.npy", "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 3), }",
                                        {1, 4, 2, 5, 3, 6}));
  EXPECT_EQ(c.data, f.data);
  EXPECT_EQ(c.rows(), 2u);
  EXPECT_EQ(c.cols(), 3u);
  EXPECT_EQ(f.at(1, 2), 6.0);
  EXPECT_EQ(f.column(1), (std::vector<double>{2, 5}));

  EXPECT_NE(npy_error(write_npy("f4.npy", "{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }", {1}))
                .find("dtype '<f4' not supported"),
            std::string::npos);
  EXPECT_NE(npy_error(write_npy("be.npy", "{'descr': '>f8', 'fortran_order': False, 'shape': (1,), }", {1}))
                .find("'>f8'"),
            std::string::npos);
  EXPECT_NE(npy_error(write_npy("3d.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (1, 1, 1), }", {1}))
                .find("3-D"),
            std::string::npos);
  EXPECT_NE(npy_error(write_npy("short.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }",
                                {1, 2, 3}, 5))
                .find("19 data bytes; shape needs 24"),
            std::string::npos);
  const std::string garbage = npy_dir().write("garbage.npy", "PK\x03\x04 not numpy");
  EXPECT_NE(npy_error(garbage).find("not a .npy file"), std::string::npos);
  EXPECT_NE(npy_error(npy_dir().file("missing.npy")).find("cannot open"), std::string::npos);
}

// ------------------------------------------------------------------------ comma2k19 (real) ---

namespace {

gt::ScalarSeries read_comma_stream(const std::string& folder, const std::string& name,
                                   std::size_t column) {
  const std::string base = georeg::test::data_path("trajectory/comma2k19_example1/original/" + folder);
  const gt::NpyArray t = gt::read_npy(base + "/t");
  const gt::NpyArray v = gt::read_npy(base + "/value");
  return gt::make_scalar_series(name, gt::TimeScale::DeviceBoot, t.column(), v.column(column));
}

}  // namespace

TEST(Comma2k19, CanSpeedTimeChecks) {
  const gt::ScalarSeries can = read_comma_stream("processed_log/CAN/speed", "can_speed", 0);
  gt::validate_values(can);
  const gt::TimeCheckReport r = gt::check_times(can);
  std::printf("  %s\n", r.brief_report().c_str());
  for (const gt::TimeGap& g : r.gaps)
    std::printf("    gap after record %zu: %.6f..%.6f s, %.1f ms\n", g.index, g.start_s, g.end_s,
                g.length_s * 1e3);
  // README: 4974 rows, 82.9 Hz mean, irregular dt 0.2-26 ms, strictly increasing, ~60 s.
  EXPECT_EQ(r.num_samples, 4974u);
  EXPECT_TRUE(r.monotonic());
  EXPECT_NEAR(r.mean_rate_hz, 82.9, 0.5);
  EXPECT_NEAR(r.end_s - r.start_s, 60.0, 0.1);
  EXPECT_LT(r.max_dt_s, 0.030);
  EXPECT_NO_THROW(gt::require_monotonic(can));
}

TEST(Comma2k19, UbloxSpeedLagsCanSpeed) {
  // Sanity on real sensors: README says the u-blox Doppler speed best matches CAN speed when taken
  // as 0.20 s old, with true/CAN scale 1.0089. Streams alone, no reference.
  const gt::ScalarSeries gnss = read_comma_stream("processed_log/GNSS/live_gnss_ublox", "ublox_speed", 2);
  const gt::ScalarSeries can = read_comma_stream("processed_log/CAN/speed", "can_speed", 0);
  std::printf("  %s\n", gt::check_times(gnss).brief_report().c_str());
  const gt::LatencyResult r = gt::estimate_latency(gnss, can);
  std::printf("  ublox speed vs CAN speed: %s\n", r.brief_report().c_str());
  ASSERT_TRUE(r.converged) << r.brief_report();
  EXPECT_NEAR(r.tau_s, 0.20, 0.05);
  EXPECT_NEAR(r.scale, 1.0089, 0.003);

  // Two speeds agree at rest, so the offset may be held at 0 (the README's fit is scale only).
  gt::LatencyOptions opt;
  opt.fit_offset = false;
  const gt::LatencyResult s = gt::estimate_latency(gnss, can, opt);
  std::printf("  same, offset fixed at 0:  %s\n", s.brief_report().c_str());
  ASSERT_TRUE(s.converged) << s.brief_report();
  EXPECT_NEAR(s.tau_s, 0.20, 0.05);
  EXPECT_NEAR(s.scale, 1.0089, 0.003);
  EXPECT_EQ(s.offset, 0.0);
}
