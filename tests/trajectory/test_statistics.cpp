// Distributions (normal, Student-t, incomplete beta) against closed forms and table values, the
// coverage of the confidence intervals by Monte Carlo, and the interval reduction on exact data.

#include "support/scratch_dir.hpp"
#include "core/constants.hpp"
#include "core/distributions.hpp"
#include "trajectory/time/interval_statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>

using namespace georeg::trajectory;

TEST(Distributions, NormalQuantileMatchesTableAndSymmetry) {
  EXPECT_NEAR(georeg::normal_quantile(0.975), 1.959963984540054, 1e-14);
  EXPECT_NEAR(georeg::normal_quantile(0.999), 3.090232306167814, 1e-13);
  EXPECT_NEAR(georeg::normal_quantile(0.5), 0.0, 1e-15);
  // Symmetry only where 1 - p is exact enough (at p = 1e-12 the rounding of 1 - p alone moves
  // the quantile by 3e-6); the CDF check holds deep in the tail too.
  for (double p : {1e-6, 0.01, 0.2, 0.4}) {
    EXPECT_NEAR(georeg::normal_quantile(p), -georeg::normal_quantile(1.0 - p), 1e-9 * std::max(1.0, std::abs(georeg::normal_quantile(p))));
  }
  for (double p : {1e-12, 1e-6, 0.01, 0.2, 0.4}) {
    EXPECT_NEAR(0.5 * std::erfc(-georeg::normal_quantile(p) / std::sqrt(2.0)), p, 1e-14 + 1e-12 * p);
  }
  EXPECT_THROW(georeg::normal_quantile(0.0), std::invalid_argument);
  EXPECT_THROW(georeg::normal_quantile(1.0), std::invalid_argument);
}

TEST(Distributions, IncompleteBetaClosedForms) {
  for (double x : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(georeg::incomplete_beta(1.0, 1.0, x), x, 1e-14);
    EXPECT_NEAR(georeg::incomplete_beta(3.0, 1.0, x), x * x * x, 1e-14);
    EXPECT_NEAR(georeg::incomplete_beta(1.0, 4.0, x), 1.0 - std::pow(1.0 - x, 4.0), 1e-14);
    EXPECT_NEAR(georeg::incomplete_beta(2.5, 7.0, x) + georeg::incomplete_beta(7.0, 2.5, 1.0 - x), 1.0, 1e-13);  // symmetry
  }
  EXPECT_THROW(georeg::incomplete_beta(0.0, 1.0, 0.5), std::invalid_argument);
}

TEST(Distributions, StudentTQuantileMatchesClosedFormsAndTables) {
  for (double p : {0.001, 0.025, 0.1, 0.3, 0.6, 0.9, 0.975, 0.9995}) {
    EXPECT_NEAR(georeg::student_t_quantile(p, 1.0), std::tan(georeg::kPi * (p - 0.5)), 1e-9 * std::max(1.0, std::abs(std::tan(georeg::kPi * (p - 0.5)))));
    EXPECT_NEAR(georeg::student_t_quantile(p, 2.0), (2 * p - 1) / std::sqrt(2 * p * (1 - p)), 1e-10);
    for (double dof : {3.0, 7.5, 29.0, 200.0}) {
      EXPECT_NEAR(georeg::student_t_cdf(georeg::student_t_quantile(p, dof), dof), p, 1e-12) << "p " << p << " dof " << dof;
    }
  }
  // Table values (e.g. ISO 16269-6 / any statistics table).
  EXPECT_NEAR(georeg::student_t_quantile(0.975, 10.0), 2.228138851986274, 1e-11);
  EXPECT_NEAR(georeg::student_t_quantile(0.975, 30.0), 2.042272456301238, 1e-11);
  EXPECT_NEAR(georeg::student_t_quantile(0.95, 5.0), 2.015048373333024, 1e-11);
  EXPECT_NEAR(georeg::student_t_quantile(0.975, 1e7), georeg::normal_quantile(0.975), 1e-6);
  EXPECT_THROW(georeg::student_t_quantile(0.5, 0.0), std::invalid_argument);
}

