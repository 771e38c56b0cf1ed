// Graduated non-convexity with a truncated-least-squares cost (registration/coarse/gnc_tls.hpp):
// exact recovery of a rigid transform from noise-free correspondences, half of them outliers.

#include "pipeline/simulation/random_pose.hpp"
#include "registration/coarse/gnc_tls.hpp"
#include "coarse_test_support.hpp"
#include "support/pose_error.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <random>
#include <vector>

using namespace georeg;
using namespace georeg::registration;
using namespace georeg::simulation;

namespace {

using test::synthetic_correspondences;

}  // namespace

TEST(GncTls, RecoversTheTransformWithHalfOutliers) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Isometry3d T = random_rigid_so3(rng, 5.0);
    std::vector<Eigen::Vector3d> a, b;
    synthetic_correspondences(rng, 200, 0.5, 0.0, T, a, b);  // noise-free: recovery must be exact
    GncOptions o;
    o.noise_bound = 0.05;
    Eigen::Isometry3d est;
    const GncResult r = gnc_tls_rigid(a, b, o, est);
    const test::PoseError e = test::pose_error(est, T);
    EXPECT_LT(e.rotation_deg, 1e-6) << "trial " << trial;
    EXPECT_LT(e.translation_m, 1e-8) << "trial " << trial;
    std::size_t in = 0;
    for (std::size_t i = 0; i < 100; ++i) in += r.weights[i] == 1.0;
    EXPECT_EQ(in, 100u);
    EXPECT_TRUE(r.converged);
  }
}
