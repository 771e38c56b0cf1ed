// trajectory evaluation (ATE / RPE after Sturm et al. 2012; alignment by Umeyama 1991) on
// synthetic cases whose answers are exact: a constant offset, a rotation about the origin, a time
// offset, a known SE(3) / Sim(3) recovered by alignment, a drift for RPE, the same trajectory in
// different world frames; counts of unmatched epochs; and the comma2k19 u-blox fixes against the
// fused reference, whose horizontal RMS the dataset README states (1.47 m at t_boot_s).

#include "trajectory/poses/evaluate.hpp"
#include "core/constants.hpp"
#include "trajectory/poses/navigation_solution.hpp"
#include "trajectory/poses/pose_trajectory_io.hpp"

#include "support/data.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace gt = georeg::trajectory;

namespace {


gt::WorldFrame local_enu() {
  gt::WorldFrame w;
  w.kind = gt::WorldFrame::Kind::LocalEnu;
  w.origin = gt::Geodetic::from_degrees(37.72, -122.47, 30.0);
  return w;
}

/// A drive on a circle of radius `radius_m` about (cx, cy) at `speed_mps`, body x along the
/// velocity, with a gentle pitch and roll, sampled at 8 Hz (dt = 0.125 s is exact in binary, so
/// deltas in seconds meet sample times exactly).
gt::PoseTrajectory circle_drive(double duration_s = 60.0, double radius_m = 50.0, double speed_mps = 10.0,
                                double t0 = 1000.0) {
  gt::PoseTrajectory t;
  t.name = "circle";
  t.world = local_enu();
  const double w = speed_mps / radius_m;
  for (int k = 0; k * 0.125 <= duration_s; ++k) {
    const double s = k * 0.125;
    const double a = w * s;  // counter-clockwise from east
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(20.0 + radius_m * std::cos(a), -30.0 + radius_m * std::sin(a), 5.0 + 0.01 * s);
    const double heading = std::fmod(2 * georeg::kPi + georeg::kPi / 2 - (a + georeg::kPi / 2), 2 * georeg::kPi);  // tangent direction
    T.linear() = gt::R_world_level(t.world, T.translation()) *
                 gt::R_level_body_from_rph(Eigen::Vector3d(2 * georeg::kRadPerDeg * std::sin(0.1 * s), 1 * georeg::kRadPerDeg, heading));
    t.t_s.push_back(t0 + s);
    t.T_world_body.push_back(T);
  }
  return t;
}

gt::PoseTrajectory transformed(const gt::PoseTrajectory& in, const Eigen::Isometry3d& T, double scale = 1.0) {
  gt::PoseTrajectory out = in;
  for (auto& P : out.T_world_body) {
    const Eigen::Vector3d p = scale * (T.linear() * P.translation()) + T.translation();
    P.linear() = T.linear() * P.linear();
    P.translation() = p;
  }
  return out;
}

}  // namespace

TEST(Evaluate, IdenticalTrajectoriesGiveZeroErrors) {
  const gt::PoseTrajectory ref = circle_drive();
  const gt::MetricsResult r = gt::evaluate(ref, ref);
  EXPECT_EQ(r.num_matched, ref.size());
  EXPECT_EQ(r.num_attitude, ref.size());
  EXPECT_LT(r.ate_3d_rms_m, 1e-12);
  EXPECT_LT(r.heading_rms_deg, 1e-9);
  EXPECT_LT(r.rpe_trans_rms_m, 1e-9);
  EXPECT_LT(r.rpe_rot_rms_deg, 1e-6);
  EXPECT_GT(r.rpe_num_pairs, 400u);
}

