// LiDAR odometry (KISS-ICP ideas with georeg's GICP) and its fusion with pose priors:
//  - units: SE(3) log, adaptive threshold, local map, de-skew on a simulated sweep, pose-graph
//    Jacobians checked numerically;
//  - simulated drift: odometry with a heading and scale bias fused with noisy priors;
//  - real 64-beam sequence (issue 3 must-hold): odometry chained 0->5 against a direct 0->5
//    registration, and the merged cloud's point-to-plane agreement between overlapping frames.

#include "support/expect_error.hpp"
#include "core/constants.hpp"
#include "io/kitti_bin.hpp"
#include "registration/odometry/adaptive_threshold.hpp"
#include "registration/preprocess/covariance.hpp"
#include "registration/odometry/deskew.hpp"
#include "registration/search/kdtree.hpp"
#include "registration/odometry/lidar_odometry.hpp"
#include "registration/odometry/local_map.hpp"
#include "registration/odometry/odometry_fusion.hpp"
#include "registration/global/pose_graph.hpp"
#include "core/se3.hpp"
#include "support/pose_error.hpp"
#include "support/data.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <random>

namespace reg = georeg::registration;
using georeg::test::pose_error;

namespace {

georeg::Vector6d random_twist(std::mt19937& rng, double rot, double trans) {
  std::normal_distribution<double> n(0.0, 1.0);
  georeg::Vector6d xi;
  xi << rot * n(rng), rot * n(rng), rot * n(rng), trans * n(rng), trans * n(rng), trans * n(rng);
  return xi;
}

void record(const char* key, double value) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  ::testing::Test::RecordProperty(key, buf);
}

}  // namespace

TEST(Se3Log, InvertsExpIncludingLargeAngles) {
  std::mt19937 rng(3);
  for (int k = 0; k < 200; ++k) {
    const georeg::Vector6d xi = random_twist(rng, k < 100 ? 0.01 : 1.0, 2.0);
    if (xi.head<3>().norm() > 3.0) continue;
    const georeg::Vector6d back = georeg::se3_log(georeg::se3_exp(xi));
    EXPECT_LT((back - xi).norm(), 1e-9) << xi.transpose();
  }
  const Eigen::Isometry3d T = georeg::se3_exp(random_twist(rng, 0.5, 3.0));
  const georeg::Vector6d d = random_twist(rng, 0.3, 1.0);
  EXPECT_TRUE((T * georeg::se3_exp(d) * T.inverse()).isApprox(georeg::se3_exp(georeg::se3_adjoint(T) * d), 1e-9));
}

TEST(AdaptiveThreshold, ThreeSigmaOfTheModelErrorOfMovingFrames) {
  reg::AdaptiveThresholdOptions o;
  o.max_range = 50.0;
  reg::AdaptiveThreshold th(o);
  EXPECT_DOUBLE_EQ(th.threshold(), o.initial_threshold);
  Eigen::Isometry3d dev = Eigen::Isometry3d::Identity();
  dev.linear() = Eigen::AngleAxisd(0.002, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  dev.translation() = Eigen::Vector3d(0.03, 0.04, 0.0);
  Eigen::Isometry3d moving = Eigen::Isometry3d::Identity(), still = moving;
  moving.translation().x() = 1.0;
  still.translation().x() = 0.05;
  th.update(dev, still);  // below min_motion: ignored
  EXPECT_EQ(th.samples(), 0u);
  th.update(dev, moving);
  th.update(Eigen::Isometry3d::Identity(), moving);
  const double delta = 2.0 * 50.0 * std::sin(0.001) + 0.05;
  EXPECT_NEAR(reg::AdaptiveThreshold::model_error(dev, 50.0), delta, 1e-12);
  EXPECT_NEAR(th.threshold(), 3.0 * std::sqrt(delta * delta / 2.0), 1e-12);
}

TEST(LocalMap, CapsPointsPerVoxelAndCropsAroundTheSensor) {
  reg::LocalMapOptions o;
  o.voxel = 1.0;
  o.max_points_per_voxel = 3;
  o.max_range = 10.0;
  reg::LocalMap map(o);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 5; ++i) pts.emplace_back(0.1 + 0.1 * i, 0.5, 0.5);  // one voxel, 5 points
  pts.emplace_back(8.5, 0.5, 0.5);
  map.update(pts, Eigen::Vector3d::Zero());
  EXPECT_EQ(map.voxels(), 2u);
  EXPECT_EQ(map.size(), 4u);
  map.update({Eigen::Vector3d(15.5, 0.5, 0.5)}, Eigen::Vector3d(12.0, 0.0, 0.0));  // origin voxel now 12 m away
  EXPECT_EQ(map.voxels(), 2u);
  const auto cloud = map.cloud();
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_DOUBLE_EQ(cloud.points[0].x(), 8.5);
  EXPECT_DOUBLE_EQ(cloud.points[1].x(), 15.5);
}

