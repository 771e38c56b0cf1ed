// tested_update (trajectory/estimation/kalman_update.hpp) against closed-form numbers: the scalar and 2-D
// Kalman update, global test, w-test, Baarda's MDB, and data snooping excluding a planted outlier.

#include "core/distributions.hpp"
#include "trajectory/estimation/kalman_update.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace georeg::trajectory;

TEST(TestedUpdate, ScalarCaseMatchesClosedForm) {
  // x- = 0, P- = 4, one observation with R = 1 and d = 1: Q_dd = 5, K = 4/5, P+ = P R / (P + R).
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  Eigen::MatrixXd P = Eigen::MatrixXd::Constant(1, 1, 4.0);
  const UpdateTest t = tested_update(x, P, Eigen::VectorXd::Constant(1, 1.0), Eigen::MatrixXd::Identity(1, 1),
                                     Eigen::MatrixXd::Identity(1, 1), TestLevels{});
  EXPECT_NEAR(x(0), 0.8, 1e-15);
  EXPECT_NEAR(P(0, 0), 0.8, 1e-15);
  EXPECT_NEAR(t.global_statistic, 0.2, 1e-15);  // d^2 / Q_dd
  EXPECT_NEAR(t.global_critical, georeg::chi_square_quantile(0.99, 1.0), 1e-12);
  EXPECT_NEAR(t.global_critical, 6.634896601021214, 1e-10);
  EXPECT_TRUE(t.global_passed);
  ASSERT_EQ(t.w.size(), 1u);
  EXPECT_NEAR(t.w[0], 1.0 / std::sqrt(5.0), 1e-15);  // d / sigma_d
  EXPECT_NEAR(t.w_critical, 3.290526731491926, 1e-12);
  // MDB of a 1-D observation = sqrt(lambda0) sigma_d, lambda0 = 17.07 (alpha 0.001, power 0.80).
  EXPECT_NEAR(t.mdb[0], std::sqrt(17.0746) * std::sqrt(5.0), 1e-3);
  EXPECT_EQ(t.dof, 1u);
  EXPECT_TRUE(t.updated);
  EXPECT_EQ(t.num_excluded, 0u);
}

TEST(TestedUpdate, TwoDimensionalCasesMatchClosedForm) {
  {  // independent states observed directly: Q_dd = diag(2, 3), K = diag(1/2, 2/3)
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
    Eigen::MatrixXd P = Eigen::Vector2d(1.0, 2.0).asDiagonal();
    const UpdateTest t = tested_update(x, P, Eigen::Vector2d(1.0, 3.0), Eigen::MatrixXd::Identity(2, 2),
                                       Eigen::MatrixXd::Identity(2, 2), TestLevels{});
    EXPECT_NEAR(x(0), 0.5, 1e-15);
    EXPECT_NEAR(x(1), 2.0, 1e-15);
    EXPECT_NEAR(P(0, 0), 0.5, 1e-15);
    EXPECT_NEAR(P(1, 1), 2.0 / 3.0, 1e-15);
    EXPECT_NEAR(P(0, 1), 0.0, 1e-15);
    EXPECT_NEAR(t.global_statistic, 0.5 + 3.0, 1e-14);
    EXPECT_NEAR(t.global_critical, 9.210340371976184, 1e-10);
    EXPECT_NEAR(t.w[0], 1.0 / std::sqrt(2.0), 1e-15);
    EXPECT_NEAR(t.w[1], 3.0 / std::sqrt(3.0), 1e-15);
  }
  {  // correlated states, one observation of the first: the second moves through the correlation
    Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
    Eigen::MatrixXd P(2, 2);
    P << 2.0, 1.0, 1.0, 2.0;
    Eigen::MatrixXd H(1, 2);
    H << 1.0, 0.0;
    const UpdateTest t = tested_update(x, P, Eigen::VectorXd::Constant(1, 3.0), H, Eigen::MatrixXd::Identity(1, 1),
                                       TestLevels{});
    EXPECT_NEAR(x(0), 2.0, 1e-14);  // K = (2/3, 1/3)
    EXPECT_NEAR(x(1), 1.0, 1e-14);
    EXPECT_NEAR(P(0, 0), 2.0 / 3.0, 1e-14);
    EXPECT_NEAR(P(0, 1), 1.0 / 3.0, 1e-14);
    EXPECT_NEAR(P(1, 0), 1.0 / 3.0, 1e-14);
    EXPECT_NEAR(P(1, 1), 5.0 / 3.0, 1e-14);
    EXPECT_NEAR(t.global_statistic, 3.0, 1e-14);  // 9 / 3
  }
}

