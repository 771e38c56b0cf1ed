// Unit tests of the registration building blocks, with exact truth: Lie algebra, kernels, voxel
// hash, downsampling, KD-tree against brute force, covariances, point Jacobians (numerically),
// exact recovery of a known transform on a simulated scene, degenerate input and determinism.

#include "support/expect_error.hpp"
#include "core/constants.hpp"
#include "registration/preprocess/covariance.hpp"
#include "registration/search/kdtree.hpp"
#include "core/se3.hpp"
#include "registration/factors/linear_system.hpp"
#include "registration/preprocess/preprocess.hpp"
#include "registration/fine/registration.hpp"
#include "registration/factors/robust_kernel.hpp"
#include "registration/search/voxel_hash.hpp"
#include "registration/search/voxel_map.hpp"
#include "support/pose_error.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <limits>
#include <random>

using namespace georeg;
using namespace georeg::registration;

namespace {

/// A non-degenerate simulated scene: a floor, two walls, a sphere and a box, sampled randomly.
io::PointCloud simulated_scene(std::size_t n_per_part, unsigned seed, double noise = 0.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 1.0);
  io::PointCloud c;
  for (std::size_t i = 0; i < n_per_part; ++i) {
    c.points.emplace_back(10 * u(rng) - 5, 10 * u(rng) - 5, 0.0);        // floor
    c.points.emplace_back(-5.0, 10 * u(rng) - 5, 3 * u(rng));            // wall x = -5
    c.points.emplace_back(10 * u(rng) - 5, 5.0, 3 * u(rng));             // wall y = 5
    Eigen::Vector3d s(g(rng), g(rng), g(rng));
    c.points.push_back(Eigen::Vector3d(1.5, -1.0, 1.0) + 0.8 * s.normalized());  // sphere
    const int face = static_cast<int>(u(rng) * 3);                       // box top and two sides
    const double a = u(rng), b = u(rng);
    if (face == 0) c.points.emplace_back(2 + a, 2 + b, 1.0);
    else if (face == 1) c.points.emplace_back(2.0, 2 + a, b);
    else c.points.emplace_back(2 + a, 2.0, b);
  }
  if (noise > 0.0) {
    for (auto& p : c.points) p += noise * Eigen::Vector3d(g(rng), g(rng), g(rng));
  }
  return c;
}

}  // namespace

TEST(Lie, ExpOfSmallAndLargeRotationsIsOrthonormal) {
  for (double angle : {0.0, 1e-9, 1e-4, 0.5, 3.0}) {
    Vector6d xi;
    xi << angle, -0.3 * angle, 0.2 * angle, 1.0, 2.0, 3.0;
    const Eigen::Isometry3d T = se3_exp(xi);
    EXPECT_LT((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-12);
  }
  Vector6d xi = Vector6d::Zero();
  xi.tail<3>() << 1, 2, 3;
  EXPECT_LT((se3_exp(xi).translation() - Eigen::Vector3d(1, 2, 3)).norm(), 1e-15);
}

TEST(Lie, PointJacobianMatchesNumericalDerivative) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() << 4, -5, 6;
  const Eigen::Vector3d p(1.5, -0.5, 2.0);
  const Eigen::Matrix<double, 3, 6> J = point_jacobian(T.linear(), p);
  const double h = 1e-7;
  for (int k = 0; k < 6; ++k) {
    Vector6d d = Vector6d::Zero();
    d(k) = h;
    const Eigen::Vector3d num = ((T * se3_exp(d)) * p - (T * se3_exp(-d)) * p) / (2 * h);
    EXPECT_LT((num - J.col(k)).norm(), 1e-6) << "column " << k;
  }
}

TEST(RobustKernel, WeightIsDerivativeOfRhoOverResidual) {
  for (RobustKernel type : {RobustKernel::None, RobustKernel::Huber, RobustKernel::Cauchy, RobustKernel::GemanMcClure}) {
    const KernelSpec k{type, 0.7};
    for (double r : {0.1, 0.5, 1.0, 3.0}) {
      const double h = 1e-6;
      const double drho = (kernel_rho(k, (r + h) * (r + h)) - kernel_rho(k, (r - h) * (r - h))) / (2 * h);
      EXPECT_NEAR(kernel_weight(k, r * r), drho / r, 1e-6) << to_string(type) << " r=" << r;
    }
  }
  EXPECT_THROW(parse_kernel("tukey"), std::invalid_argument);
}