// A sensor driving at 10 m/s and turning at 20 deg/s over a 0.1 s sweep measures a ring of wall
// points; each point is taken at its own pose. De-skewing with the true sweep motion must put
// every point where a sensor frozen at mid-sweep would have seen it.
TEST(Deskew, RestoresTheMidSweepFrameOfASimulatedSweep) {
  georeg::Vector6d xi_sweep;
  xi_sweep << 0.0, 0.0, 20.0 * georeg::kPi / 180.0 * 0.1, 1.0, 0.0, 0.0;  // motion over one sweep
  const Eigen::Isometry3d T_start_end = georeg::se3_exp(xi_sweep);
  georeg::io::PointCloud scan, truth_mid;
  const int n = 3600;
  const Eigen::Isometry3d T_start_mid = georeg::se3_exp(0.5 * xi_sweep);
  for (int i = 0; i < n; ++i) {
    const double s = (i + 0.5) / n;
    const double azimuth = georeg::kPi - 2.0 * georeg::kPi * s;  // clockwise from behind
    const Eigen::Vector3d p_world(20.0 * std::cos(azimuth), 20.0 * std::sin(azimuth), 1.0);  // world = start frame
    const Eigen::Isometry3d T_start_s = georeg::se3_exp(s * xi_sweep);
    scan.points.push_back(T_start_s.inverse() * p_world);
    scan.time.push_back(100.0 + 0.1 * s);
    truth_mid.points.push_back(T_start_mid.inverse() * p_world);
  }
  double worst_raw = 0.0, worst_time = 0.0;
  const auto by_time = reg::deskew(scan, T_start_end);
  for (int i = 0; i < n; ++i) {
    worst_raw = std::max(worst_raw, (scan.points[i] - truth_mid.points[i]).norm());
    worst_time = std::max(worst_time, (by_time.points[i] - truth_mid.points[i]).norm());
  }
  // Times span only the first to last point, so fractions are stretched by n / (n - 1).
  EXPECT_LT(worst_time, 2e-3);
  EXPECT_GT(worst_raw, 0.5);
  // Azimuth timing (no time field) gives the same to the azimuth's bending by the motion.
  georeg::io::PointCloud no_time = scan;
  no_time.time.clear();
  reg::DeskewOptions az;
  az.timing = reg::SweepTiming::Azimuth;
  const auto by_azimuth = reg::deskew(no_time, T_start_end, az);
  // Points at the seam behind the sensor (where the turning sensor's azimuth wraps past +-pi) get
  // the other end's fraction: a known limit of azimuth timing, so the bound is on the 95th percentile.
  std::vector<double> err_az;
  for (int i = 0; i < n; ++i) err_az.push_back((by_azimuth.points[i] - truth_mid.points[i]).norm());
  std::nth_element(err_az.begin(), err_az.begin() + 95 * n / 100, err_az.end());
  const double p95_az = err_az[95 * n / 100];
  EXPECT_LT(p95_az, 0.1 * worst_raw);
  const double worst_az = *std::max_element(err_az.begin(), err_az.end());
  record("deskew_sim_p95_azimuth_m", p95_az);
  record("deskew_sim_worst_raw_m", worst_raw);
  record("deskew_sim_worst_time_m", worst_time);
  record("deskew_sim_worst_azimuth_m", worst_az);
}