TEST(IntervalStatistics, ConfidenceIntervalsCoverTheMeanAtTheirLevel) {
  // 4000 intervals of 5 normal samples: the t-interval covers the true mean in 95 % of them
  // (binomial 99 % band 94.1-95.9 %); the normal interval, with sigma estimated, falls short.
  std::mt19937 rng(17);
  std::normal_distribution<double> g(3.0, 0.2);
  const int intervals = 4000, n = 5;
  std::vector<double> t, v;
  for (int k = 0; k < intervals; ++k) {
    for (int j = 0; j < n; ++j) {
      t.push_back(k + 0.1 * j);
      v.push_back(g(rng));
    }
  }
  const IntervalReduction r = reduce_by_interval("sim", t, v, {});
  ASSERT_EQ(r.intervals.size(), static_cast<std::size_t>(intervals));
  int covered_t = 0, covered_normal = 0;
  for (const IntervalStatistics& s : r.intervals) {
    ASSERT_EQ(s.count, static_cast<std::size_t>(n));
    covered_t += s.ci_t_low <= 3.0 && 3.0 <= s.ci_t_high;
    covered_normal += s.ci_normal_low <= 3.0 && 3.0 <= s.ci_normal_high;
  }
  const double ft = static_cast<double>(covered_t) / intervals, fn = static_cast<double>(covered_normal) / intervals;
  EXPECT_GT(ft, 0.941);
  EXPECT_LT(ft, 0.959);
  EXPECT_LT(fn, 0.91);  // about 0.88 for n = 5
}