TEST(VoxelHash, FindsEveryInsertedKeyIncludingNegativeAndUtmScale) {
  VoxelHash hash(4);
  std::vector<VoxelKey> keys;
  for (int i = -300; i < 300; ++i) keys.push_back({i, -2 * i, 54000000 + i});
  for (std::size_t i = 0; i < keys.size(); ++i) {
    bool inserted = false;
    EXPECT_EQ(hash.insert(keys[i], inserted), i);
    EXPECT_TRUE(inserted);
  }
  bool inserted = true;
  EXPECT_EQ(hash.insert(keys[17], inserted), 17u);
  EXPECT_FALSE(inserted);
  for (std::size_t i = 0; i < keys.size(); ++i) EXPECT_EQ(hash.find(keys[i]), i);
  EXPECT_EQ(hash.find({1, 1, 1}), VoxelHash::kNone);
}

TEST(Preprocess, VoxelDownsampleGivesCentroidsPerVoxel) {
  io::PointCloud c;
  c.points = {{0.1, 0.1, 0.1}, {0.3, 0.3, 0.3}, {1.5, 0.5, 0.5}, {-0.5, 0.5, 0.5},
              {std::numeric_limits<double>::quiet_NaN(), 0, 0}};
  c.intensity = {1.0f, 3.0f, 5.0f, 7.0f, 9.0f};
  const io::PointCloud d = voxel_downsample(c, 1.0);
  ASSERT_EQ(d.size(), 3u);  // NaN skipped; first two share voxel (0,0,0)
  EXPECT_LT((d.points[0] - Eigen::Vector3d(0.2, 0.2, 0.2)).norm(), 1e-15);
  EXPECT_FLOAT_EQ(d.intensity[0], 2.0f);
  EXPECT_LT((d.points[2] - Eigen::Vector3d(-0.5, 0.5, 0.5)).norm(), 1e-15);
  EXPECT_THROW(voxel_downsample(c, 0.0), std::invalid_argument);
}

TEST(Preprocess, VoxelDownsampleKeepsPrecisionAtUtmScale) {
  io::PointCloud c;
  for (int i = 0; i < 1000; ++i) c.points.emplace_back(500000.0 + 0.01 * i, 5400000.0 + 0.013 * i, 300.0);
  const io::PointCloud d = voxel_downsample(c, 0.25);
  double sum = 0.0;
  for (const auto& p : d.points) sum += p.x();
  EXPECT_GT(d.size(), 40u);
  EXPECT_NEAR(sum / d.size(), 500000.0 + 0.01 * 499.5, 0.2);
}

TEST(Preprocess, VoxelPyramidLevelsEqualDirectDownsampling) {
  io::PointCloud c = simulated_scene(2000, 4, 0.01);
  for (auto& p : c.points) p -= Eigen::Vector3d(0.37, 0.11, 0.05);  // negative voxel indices too
  const Eigen::Vector3d origin(500000.0, 5400000.0, 300.0);
  io::PointCloud shifted = c;
  for (auto& p : shifted.points) p += origin;
  const auto pyramid = voxel_pyramid(shifted.points, 0.1, 3, origin);
  ASSERT_EQ(pyramid.size(), 3u);
  for (int l = 0; l < 3; ++l) {
    auto direct = voxel_downsample(c, 0.1 * (1 << l)).points;
    auto level = pyramid[static_cast<std::size_t>(l)];
    ASSERT_EQ(level.size(), direct.size()) << "level " << l;
    auto less = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    };
    std::sort(level.begin(), level.end(), less);
    std::sort(direct.begin(), direct.end(), less);
    for (std::size_t i = 0; i < level.size(); ++i) EXPECT_LT((level[i] - direct[i]).norm(), 1e-9) << "level " << l;
  }
}

TEST(Preprocess, RangeCropAndStatisticalOutliers) {
  io::PointCloud c = simulated_scene(500, 3);
  const std::size_t n = c.size();
  c.points.emplace_back(40, 40, 40);
  c.points.emplace_back(-30, 20, 10);
  const io::PointCloud cropped = range_crop(c, 0.0, 20.0);
  EXPECT_EQ(cropped.size(), n);
  const io::PointCloud clean = remove_statistical_outliers(c, 10, 3.0, 2);
  ASSERT_GE(clean.size(), n - n / 50);
  for (const auto& p : clean.points) EXPECT_LT(p.norm(), 20.0);
}