TEST(PoseGraph, JacobiansMatchNumericalDerivatives) {
  std::mt19937 rng(11);
  const Eigen::Isometry3d Ti = georeg::se3_exp(random_twist(rng, 0.5, 3.0));
  const Eigen::Isometry3d Tj = georeg::se3_exp(random_twist(rng, 0.5, 3.0));
  const Eigen::Isometry3d Z = Ti.inverse() * Tj * georeg::se3_exp(random_twist(rng, 0.05, 0.1));
  georeg::Vector6d e, ep, em;
  georeg::Matrix6d Ji, Jj, dummy_i, dummy_j;
  reg::pose_graph_edge_residual(Ti, Tj, Z, e, Ji, Jj);
  const double h = 1e-6;
  georeg::Matrix6d Ni, Nj;
  for (int c = 0; c < 6; ++c) {
    georeg::Vector6d d = georeg::Vector6d::Zero();
    d(c) = h;
    reg::pose_graph_edge_residual(Ti * georeg::se3_exp(d), Tj, Z, ep, dummy_i, dummy_j);
    reg::pose_graph_edge_residual(Ti * georeg::se3_exp(-d), Tj, Z, em, dummy_i, dummy_j);
    Ni.col(c) = (ep - em) / (2 * h);
    reg::pose_graph_edge_residual(Ti, Tj * georeg::se3_exp(d), Z, ep, dummy_i, dummy_j);
    reg::pose_graph_edge_residual(Ti, Tj * georeg::se3_exp(-d), Z, em, dummy_i, dummy_j);
    Nj.col(c) = (ep - em) / (2 * h);
  }
  // The second-order Jr^-1 is exact to O(|e|^3); e is ~0.1 here.
  EXPECT_LT((Ni - Ji).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_LT((Nj - Jj).cwiseAbs().maxCoeff(), 2e-3);
  georeg::Matrix6d Jp, Np;
  const Eigen::Isometry3d P = Ti * georeg::se3_exp(random_twist(rng, 0.05, 0.1));
  reg::pose_graph_prior_residual(Ti, P, e, Jp);
  for (int c = 0; c < 6; ++c) {
    georeg::Vector6d d = georeg::Vector6d::Zero();
    d(c) = h;
    reg::pose_graph_prior_residual(Ti * georeg::se3_exp(d), P, ep, dummy_i);
    reg::pose_graph_prior_residual(Ti * georeg::se3_exp(-d), P, em, dummy_i);
    Np.col(c) = (ep - em) / (2 * h);
  }
  EXPECT_LT((Np - Jp).cwiseAbs().maxCoeff(), 2e-3);
  EXPECT_THROW(reg::optimise_pose_graph({}, {}, {}), std::invalid_argument);
  EXPECT_THROW(reg::optimise_pose_graph({Ti}, {{0, 3, Z, georeg::Matrix6d::Identity()}}, {}), std::invalid_argument);
}

// Simulated drift: a 200-frame drive (1 m/frame, gentle turns); the odometry has a heading bias
// of 0.05 deg/frame and a 1 % scale error plus white noise, so it drifts ~10 m by the end. Priors
// every frame with sigma 5 cm / 0.05 deg (GNSS/INS-like). The fused trajectory must stay near the
// prior noise level, far below the odometry drift, and keep the odometry's smoothness.
TEST(OdometryFusion, RemovesSimulatedDriftWithPriors) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  const std::size_t N = 200;
  std::vector<Eigen::Isometry3d> truth(N);
  truth[0] = Eigen::Isometry3d::Identity();
  std::vector<reg::OdometryFrame> frames(N);
  frames[0].T_world_sensor = Eigen::Isometry3d::Identity();
  const double sr = 2e-4, st = 2e-3;  // odometry white noise per frame [rad, m]
  for (std::size_t k = 1; k < N; ++k) {
    georeg::Vector6d step;
    step << 0.0, 0.0, 0.02 * std::sin(0.03 * k), 1.0, 0.0, 0.0;
    truth[k] = truth[k - 1] * georeg::se3_exp(step);
    georeg::Vector6d meas = step;
    meas(2) += 0.05 * georeg::kPi / 180.0;
    meas(3) *= 1.01;
    meas += random_twist(rng, sr, st);
    frames[k].T_world_sensor = frames[k - 1].T_world_sensor * georeg::se3_exp(meas);
    frames[k].registered = true;
    frames[k].covariance.setZero();
    frames[k].covariance.diagonal() << sr * sr, sr * sr, sr * sr, st * st, st * st, st * st;
  }
  // World offset at UTM scale: priors live in a projected CRS.
  Eigen::Isometry3d T_world_start = Eigen::Isometry3d::Identity();
  T_world_start.translation() = Eigen::Vector3d(500000.0, 5400000.0, 300.0);
  T_world_start.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double pr = 0.05 * georeg::kPi / 180.0, pt = 0.05;
  std::vector<reg::PoseGraphPrior> priors;
  for (std::size_t k = 0; k < N; ++k) {
    reg::PoseGraphPrior p;
    p.i = k;
    p.T_world_i = T_world_start * truth[k] * georeg::se3_exp(random_twist(rng, pr, pt));
    p.information.setZero();
    p.information.diagonal() << 1 / (pr * pr), 1 / (pr * pr), 1 / (pr * pr), 1 / (pt * pt), 1 / (pt * pt), 1 / (pt * pt);
    priors.push_back(p);
  }
  const reg::PoseGraphResult r = reg::fuse_odometry_with_priors(frames, priors);
  ASSERT_TRUE(r.converged) << r.message;
  ASSERT_EQ(r.poses.size(), N);
  double odo_max = 0.0, fused_max = 0.0, fused_rms = 0.0, fused_rot_max = 0.0;
  for (std::size_t k = 0; k < N; ++k) {
    const auto eo = pose_error(T_world_start * frames[k].T_world_sensor, T_world_start * truth[k]);
    const auto ef = pose_error(r.poses[k], T_world_start * truth[k]);
    odo_max = std::max(odo_max, eo.translation_m);
    fused_max = std::max(fused_max, ef.translation_m);
    fused_rot_max = std::max(fused_rot_max, ef.rotation_deg);
    fused_rms += ef.translation_m * ef.translation_m;
  }
  fused_rms = std::sqrt(fused_rms / N);
  EXPECT_GT(odo_max, 5.0);
  // Bounds at 3 sigma of the priors (5 cm, 0.05 deg); the heading bias is systematic, so the
  // rotation error comes closest to its bound.
  EXPECT_LT(fused_max, 0.15);
  EXPECT_LT(fused_rms, 0.05);
  EXPECT_LT(fused_rot_max, 0.15);
  EXPECT_LT(r.final_cost, r.initial_cost);
  record("fusion_sim_odometry_max_error_m", odo_max);
  record("fusion_sim_fused_max_error_m", fused_max);
  record("fusion_sim_fused_rms_error_m", fused_rms);
  record("fusion_sim_fused_max_rotation_error_deg", fused_rot_max);
  record("fusion_sim_iterations", r.iterations);

  // Without priors the odometry comes back unchanged; with one prior it is only moved.
  const auto none = reg::fuse_odometry_with_priors(frames, {});
  EXPECT_TRUE(none.poses.back().isApprox(frames.back().T_world_sensor));
  const auto one = reg::fuse_odometry_with_priors(frames, {priors[0]});
  ASSERT_TRUE(one.converged) << one.message;
  const auto moved = priors[0].T_world_i * frames.back().T_world_sensor;
  EXPECT_LT(pose_error(one.poses.back(), moved).translation_m, 1e-6);
}