TEST(IntervalStatistics, ExactValuesWeightsGapsAndBadInput) {
  const std::vector<double> t = {0.0, 0.5, 0.9, 1.2, 3.1, 3.4, 3.5, 3.6};
  const std::vector<double> v = {1.0, 2.0, 6.0, NAN, 4.0, 8.0, 2.0, 6.0};
  const std::vector<double> w = {1.0, 1.0, 2.0, 1.0, 1.0, 1.0, 1.0, 1.0};
  const IntervalReduction r = reduce_by_interval("speed", t, v, w);
  ASSERT_EQ(r.intervals.size(), 2u);  // [0,1) and [3,4); [1,2) has only the NaN; [2,3) nothing
  EXPECT_EQ(r.skipped_non_finite, 1u);
  const IntervalStatistics& a = r.intervals[0];
  EXPECT_EQ(a.count, 3u);
  EXPECT_DOUBLE_EQ(a.mean, 3.0);
  EXPECT_DOUBLE_EQ(a.weighted_mean, 15.0 / 4.0);
  EXPECT_DOUBLE_EQ(a.median, 2.0);
  EXPECT_DOUBLE_EQ(a.min, 1.0);
  EXPECT_DOUBLE_EQ(a.max, 6.0);
  EXPECT_NEAR(a.std_dev, std::sqrt(7.0), 1e-15);
  EXPECT_NEAR(a.ci_t_high - a.mean, georeg::student_t_quantile(0.975, 2.0) * std::sqrt(7.0 / 3.0), 1e-12);
  const IntervalStatistics& b = r.intervals[1];
  EXPECT_DOUBLE_EQ(b.t_begin_s, 3.0);
  EXPECT_DOUBLE_EQ(b.median, 5.0);  // even count: mean of the two middle values (4, 6)

  EXPECT_THROW(reduce_by_interval("speed", {0.0, 1.0, 0.5}, {1, 2, 3}, {}), std::invalid_argument);
  try {
    reduce_by_interval("speed", {0.0, 1.0, 0.5}, {1, 2, 3}, {});
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("speed: sample 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(reduce_by_interval("speed", {0.0}, {1.0, 2.0}, {}), std::invalid_argument);
  IntervalOptions bad;
  bad.interval_s = 0.0;
  EXPECT_THROW(reduce_by_interval("speed", t, v, {}, bad), std::invalid_argument);

  const georeg::test::ScratchDir scratch;
  const std::string path = scratch.file("intervals.csv");
  write_interval_csv(path, r);
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header.rfind("t_begin_s,t_end_s,count,mean,weighted_mean,median", 0), 0u);
  EXPECT_EQ(row.rfind("0,1,3,3,3.75,2,1,6,", 0), 0u) << row;
}

TEST(Distributions, ChiSquareMatchesClosedFormsAndTables) {
  // dof 2: F(x) = 1 - exp(-x/2) exactly; dof 1: F(x) = erf(sqrt(x/2)).
  for (double x : {0.01, 0.5, 2.0, 7.3, 40.0}) {
    EXPECT_NEAR(georeg::chi_square_cdf(x, 2.0), -std::expm1(-0.5 * x), 1e-14);
    EXPECT_NEAR(georeg::chi_square_cdf(x, 1.0), std::erf(std::sqrt(0.5 * x)), 1e-14);
  }
  EXPECT_EQ(georeg::chi_square_cdf(0.0, 3.0), 0.0);
  EXPECT_EQ(georeg::chi_square_cdf(-1.0, 3.0), 0.0);
  // Table values (any chi^2 table, 3 decimals; the 1-D ones are z^2 to full precision).
  EXPECT_NEAR(georeg::chi_square_quantile(0.95, 1.0), 3.841458820694124, 1e-11);
  EXPECT_NEAR(georeg::chi_square_quantile(0.95, 2.0), 5.991464547107979, 1e-11);
  EXPECT_NEAR(georeg::chi_square_quantile(0.95, 3.0), 7.814727903251178, 1e-10);
  EXPECT_NEAR(georeg::chi_square_quantile(0.95, 10.0), 18.307038053275146, 1e-10);
  EXPECT_NEAR(georeg::chi_square_quantile(0.99, 2.0), 9.210340371976184, 1e-11);
  EXPECT_NEAR(georeg::chi_square_quantile(0.025, 100.0), 74.22192747492, 1e-6);
  EXPECT_NEAR(georeg::chi_square_quantile(0.975, 100.0), 129.56119718583, 1e-6);
  for (double p : {1e-6, 0.01, 0.3, 0.5, 0.9, 0.999999}) {
    for (double dof : {0.5, 1.0, 4.0, 17.5, 1000.0}) {
      EXPECT_NEAR(georeg::chi_square_cdf(georeg::chi_square_quantile(p, dof), dof), p, 1e-12 * std::max(1.0, 1e3 * p))
          << "p " << p << " dof " << dof;
    }
  }
  EXPECT_THROW(georeg::chi_square_quantile(1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(georeg::chi_square_cdf(1.0, 0.0), std::invalid_argument);
}

TEST(Distributions, NoncentralityForPowerIsBaardasLambda0) {
  const double lambda1 = georeg::noncentrality_for_power(0.001, 0.80, 1.0);
  RecordProperty("lambda0_alpha0.001_power0.80", std::to_string(lambda1));
  EXPECT_NEAR(lambda1, 17.07, 0.005);  // Baarda (1968)
  // 1-D closed form (z_{1-alpha/2} + z_power)^2; the far tail it neglects is Phi(-7.4) ~ 1e-13.
  const double z = georeg::normal_quantile(1.0 - 0.0005) + georeg::normal_quantile(0.80);
  EXPECT_NEAR(lambda1, z * z, 1e-6);
  const double z05 = georeg::normal_quantile(0.975) + georeg::normal_quantile(0.80);
  EXPECT_NEAR(georeg::noncentrality_for_power(0.05, 0.80, 1.0), z05 * z05, 1e-3);  // 7.85
  // dof 2: the power P(chi'^2(2, lambda) > chi^2(2, 0.999)) = 0.800000012 at lambda 19.662386, checked
  // here by Simpson integration of the Rice density (independent of the Poisson mixture used).
  const double lambda2 = georeg::noncentrality_for_power(0.001, 0.80, 2.0);
  const double lambda3 = georeg::noncentrality_for_power(0.001, 0.80, 3.0);
  EXPECT_NEAR(lambda2, 19.662386, 1e-4);
  EXPECT_GT(lambda2, lambda1);
  EXPECT_GT(lambda3, lambda2);
  RecordProperty("lambda0_dof2_dof3", std::to_string(lambda2) + " " + std::to_string(lambda3));
  EXPECT_THROW(georeg::noncentrality_for_power(0.0, 0.8, 1.0), std::invalid_argument);
}