TEST(KdTree, NearestKnnAndUnorderedKnnAgreeWithBruteForce) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10, 10);
  std::vector<Eigen::Vector3d> pts(2000);
  for (auto& p : pts) p = {u(rng), u(rng), u(rng)};
  const KdTree tree(pts);
  std::uint32_t idx[8];
  double d2[8];
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3d query(u(rng), u(rng), u(rng));
    std::vector<std::pair<double, std::uint32_t>> brute;
    for (std::uint32_t i = 0; i < pts.size(); ++i) brute.emplace_back((pts[i] - query).squaredNorm(), i);
    std::sort(brute.begin(), brute.end());
    std::uint32_t j;
    double dist;
    ASSERT_TRUE(tree.nearest(query, j, dist));
    EXPECT_EQ(j, brute[0].second);
    EXPECT_DOUBLE_EQ(dist, brute[0].first);
    // A gate below the nearest distance finds nothing; above it finds the same point.
    EXPECT_FALSE(tree.nearest(query, j, dist, brute[0].first * 0.999));
    ASSERT_TRUE(tree.nearest(query, j, dist, brute[0].first * 1.001));
    EXPECT_EQ(j, brute[0].second);
    ASSERT_EQ(tree.knn(query, 8, idx, d2), 8u);
    for (int k = 0; k < 8; ++k) EXPECT_DOUBLE_EQ(d2[k], brute[k].first);
    // A bound between the 6th and 7th distance keeps exactly six.
    ASSERT_EQ(tree.knn(query, 8, idx, d2, 0.5 * (brute[5].first + brute[6].first)), 6u);
    for (int k = 0; k < 6; ++k) EXPECT_EQ(idx[k], brute[k].second);
    // knn_unordered: the same k nearest within the bound, in any order.
    for (const double bound : {std::numeric_limits<double>::infinity(), 4.0}) {
      std::uint32_t ui[40];
      double ud[40];
      std::vector<std::pair<double, std::uint32_t>> got, want;
      for (std::size_t k = 0, n = tree.knn_unordered(query, 40, ui, ud, bound); k < n; ++k) got.emplace_back(ud[k], ui[k]);
      for (const auto& b : brute)
        if (b.first < bound && want.size() < 40) want.push_back(b);
      std::sort(got.begin(), got.end());
      EXPECT_EQ(got, want);
    }
  }
}

TEST(VoxelMap, NearestAgreesWithBruteForceWithinOneCell) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-10, 10);
  std::vector<Eigen::Vector3d> pts(3000);
  for (auto& p : pts) p = {u(rng), u(rng), 0.2 * u(rng)};
  const double cell = 0.8;
  const VoxelMap map(pts, cell);
  int found_count = 0;
  for (int q = 0; q < 500; ++q) {
    const Eigen::Vector3d query(u(rng), u(rng), 0.2 * u(rng));
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t best_i = 0;
    for (std::uint32_t i = 0; i < pts.size(); ++i) {
      const double d = (pts[i] - query).squaredNorm();
      if (d < best) best = d, best_i = i;
    }
    std::uint32_t j = VoxelMap::kNoHint;
    double d2 = 0.0;
    const bool found = map.nearest(query, j, d2, cell * cell);
    EXPECT_EQ(found, best < cell * cell);
    if (found) {
      ++found_count;
      EXPECT_EQ(j, best_i);
      EXPECT_DOUBLE_EQ(d2, best);
      // A hint (any point) never makes the answer worse, and the right hint returns itself.
      std::uint32_t hint = best_i;
      ASSERT_TRUE(map.nearest_hinted(query, hint, d2, cell * cell));
      EXPECT_EQ(hint, best_i);
    }
  }
  EXPECT_GT(found_count, 100);
}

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

class ExactRecovery : public ::testing::TestWithParam<Method> {};