TEST(Evaluate, ConstantOffsetGivesThatAte) {
  const gt::PoseTrajectory ref = circle_drive();
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = Eigen::Vector3d(1.0, 2.0, 0.5);
  const gt::MetricsResult r = gt::evaluate(transformed(ref, shift), ref);
  EXPECT_NEAR(r.ate_3d_rms_m, std::sqrt(5.25), 1e-9);
  EXPECT_NEAR(r.ate_h_rms_m, std::sqrt(5.0), 1e-9);
  EXPECT_NEAR(r.max_h_error_m, std::sqrt(5.0), 1e-9);
  EXPECT_NEAR(r.ate_h_median_m, std::sqrt(5.0), 1e-9);
  EXPECT_NEAR(r.ate_up_rms_m, 0.5, 1e-9);
  EXPECT_NEAR(r.ate_up_mean_m, 0.5, 1e-9);
  // Along^2 + cross^2 = horizontal^2 epoch by epoch, so the RMS add up the same way.
  EXPECT_NEAR(std::hypot(r.along_track_rms_m, r.cross_track_rms_m), std::sqrt(5.0), 1e-6);
  EXPECT_LT(r.heading_rms_deg, 1e-9);
  EXPECT_LT(r.rpe_trans_rms_m, 1e-9);  // a rigid offset leaves relative motion unchanged
  // Alignment removes it: origin and SE(3).
  gt::EvaluateOptions o;
  o.alignment = gt::Alignment::Origin;
  EXPECT_LT(gt::evaluate(transformed(ref, shift), ref, o).ate_3d_rms_m, 1e-9);
  o.alignment = gt::Alignment::Se3;
  EXPECT_LT(gt::evaluate(transformed(ref, shift), ref, o).ate_3d_rms_m, 1e-9);
}

TEST(Evaluate, AlongAndCrossTrackOnAStraightNorthboundDrive) {
  gt::PoseTrajectory ref;
  ref.name = "north";
  ref.world = local_enu();
  for (int k = 0; k < 200; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = Eigen::Vector3d(0, 2.0 * k, 0);  // 16 m/s northbound at 8 Hz
    T.linear() = gt::R_level_body_from_rph(Eigen::Vector3d(0, 0, 0));
    ref.t_s.push_back(k * 0.125);
    ref.T_world_body.push_back(T);
  }
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = Eigen::Vector3d(-0.5, 1.0, 0);  // 1 m ahead, 0.5 m west = left of track
  const gt::MetricsResult r = gt::evaluate(transformed(ref, shift), ref);
  EXPECT_EQ(r.num_track, ref.size());
  EXPECT_NEAR(r.along_track_mean_m, 1.0, 1e-9);
  EXPECT_NEAR(r.cross_track_mean_m, 0.5, 1e-9);
  EXPECT_NEAR(r.along_track_rms_m, 1.0, 1e-9);
  EXPECT_NEAR(r.cross_track_rms_m, 0.5, 1e-9);
}

TEST(Evaluate, RotationAboutTheOriginGivesKnownErrors) {
  const gt::PoseTrajectory ref = circle_drive();
  const double theta = 2.0 * georeg::kRadPerDeg;
  Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
  R.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const gt::PoseTrajectory est = transformed(ref, R);
  const gt::MetricsResult r = gt::evaluate(est, ref);
  // A rotation about the vertical through the world origin moves each point by 2 |p_h| sin(theta/2).
  double sum2 = 0;
  for (const auto& T : ref.T_world_body) sum2 += std::pow(2 * T.translation().head<2>().norm() * std::sin(theta / 2), 2);
  EXPECT_NEAR(r.ate_h_rms_m, std::sqrt(sum2 / double(ref.size())), 1e-9);
  EXPECT_NEAR(r.ate_up_rms_m, 0.0, 1e-12);
  // Counter-clockwise by theta seen from above = heading smaller by theta.
  EXPECT_NEAR(r.heading_mean_deg, -2.0, 1e-9);
  EXPECT_NEAR(r.heading_rms_deg, 2.0, 1e-9);
  // The world z axis (tangent-plane up at the origin) leans ~1e-5 rad from the level up 100 m
  // away, so a turn about it tilts the level attitude by theta * 1e-5: ~1e-5 deg of roll / pitch.
  EXPECT_LT(r.roll_rms_deg, 1e-4);
  EXPECT_LT(r.pitch_rms_deg, 1e-4);
  EXPECT_LT(r.rpe_trans_rms_m, 1e-9);  // a rigid motion of the whole trajectory: no relative error
  gt::EvaluateOptions o;
  o.alignment = gt::Alignment::Se3;
  const gt::MetricsResult a = gt::evaluate(est, ref, o);
  EXPECT_LT(a.ate_3d_rms_m, 1e-9);
  EXPECT_LT(a.heading_rms_deg, 1e-7);
}