// ---------------------------------------------------------------------------------------------
// Real 64-beam sequence (no ground truth; see the data folder's README).

namespace {

const std::string kSeq = "pointclouds/hdl64_kitti_format_sequence_patchworkpp/velodyne/";

std::vector<georeg::io::PointCloud> load_sequence() {
  std::vector<georeg::io::PointCloud> scans;
  for (int k = 0; k < 6; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "%06d.bin", k);
    scans.push_back(georeg::io::read_kitti_bin(georeg::test::data_path(kSeq + name)));
  }
  return scans;
}

/// Median point-to-plane distance of frame k's points (every 4th) to frame k-1's surface, over
/// all consecutive pairs, in world coordinates; planes from 20 neighbours of the raw target
/// points, pairs farther than 0.3 m apart or with a non-planar neighbourhood do not overlap.
double median_point_to_plane(const std::vector<georeg::io::PointCloud>& scans,
                             const std::vector<Eigen::Isometry3d>& poses, std::size_t& overlapping) {
  std::vector<double> d;
  for (std::size_t k = 1; k < scans.size(); ++k) {
    std::vector<Eigen::Vector3d> target;
    for (const auto& p : scans[k - 1].points) target.push_back(poses[k - 1] * p);
    const reg::KdTree tree(target);
    constexpr std::size_t kn = 20;
    std::uint32_t idx[kn];
    double sq[kn];
    for (std::size_t i = 0; i < scans[k].size(); i += 4) {
      const Eigen::Vector3d q = poses[k] * scans[k].points[i];
      if (tree.knn(q, kn, idx, sq, 0.3 * 0.3) < kn) continue;
      const Eigen::Matrix3d C = reg::neighbourhood_covariance(target, q, idx, kn);
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
      if (es.eigenvalues()(0) > 0.1 * es.eigenvalues()(1)) continue;  // not a plane
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (std::size_t j = 0; j < kn; ++j) mean += target[idx[j]];
      mean /= static_cast<double>(kn);
      d.push_back(std::abs(es.eigenvectors().col(0).dot(q - mean)));
    }
  }
  overlapping = d.size();
  if (d.empty()) return std::numeric_limits<double>::infinity();
  std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
  return d[d.size() / 2];
}