TEST_P(ExactRecovery, RecoversKnownTransformOfSimulatedScene) {
  const io::PointCloud target = simulated_scene(3000, 1);
  Eigen::Isometry3d T_true = Eigen::Isometry3d::Identity();
  T_true.linear() = Eigen::AngleAxisd(4.0 * kPi / 180.0, Eigen::Vector3d(0.2, 0.3, 1).normalized()).toRotationMatrix();
  T_true.translation() << 0.25, -0.15, 0.05;
  const io::PointCloud source = target.transformed(T_true.inverse());  // p_target = T_true p_source

  RegistrationOptions opt;
  opt.method = GetParam();
  opt.voxel_size = 0.0;  // same samples in both clouds: the optimum is exact
  opt.max_correspondence_distance = 0.5;
  opt.ndt_resolution = 0.5;
  const RegistrationResult r = register_clouds(source, target, Eigen::Isometry3d::Identity(), opt);
  const test::PoseError e = test::pose_error(r.T_target_source, T_true);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_FALSE(r.degenerate);
  // NDT fits distributions, not points: its optimum is close to, not at, the truth.
  const bool ndt = GetParam() == Method::NDT;
  EXPECT_LT(e.rotation_deg, ndt ? 0.05 : 1e-5) << to_string(GetParam());
  EXPECT_LT(e.translation_m, ndt ? 0.005 : 1e-6) << to_string(GetParam());
  EXPECT_GT(r.fitness, 0.99);
  // Information: symmetric positive definite; covariance consistent with the exact fit.
  EXPECT_LT((r.information - r.information.transpose()).norm(), 1e-6 * r.information.norm());
  Eigen::SelfAdjointEigenSolver<Matrix6d> eig(r.information);
  EXPECT_GT(eig.eigenvalues()(0), 0.0);
}

INSTANTIATE_TEST_SUITE_P(AllMethods, ExactRecovery,
                         ::testing::Values(Method::PointToPoint, Method::PointToPlane, Method::GICP, Method::NDT),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(Degenerate, SinglePlaneIsFlaggedForEveryMethod) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-5, 5);
  std::normal_distribution<double> g(0.0, 0.002);
  io::PointCloud plane;
  for (int i = 0; i < 20000; ++i) plane.points.emplace_back(u(rng), u(rng), g(rng));
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() << 0.3, 0.2, 0.05;
  for (Method m : {Method::PointToPoint, Method::PointToPlane, Method::GICP, Method::NDT}) {
    RegistrationOptions opt;
    opt.method = m;
    opt.voxel_size = 0.1;
    const RegistrationResult r = register_clouds(plane.transformed(shift), plane, Eigen::Isometry3d::Identity(), opt);
    EXPECT_TRUE(r.degenerate) << to_string(m) << " ratio " << r.degeneracy_ratio;
    EXPECT_FALSE(r.converged) << to_string(m);
    EXPECT_EQ(r.covariance.norm(), 0.0) << to_string(m);
  }
}

TEST(Degenerate, TooFewAndNonFinitePointsAreResultsNotCrashes) {
  io::PointCloud few;
  for (int i = 0; i < 9; ++i) few.points.emplace_back(i, i * i, 1.0);
  io::PointCloud nan;
  for (int i = 0; i < 1000; ++i) nan.points.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0, 0);
  const io::PointCloud scene = simulated_scene(500, 2);
  RegistrationOptions opt;
  for (const io::PointCloud* bad : {&few, &nan}) {
    for (bool as_source : {true, false}) {
      const RegistrationResult r = as_source ? register_clouds(*bad, scene, Eigen::Isometry3d::Identity(), opt)
                                             : register_clouds(scene, *bad, Eigen::Isometry3d::Identity(), opt);
      EXPECT_FALSE(r.converged);
      EXPECT_EQ(r.termination, Termination::InsufficientPoints);
      EXPECT_FALSE(r.message.empty());
    }
  }
  // No overlap at all: reported, not a silent identity.
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() << 1000, 0, 0;
  const RegistrationResult r = register_clouds(scene.transformed(far), scene, Eigen::Isometry3d::Identity(), opt);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.termination, Termination::TooFewCorrespondences);
}

TEST(Options, ValidateNamesTheBadField) {
  RegistrationOptions opt;
  EXPECT_NO_THROW(opt.validate());
  opt.max_correspondence_distance = -1;
  EXPECT_NE(georeg::test::invalid_argument_message([&] { opt.validate(); }).find("max_correspondence_distance"), std::string::npos);
  opt = {};
  opt.threads = 0;
  EXPECT_NE(georeg::test::invalid_argument_message([&] { opt.validate(); }).find("threads"), std::string::npos);
  EXPECT_THROW(register_clouds(simulated_scene(10, 1), simulated_scene(10, 1), Eigen::Isometry3d::Identity(), opt),
               std::invalid_argument);
  EXPECT_THROW(parse_method("sicp"), std::invalid_argument);
}