TEST(TestedUpdate, SnoopingExcludesThePlantedOutlier) {
  // Three observations of one state, sigma 0.1; the third is 5 m off.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(1);
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(1, 1);
  const Eigen::MatrixXd H = Eigen::MatrixXd::Ones(3, 1);
  const Eigen::MatrixXd R = 0.01 * Eigen::MatrixXd::Identity(3, 3);
  const Eigen::Vector3d d(0.1, -0.05, 5.0);
  const UpdateTest t = tested_update(x, P, d, H, R, TestLevels{});
  EXPECT_FALSE(t.global_passed);
  EXPECT_EQ(t.num_excluded, 1u);
  EXPECT_TRUE(t.excluded[2]);
  EXPECT_FALSE(t.excluded[0]);
  EXPECT_FALSE(t.excluded[1]);
  EXPECT_GT(std::abs(t.w[2]), t.w_critical);
  EXPECT_EQ(t.dof, 2u);
  EXPECT_LE(t.final_statistic, t.final_critical);
  // Update on the two kept ones: x+ = (sum d_i / sigma^2) / (1 / P + 2 / sigma^2), P+ = 1 / (1 + 200).
  EXPECT_NEAR(x(0), 5.0 / 201.0, 1e-14);
  EXPECT_NEAR(P(0, 0), 1.0 / 201.0, 1e-15);

  // Without snooping the outlier is kept (and pulls the state); max_exclusions caps the loop.
  Eigen::VectorXd x2 = Eigen::VectorXd::Zero(1);
  Eigen::MatrixXd P2 = Eigen::MatrixXd::Identity(1, 1);
  TestLevels no_snoop;
  no_snoop.snooping = false;
  const UpdateTest t2 = tested_update(x2, P2, d, H, R, no_snoop);
  EXPECT_EQ(t2.num_excluded, 0u);
  EXPECT_NEAR(x2(0), 5.05 / 301.0 * 100.0, 1e-12);

  // A single observation that fails: by default it cannot be excluded (all but one), with
  // max_exclusions = 1 it is, and the state stays untouched.
  Eigen::VectorXd x3 = Eigen::VectorXd::Zero(1);
  Eigen::MatrixXd P3 = Eigen::MatrixXd::Identity(1, 1);
  TestLevels one;
  one.max_exclusions = 1;
  const UpdateTest t3 = tested_update(x3, P3, Eigen::VectorXd::Constant(1, 50.0), Eigen::MatrixXd::Identity(1, 1),
                                      Eigen::MatrixXd::Identity(1, 1), one);
  EXPECT_FALSE(t3.updated);
  EXPECT_EQ(t3.dof, 0u);
  EXPECT_EQ(x3(0), 0.0);
  EXPECT_EQ(P3(0, 0), 1.0);
}

TEST(TestedUpdate, BadInputThrows) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2);
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd H = Eigen::MatrixXd::Identity(2, 2);
  EXPECT_THROW(tested_update(x, P, Eigen::VectorXd::Zero(3), H, Eigen::MatrixXd::Identity(2, 2), {}),
               std::invalid_argument);
  EXPECT_THROW(tested_update(x, P, Eigen::VectorXd::Zero(2), H, Eigen::MatrixXd::Identity(3, 3), {}),
               std::invalid_argument);
  Eigen::MatrixXd P0 = Eigen::MatrixXd::Zero(2, 2);  // Q_dd = 0 + R, R singular -> not positive definite
  EXPECT_THROW(tested_update(x, P0, Eigen::VectorXd::Zero(2), H, Eigen::MatrixXd::Zero(2, 2), {}),
               std::invalid_argument);
  Eigen::VectorXd dn(2);
  dn << 1.0, std::nan("");
  EXPECT_THROW(tested_update(x, P, dn, H, Eigen::MatrixXd::Identity(2, 2), {}), std::invalid_argument);
}