struct RunFigures {
  double chain_vs_direct_deg, chain_vs_direct_m, median_p2pl_m, mean_ms, max_ms;
};

RunFigures run_sequence(const std::vector<georeg::io::PointCloud>& scans, bool deskew, const char* tag) {
  reg::OdometryOptions opt;
  opt.deskew = deskew;
  reg::LidarOdometry odo(opt);
  std::vector<georeg::io::PointCloud> registered;
  double sum_ms = 0.0, max_ms = 0.0;
  for (const auto& s : scans) {
    const auto& f = odo.add_scan(s);
    registered.push_back(odo.last_scan());
    if (f.index > 0) {
      EXPECT_TRUE(f.registered) << tag << " frame " << f.index << ": " << f.registration.brief_report();
      EXPECT_TRUE(f.registration.valid) << tag << " frame " << f.index << ": "
                                        << (f.registration.reasons.empty() ? "" : f.registration.reasons.front());
      EXPECT_GT(f.registration.fitness, 0.8) << tag << " frame " << f.index;
      EXPECT_GT(f.covariance.trace(), 0.0);
      sum_ms += f.time_ms;
      max_ms = std::max(max_ms, f.time_ms);
    }
  }
  const auto& frames = odo.frames();
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& f : frames) poses.push_back(f.T_world_sensor);
  // Per-frame motion as in the README's table (0.68-0.75 m forward, ~0.25 deg).
  for (std::size_t k = 1; k < poses.size(); ++k) {
    const Eigen::Isometry3d m = poses[k - 1].inverse() * poses[k];
    EXPECT_NEAR(m.translation().x(), 0.68 + 0.013 * (k - 1), 0.03) << tag << " frame " << k;
  }
  // Direct 0->5 registration of the same (cropped, de-skewed) scans, from identity.
  reg::RegistrationOptions direct = reg::OdometryOptions::default_registration();
  direct.pyramid_levels = 3;
  direct.initial_gate_factor = 4.0;
  direct.max_correspondence_distance = 0.5;
  const auto d = reg::register_clouds(registered[5], registered[0], Eigen::Isometry3d::Identity(), direct);
  EXPECT_TRUE(d.converged) << d.brief_report();
  const auto e = pose_error(poses[5], d.T_target_source);
  std::size_t overlapping = 0;
  const double p2pl = median_point_to_plane(registered, poses, overlapping);
  EXPECT_GT(overlapping, 10000u);
  const std::string t = tag;
  record((t + "_chain_vs_direct_deg").c_str(), e.rotation_deg);
  record((t + "_chain_vs_direct_m").c_str(), e.translation_m);
  record((t + "_chain_0_5_x_m").c_str(), poses[5].translation().x());
  record((t + "_median_point_to_plane_m").c_str(), p2pl);
  record((t + "_overlapping_points").c_str(), static_cast<double>(overlapping));
  record((t + "_time_per_frame_mean_ms").c_str(), sum_ms / 5.0);
  record((t + "_time_per_frame_max_ms").c_str(), max_ms);
  record((t + "_final_gate_m").c_str(), frames.back().gate_m);
  record((t + "_final_fitness").c_str(), frames.back().registration.fitness);
  record((t + "_map_points").c_str(), static_cast<double>(frames.back().map_points));
  // Where the time of the last scan-to-map registration goes, by stage (summed over levels).
  std::map<std::string, double> stage_ms;
  for (const auto& [stage, ms] : frames.back().registration.timing_ms) stage_ms[stage] += ms;
  for (const auto& [stage, ms] : stage_ms) record((t + "_last_frame_" + stage + "_ms").c_str(), ms);
  return {e.rotation_deg, e.translation_m, p2pl, sum_ms / 5.0, max_ms};
}

}  // namespace

