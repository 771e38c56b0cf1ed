// The robust global solvers behind solve() (registration/coarse/robust_global.hpp: maximum clique
// + GNC-TLS, and RANSAC): recovery with 90 % outliers, reproducibility for a seed and any thread
// count, and invalid results with a reason for outliers only or too many correspondences.

#include "pipeline/simulation/random_pose.hpp"
#include "registration/coarse/robust_global.hpp"
#include "coarse_test_support.hpp"
#include "support/pose_error.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

using namespace georeg;
using namespace georeg::registration;
using namespace georeg::simulation;

namespace {

using test::synthetic_correspondences;

}  // namespace

class SolverOnSynthetic : public ::testing::TestWithParam<CoarseSolver> {};

TEST_P(SolverOnSynthetic, RecoversTheTransformWithNinetyPercentOutliers) {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Isometry3d T = random_rigid_so3(rng, 5.0);
    std::vector<Eigen::Vector3d> a, b;
    synthetic_correspondences(rng, 500, 0.9, 0.01, T, a, b);
    RobustSolverOptions o;
    o.solver = GetParam();
    o.noise_bound = 0.05;
    o.seed = 100 + trial;
    const CoarseResult r = solve(a, b, o);
    const test::PoseError e = test::pose_error(r.T_target_source, T);
    EXPECT_TRUE(r.valid) << r.brief_report();
    EXPECT_LT(e.rotation_deg, 0.2) << "trial " << trial;
    EXPECT_LT(e.translation_m, 0.02) << "trial " << trial;
    std::size_t true_in = 0;
    for (std::uint32_t i : r.inliers) true_in += i < 50;
    EXPECT_GE(true_in, 48u);
    EXPECT_LE(r.inliers.size(), true_in + 2);
    // Reproducible for a seed, and the same for any thread count.
    o.threads = 2;
    const CoarseResult r2 = solve(a, b, o);
    EXPECT_EQ(r2.T_target_source.matrix(), r.T_target_source.matrix());
    EXPECT_EQ(r2.inliers, r.inliers);
  }
}

TEST_P(SolverOnSynthetic, OnlyOutliersAreReportedInvalid) {
  std::mt19937 rng(29);
  std::vector<Eigen::Vector3d> a, b;
  synthetic_correspondences(rng, 300, 1.0, 0.0, Eigen::Isometry3d::Identity(), a, b);
  RobustSolverOptions o;
  o.solver = GetParam();
  o.noise_bound = 0.05;
  o.ransac_max_iterations = 20000;
  const CoarseResult r = solve(a, b, o);
  EXPECT_FALSE(r.valid) << r.brief_report();
  EXPECT_FALSE(r.message.empty());
}

TEST(MaxCliqueTls, TooManyCorrespondencesAreRefusedWithAReason) {
  std::mt19937 rng(31);
  std::vector<Eigen::Vector3d> a, b;
  synthetic_correspondences(rng, 200, 0.5, 0.0, Eigen::Isometry3d::Identity(), a, b);
  RobustSolverOptions o;
  o.noise_bound = 0.05;
  o.clique_max_correspondences = 100;
  const CoarseResult r = solve(a, b, o);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.message.find("clique_max_correspondences"), std::string::npos) << r.message;
}

INSTANTIATE_TEST_SUITE_P(Solvers, SolverOnSynthetic, ::testing::Values(CoarseSolver::MaxCliqueTls, CoarseSolver::Ransac),
                         [](const auto& info) { return std::string(to_string(info.param)); });
