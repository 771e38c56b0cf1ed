// Point covariances and normals (registration/preprocess/covariance.hpp) of a plane at UTM scale:
// normals along the plane normal, the regularised eigenvalue along it.

#include "registration/preprocess/covariance.hpp"
#include "registration/search/kdtree.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <random>
#include <vector>

using namespace georeg;
using namespace georeg::registration;

TEST(Covariance, PlanePointsGiveNormalAlongPlaneNormal) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d nrm = Eigen::Vector3d(1, 2, 2).normalized();
  const Eigen::Vector3d a = nrm.unitOrthogonal(), b = nrm.cross(a);
  std::vector<Eigen::Vector3d> pts(500);
  for (auto& p : pts) p = Eigen::Vector3d(500000, 5400000, 300) + 3 * u(rng) * a + 3 * u(rng) * b;
  const KdTree tree(pts);
  const auto covs = estimate_covariances(pts, tree);
  const auto normals = normals_from_covariances(pts, covs, Eigen::Vector3d(500000, 5400000, 300) + 10 * nrm);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_GT(normals[i].dot(nrm), 0.999999);
    EXPECT_NEAR(nrm.dot(covs[i] * nrm), 1e-3, 1e-6);  // regularised eigenvalue along the normal
  }
}