TEST(LidarOdometryReal, Hdl64ChainAgreesWithDirectAndMergedCloudIsSharp) {
  const auto scans = load_sequence();
  const RunFigures f = run_sequence(scans, false, "hdl64");
  EXPECT_LT(f.chain_vs_direct_deg, 0.1);
  EXPECT_LT(f.chain_vs_direct_m, 0.02);
  EXPECT_LE(f.median_p2pl_m, 0.02);
}

TEST(LidarOdometryReal, Hdl64WithDeskewHoldsTheSameBounds) {
  const auto scans = load_sequence();
  const RunFigures f = run_sequence(scans, true, "hdl64_deskew");
  EXPECT_LT(f.chain_vs_direct_deg, 0.1);
  EXPECT_LT(f.chain_vs_direct_m, 0.02);
  EXPECT_LE(f.median_p2pl_m, 0.02);
}

TEST(LidarOdometry, RejectsBadOptionsAndEmptyScans) {
  reg::OdometryOptions o;
  o.max_range = 1.0;  // below min_range
  EXPECT_NE(georeg::test::invalid_argument_message([&] { o.validate(); }).find("max_range"), std::string::npos);
  EXPECT_THROW(reg::LidarOdometry{o}, std::invalid_argument);
  reg::LidarOdometry odo;
  georeg::io::PointCloud near;
  near.points.assign(100, Eigen::Vector3d(0.5, 0.0, 0.0));
  EXPECT_THROW(odo.add_scan(near), std::invalid_argument);
}