TEST(Evaluate, UmeyamaRecoversAKnownSe3AndSim3AtUtmScale) {
  // The reference in UTM (coordinates ~1e6 m, where float would lose the centimetres).
  gt::PoseTrajectory ref = circle_drive();
  gt::WorldFrame utm;
  utm.kind = gt::WorldFrame::Kind::Utm;
  utm.zone = gt::UtmZone{10, true};
  ref = gt::to_world_frame(ref, utm);
  ASSERT_GT(ref.T_world_body.front().translation().y(), 4e6);
  Eigen::Isometry3d T_ref_est = Eigen::Isometry3d::Identity();
  T_ref_est.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, -0.4, 1.0).normalized()).toRotationMatrix();
  T_ref_est.translation() = Eigen::Vector3d(12.5, -7.25, 3.0);
  for (const bool sim3 : {false, true}) {
    const double scale = sim3 ? 1.25 : 1.0;
    // est = (T_ref_est)^-1 applied to ref, with the inverse scale.
    Eigen::Isometry3d inv = Eigen::Isometry3d::Identity();
    inv.linear() = T_ref_est.linear().transpose();
    inv.translation() = -(inv.linear() * T_ref_est.translation()) / scale;
    const gt::PoseTrajectory est = transformed(ref, inv, 1.0 / scale);
    gt::EvaluateOptions o;
    o.alignment = sim3 ? gt::Alignment::Sim3 : gt::Alignment::Se3;
    const gt::MetricsResult r = gt::evaluate(est, ref, o);
    EXPECT_NEAR(r.scale, scale, 1e-9);
    EXPECT_LT((r.T_ref_est.linear() - T_ref_est.linear()).norm(), 1e-9);
    EXPECT_LT((r.T_ref_est.translation() - T_ref_est.translation()).norm(), 1e-3);  // lever of 1e6 m
    EXPECT_LT(r.ate_3d_rms_m, 1e-6);
    EXPECT_LT(r.heading_rms_deg, 1e-6);
  }
}

TEST(Evaluate, TimeOffsetIsAppliedAndCountsAreReported) {
  const gt::PoseTrajectory ref = circle_drive();
  gt::PoseTrajectory est = ref;
  for (double& t : est.t_s) t -= 0.375;  // estimate clock 0.375 s behind
  const gt::MetricsResult late = gt::evaluate(est, ref);
  // Without the offset the estimate trails by 0.375 s * 10 m/s along the arc (chord of the arc).
  EXPECT_NEAR(late.ate_h_rms_m, 2 * 50.0 * std::sin(0.375 * 10.0 / 50.0 / 2), 1e-6);
  EXPECT_EQ(late.num_outside_reference, 3u);  // the first 0.375 s: before the reference starts
  // Its position at t - 0.375 is where the vehicle is at t: it is ahead.
  EXPECT_NEAR(late.along_track_mean_m, 3.75, 0.01);
  gt::EvaluateOptions o;
  o.time_offset_s = 0.375;
  const gt::MetricsResult r = gt::evaluate(est, ref, o);
  EXPECT_EQ(r.num_outside_reference, 0u);
  EXPECT_EQ(r.num_matched, ref.size());
  EXPECT_LT(r.ate_3d_rms_m, 1e-9);
  EXPECT_DOUBLE_EQ(r.t_s.front(), est.t_s.front());  // file time, without the offset

  // Window on the reference axis and a reference gap longer than max_gap_s.
  gt::PoseTrajectory gappy = ref;
  const std::size_t g0 = 100, g1 = 116;  // drop 15 samples: a 2 s step
  gappy.t_s.erase(gappy.t_s.begin() + g0 + 1, gappy.t_s.begin() + g1);
  gappy.T_world_body.erase(gappy.T_world_body.begin() + g0 + 1, gappy.T_world_body.begin() + g1);
  o = {};
  o.window_start_s = ref.t_s[8];
  o.window_end_s = ref.t_s[400];
  const gt::MetricsResult w = gt::evaluate(ref, gappy, o);
  EXPECT_EQ(w.num_outside_window, ref.size() - 393);
  EXPECT_EQ(w.num_in_gap, 15u);
  EXPECT_EQ(w.num_matched, 393u - 15u);
}