// Does the covariance tell the truth? Thirty noise realisations of a simulated scene (independent
// samples in source and target, 5 mm noise): the spread of the estimates against the mean
// predicted covariance. Measured: plane sd ratio (empirical / predicted) 1.0-1.4 with a
// sub-millimetre bias from resampling; GICP 2.1; ICP 2-4; NDT 5-7 (docs/registration.md). The
// test pins the two usable ones so a regression shows; the others are documented as optimistic.
TEST(CovarianceTruth, MonteCarloSpreadAgainstPredictedCovariance) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() << 0.2, 0.1, 0.03;
  for (Method m : {Method::PointToPlane, Method::GICP}) {
    const int n = 30;
    std::vector<Vector6d> errors;
    Matrix6d predicted = Matrix6d::Zero();
    for (int k = 0; k < n; ++k) {
      const io::PointCloud target = simulated_scene(2000, 100 + k, 0.005);
      const io::PointCloud source = simulated_scene(2000, 500 + k, 0.005).transformed(T.inverse());
      RegistrationOptions opt;
      opt.method = m;
      opt.voxel_size = 0.1;
      opt.max_correspondence_distance = 0.3;
      const RegistrationResult r = register_clouds(source, target, Eigen::Isometry3d::Identity(), opt);
      ASSERT_TRUE(r.converged);
      ASSERT_EQ(r.origin.norm(), 0.0);  // the tangent below is then the result's own
      const Eigen::Isometry3d E = T.inverse() * r.T_target_source;
      const Eigen::AngleAxisd aa(E.linear());
      Vector6d d;
      d << aa.axis() * aa.angle(), E.translation();
      errors.push_back(d);
      predicted += r.covariance / n;
    }
    Vector6d mean = Vector6d::Zero();
    for (const auto& e : errors) mean += e / n;
    Matrix6d empirical = Matrix6d::Zero();
    for (const auto& e : errors) empirical += (e - mean) * (e - mean).transpose() / (n - 1);
    const double ratio_rot = std::sqrt(empirical.topLeftCorner<3, 3>().trace() / predicted.topLeftCorner<3, 3>().trace());
    const double ratio_trans =
        std::sqrt(empirical.bottomRightCorner<3, 3>().trace() / predicted.bottomRightCorner<3, 3>().trace());
    RecordProperty(std::string(to_string(m)) + "_sd_ratio", std::to_string(ratio_rot) + " rot, " +
                                                                  std::to_string(ratio_trans) + " trans");
    EXPECT_GT(ratio_rot, 0.5) << to_string(m);
    EXPECT_LT(ratio_rot, 3.0) << to_string(m);
    EXPECT_GT(ratio_trans, 0.5) << to_string(m);
    EXPECT_LT(ratio_trans, 3.0) << to_string(m);
  }
}

TEST(Determinism, ResultIsBitIdenticalForAnyThreadCount) {
  const io::PointCloud target = simulated_scene(4000, 9, 0.01);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() << 0.2, 0.1, 0.0;
  const io::PointCloud source = simulated_scene(4000, 10, 0.01).transformed(T.inverse());
  for (Method m : {Method::PointToPoint, Method::PointToPlane, Method::GICP, Method::NDT}) {
    RegistrationOptions opt;
    opt.method = m;
    opt.voxel_size = 0.1;
    opt.threads = 1;
    const RegistrationResult r1 = register_clouds(source, target, Eigen::Isometry3d::Identity(), opt);
    opt.threads = 2;
    const RegistrationResult r2 = register_clouds(source, target, Eigen::Isometry3d::Identity(), opt);
    opt.threads = 3;
    const RegistrationResult r3 = register_clouds(source, target, Eigen::Isometry3d::Identity(), opt);
    EXPECT_EQ(r1.T_target_source.matrix(), r2.T_target_source.matrix()) << to_string(m);
    EXPECT_EQ(r1.T_target_source.matrix(), r3.T_target_source.matrix()) << to_string(m);
    EXPECT_EQ(r1.iterations, r2.iterations);
    EXPECT_LT(test::pose_error(r1.T_target_source, T).translation_m, 0.02) << to_string(m);
  }
}