TEST(Evaluate, RelativeErrorsOfADrift) {
  const gt::PoseTrajectory ref = circle_drive();
  gt::PoseTrajectory est = ref;
  const Eigen::Vector3d drift_mps(0.03, -0.04, 0.0);  // 5 cm/s
  const double yaw_rate = 0.1 * georeg::kRadPerDeg;                 // 0.1 deg/s heading drift
  for (std::size_t i = 0; i < est.size(); ++i) {
    const double s = est.t_s[i] - est.t_s.front();
    est.T_world_body[i].translation() += drift_mps * s;
    est.T_world_body[i].linear() =
        Eigen::AngleAxisd(yaw_rate * s, Eigen::Vector3d::UnitZ()).toRotationMatrix() * ref.T_world_body[i].linear();
  }
  gt::EvaluateOptions o;
  o.rpe_delta = 2.0;  // s
  const gt::MetricsResult r = gt::evaluate(est, ref, o);
  EXPECT_EQ(r.rpe_num_pairs, ref.size() - 16);
  EXPECT_NEAR(r.rpe_rot_rms_deg, 0.2, 1e-9);
  // Translation: the drift's 10 cm plus the heading drift swinging the relative translation
  // (|q_j - q_i| ~ 20 m rotated by yaw_rate * t_i): bounded below by the drift over 2 s.
  EXPECT_GT(r.rpe_trans_rms_m, 0.1 - 1e-9);
  // Position-only RPE: the difference of world displacements is exactly the drift.
  gt::PoseTrajectory pos = est;
  pos.has_attitude = false;
  const gt::MetricsResult p = gt::evaluate(pos, ref, o);
  EXPECT_NEAR(p.rpe_trans_rms_m, 0.1, 1e-9);
  EXPECT_TRUE(std::isnan(p.rpe_rot_rms_deg));
  EXPECT_TRUE(std::isnan(p.heading_rms_deg));
  EXPECT_EQ(p.num_attitude, 0u);
  // Over a path length: 10 m/s, so 20 m = 2 s.
  o.rpe_unit = gt::DeltaUnit::Metres;
  o.rpe_delta = 19.99;  // the chord sum of the arc is a hair under the arc length
  const gt::MetricsResult m = gt::evaluate(pos, ref, o);
  EXPECT_EQ(m.rpe_num_pairs, ref.size() - 16);
  EXPECT_NEAR(m.rpe_trans_rms_m, 0.1, 1e-9);
}

TEST(Evaluate, SameTrajectoryInDifferentWorldFrames) {
  const gt::PoseTrajectory enu = circle_drive();
  gt::WorldFrame utm, ecef, other_enu;
  utm.kind = gt::WorldFrame::Kind::Utm;
  utm.zone = gt::UtmZone{10, true};
  ecef.kind = gt::WorldFrame::Kind::Ecef;
  other_enu = local_enu();
  other_enu.origin = gt::Geodetic::from_degrees(37.73, -122.46, 0.0);  // ~1.4 km away
  for (const gt::WorldFrame& w : {utm, ecef, other_enu}) {
    const gt::PoseTrajectory est = gt::to_world_frame(enu, w);
    for (const auto& [e, r] : {std::pair{&est, &enu}, std::pair{&enu, &est}}) {
      const gt::MetricsResult m = gt::evaluate(*e, *r);
      EXPECT_LT(m.ate_3d_rms_m, 1e-6) << gt::world_frame_string(w);
      EXPECT_LT(m.heading_rms_deg, 1e-7) << gt::world_frame_string(w);
      EXPECT_LT(m.roll_rms_deg, 1e-7) << gt::world_frame_string(w);
    }
  }
}

TEST(Evaluate, AnUnstatedFrameIsTakenToBeTheOthers) {
  gt::PoseTrajectory ref = circle_drive();
  gt::WorldFrame ecef;
  ecef.kind = gt::WorldFrame::Kind::Ecef;
  ref = gt::to_world_frame(ref, ecef);
  gt::PoseTrajectory plain = ref;  // e.g. a TUM file from another tool, same numbers
  plain.world = gt::WorldFrame{};
  for (const auto& [e, r] : {std::pair{&plain, &ref}, std::pair{&ref, &plain}}) {
    const gt::MetricsResult m = gt::evaluate(*e, *r);
    EXPECT_LT(m.ate_3d_rms_m, 1e-6);
    ASSERT_EQ(m.warnings.size(), 1u);
    EXPECT_NE(m.warnings[0].find("no stated world frame"), std::string::npos) << m.warnings[0];
    EXPECT_EQ(m.frame.rfind("local_enu", 0), 0u) << m.frame;  // ECEF compared in a tangent plane
  }
}

// A reference of another body (a camera 1 deg left of the IMU's x axis, 0.4 m ahead, 0.3 m up):
// compared as they are, the camera's yaw shows as heading error and the lever arm as position
// error; with the calibration given (T_est_ref_body) both vanish.
TEST(Evaluate, ReferenceOfAnotherBodyWithItsCalibration) {
  const gt::PoseTrajectory imu = circle_drive();
  Eigen::Isometry3d T_imu_cam = Eigen::Isometry3d::Identity();
  T_imu_cam.linear() = Eigen::AngleAxisd(1.0 * georeg::kRadPerDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_imu_cam.translation() = Eigen::Vector3d(0.4, 0.0, 0.3);
  gt::PoseTrajectory cam = imu;
  for (auto& T : cam.T_world_body) T = T * T_imu_cam;
  const gt::MetricsResult plain = gt::evaluate(imu, cam);
  EXPECT_NEAR(plain.heading_rms_deg, 1.0, 1e-3);  // about the body z, tilted by the gentle roll and pitch
  EXPECT_NEAR(plain.ate_3d_rms_m, 0.5, 1e-6);
  gt::EvaluateOptions o;
  o.T_est_ref_body = T_imu_cam;
  const gt::MetricsResult calibrated = gt::evaluate(imu, cam, o);
  EXPECT_LT(calibrated.heading_rms_deg, 1e-9);
  EXPECT_LT(calibrated.ate_3d_rms_m, 1e-9);
  // A lever arm cannot move a positions-only estimate; a non-rigid "calibration" is refused.
  gt::PoseTrajectory fixes = imu;
  fixes.has_attitude = false;
  EXPECT_THROW(gt::evaluate(fixes, cam, o), std::invalid_argument);
  o.T_est_ref_body.linear() *= 1.1;
  EXPECT_THROW(gt::evaluate(imu, cam, o), std::invalid_argument);
}

TEST(Evaluate, BadOptionsAndNoOverlapAreClearErrors) {
  const gt::PoseTrajectory ref = circle_drive();
  gt::PoseTrajectory far = ref;
  for (double& t : far.t_s) t += 1e6;
  try {
    gt::evaluate(far, ref);
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no estimate epoch"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("spans"), std::string::npos) << e.what();
  }
  gt::EvaluateOptions o;
  o.max_gap_s = 0;
  EXPECT_THROW(gt::evaluate(ref, ref, o), std::invalid_argument);
  o = {};
  o.window_start_s = 5;
  o.window_end_s = 4;
  EXPECT_THROW(gt::evaluate(ref, ref, o), std::invalid_argument);
  EXPECT_EQ(gt::parse_alignment("se3"), gt::Alignment::Se3);
  EXPECT_THROW(gt::parse_alignment("affine"), std::invalid_argument);
}

TEST(EvaluateReal, Comma2k19UbloxFixesAgainstTheReference) {
  const std::string dir = georeg::test::data_path("trajectory/comma2k19_example1/csv/");
  gt::TrajectoryReadOptions ro;
  ro.format = gt::TrajectoryFormat::Comma2k19;
  const gt::PoseTrajectory ref = gt::read_trajectory(dir + "reference_pose.csv", ro);
  ro.format = gt::TrajectoryFormat::Comma2k19Gnss;
  const gt::PoseTrajectory fixes = gt::read_trajectory(dir + "gnss_ublox_fix.csv", ro);
  ASSERT_EQ(ref.size(), 1200u);
  ASSERT_EQ(fixes.size(), 579u);
  gt::EvaluateOptions o;
  o.rpe_delta = 1.0;
  const gt::MetricsResult r = gt::evaluate(fixes, ref, o);
  std::printf("comma2k19 u-blox vs reference at t_boot_s: %s\n", r.brief_report().c_str());
  // README: "at t_boot_s the horizontal RMS is 1.47 m (GNSS behind, mean N -1.38 m while driving
  // north)"; "mean 1.45 m, max 2.46 m".
  EXPECT_NEAR(r.ate_h_rms_m, 1.47, 0.05);
  EXPECT_NEAR(r.ate_h_mean_m, 1.45, 0.05);
  EXPECT_NEAR(r.max_h_error_m, 2.46, 0.05);
  EXPECT_LT(r.along_track_mean_m, -1.0);  // behind
  EXPECT_GT(r.num_matched, 570u);
  EXPECT_EQ(r.num_attitude, 0u);
  // At the fix's own UTC time, 0.20 s earlier (README: 2.09 m, GNSS ahead).
  o.time_offset_s = -0.20;
  const gt::MetricsResult utc = gt::evaluate(fixes, ref, o);
  std::printf("  with -0.20 s: horizontal RMS %.3f m, along-track mean %.3f m\n", utc.ate_h_rms_m,
              utc.along_track_mean_m);
  EXPECT_NEAR(utc.ate_h_rms_m, 2.09, 0.1);
  EXPECT_GT(utc.along_track_mean_m, 1.5);  // ahead
}
