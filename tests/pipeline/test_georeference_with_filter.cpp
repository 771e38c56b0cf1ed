// With the trajectory filter's output from simulated GNSS/IMU/odometer, georeferenced point errors
// stay within 3 sigma of the propagated trajectory sigmas.
//
// A straight drive east at 10 m/s (pipeline/simulation/simulate.hpp, exact truth) feeds the INS filter and
// smoother (fed and tuned as tests/trajectory/test_ins_simulated.cpp does: filter noise = simulated
// noise). The solution becomes a PoseTrajectory (to_navigation_solution -> to_pose_trajectory) with
// position and attitude sigmas. A street (pipeline/simulation/simulate_scene.hpp) is laid along the drive's
// path; HDL-32E sweeps are cast from the TRUE scanner pose (ReferencePath::state_at * T_body_scanner)
// and georeferenced with the ESTIMATED trajectory. World frame: the simulator's tangent frame t at
// the path origin, which is the filter's LocalEnu at TangentFrame(origin): the same frame.
//
// Propagation (first order, per point, world axes): with rho = R_world_body * (T_body_scanner p_s)
// the point's offset from the body origin,
//     e = dp + dphi x rho,   C = diag(sigma_pos^2) + [rho]x R_wh diag(sigma_att^2) R_wh^T [rho]x^T,
// where dphi is the attitude error in the heading-aligned level frame h (x forward-horizontal,
// y left, z up: how to_navigation_solution states roll / pitch / heading sigmas) and R_wh rotates h
// to world axes. Position-attitude correlations are not carried by PoseTrajectory and are dropped.
// Range noise is switched off so the check is about the trajectory alone.
// Checked: per point and axis, |e_k| <= 3 sqrt(C_kk) for >= 99 % of (point, axis) pairs, and the
// 3-D Mahalanobis distance e^T C^-1 e <= chi2_3(0.9973) = 14.16 for >= 99 % of points.
// Points within one sweep share one pose error, so the ~21 sweeps are the independent samples:
// the normalised RMS is reported and only bounded below (sigmas not inflated beyond use).

#include "pipeline/georeferencing/georeference.hpp"
#include "core/constants.hpp"
#include "pipeline/simulation/simulate_scanner.hpp"
#include "pipeline/simulation/simulate_scene.hpp"
#include "trajectory/ins/ins_filter.hpp"
#include "trajectory/ins/ins_output.hpp"
#include "pipeline/simulation/ins_simulation.hpp"
#include "trajectory/ins/ins_smoother.hpp"
#include "trajectory/poses/navigation_solution.hpp"
#include "pipeline/simulation/simulate.hpp"
#include "support/median.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

using namespace georeg;
using namespace georeg::trajectory;
using namespace georeg::pipeline;
using namespace georeg::simulation;

namespace {

constexpr double kDuration = 150.0;
constexpr double kFirstSweep = 80.0, kSweepEvery = 3.0;  // after the filter's convergence
constexpr int kSweeps = 21;
constexpr double kChi2_3_9973 = 14.1563;  // chi^2(3) quantile at 0.9973 (the 3-sigma probability)

void record(const std::string& key, double value) {
  std::ostringstream text;
  text << std::setprecision(5) << value;
  ::testing::Test::RecordProperty(key, text.str());
}

struct Case {
  ImuGrade grade;
  const char* name;
  /// GNSS lever arm and vehicle mount given to the filter (surveyed: 5 mm, 1 mrad) instead of
  /// estimated from zero (2 m, 0.02 rad). On a straight drive without turns neither is observable
  /// (the antenna-to-body offset is inseparable from the position without rotation; the mount yaw
  /// from the heading without lateral dynamics), so uncalibrated sigmas are honest but metres wide.
  bool calibrated;
  std::uint64_t seed = 31;
};

SimulationOptions drive_options(const ImuGrade& grade, std::uint64_t seed) {
  SimulationOptions o;
  o.seed = seed;
  o.path.shape = PathShape::Straight;
  o.path.heading_rad = kPi / 2.0;  // east: along the street's x axis
  o.path.duration_s = kDuration;
  o.path.seed = seed;
  o.imu.grade = grade;
  // A real GNSS latency (the filter starts it at 0, sigma 0.05 s): on a straight drive at constant
  // speed it is an along-track offset of 0.3 m that only the prior bounds, so the along-track
  // sigma (~ 0.05 s x 10 m/s) is put to the test instead of meeting an error that starts at zero.
  o.gnss.latency_s = 0.03;
  // The filter carries biases, not IMU scale factors or misalignments: simulate what it models.
  o.imu.grade.gyro.scale_sigma = o.imu.grade.accel.scale_sigma = 0.0;
  o.imu.grade.gyro.misalignment_sigma = o.imu.grade.accel.misalignment_sigma = 0.0;
  return o;
}

/// As tests/trajectory/test_ins_simulated.cpp: the filter states the simulated sensors' noise.
InsOptions filter_options(const SimulatedDrive& d, bool calibrated) {
  InsOptions o = ins_options_for(d);
  if (calibrated) {
    o.gnss_lever_arm_m = d.gnss.lever_arm_body;  // the simulated antenna lever arm, as surveyed
    o.initial_lever_arm_sigma_m = 0.005;
    o.mount_pitch_yaw_rad = Eigen::Vector2d::Zero();  // truth: the NHC hold exactly in body axes
    o.initial_mount_sigma_rad = 0.001;
  }
  return o;
}

Eigen::Isometry3d pose(const PathState& s) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = s.q_t_body.toRotationMatrix();
  T.translation() = s.p_t;
  return T;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

/// Heading-aligned level frame h in world axes: x = forward projected on the horizontal, z = up.
Eigen::Matrix3d R_world_h(const Eigen::Matrix3d& R_world_body) {
  Eigen::Vector3d f = R_world_body.col(0);
  f.z() = 0.0;
  f.normalize();
  Eigen::Matrix3d R;
  R.col(0) = f;
  R.col(2) = Eigen::Vector3d::UnitZ();
  R.col(1) = R.col(2).cross(f);
  return R;
}

/// Trajectory sigmas linearly interpolated at t (poses are at the IMU rate, so this is smooth).
void sigmas_at(const PoseTrajectory& traj, double t, Eigen::Vector3d& s_pos, Eigen::Vector3d& s_att) {
  const auto it = std::upper_bound(traj.t_s.begin(), traj.t_s.end(), t);
  const std::size_t i1 = std::min<std::size_t>(std::max<std::ptrdiff_t>(it - traj.t_s.begin(), 1), traj.size() - 1);
  const std::size_t i0 = i1 - 1;
  const double w = std::clamp((t - traj.t_s[i0]) / (traj.t_s[i1] - traj.t_s[i0]), 0.0, 1.0);
  s_pos = (1 - w) * traj.sigma_position_m[i0] + w * traj.sigma_position_m[i1];
  s_att = (1 - w) * traj.sigma_attitude_rad[i0] + w * traj.sigma_attitude_rad[i1];
}

using georeg::test::median;  // the upper median

}  // namespace

class GeoreferenceWithFilter : public ::testing::TestWithParam<Case> {};

TEST_P(GeoreferenceWithFilter, PointErrorsWithinThreeSigmaOfTrajectorySigmas) {
  const Case& k = GetParam();
  const SimulatedDrive d = simulate_drive(drive_options(k.grade, k.seed));
  const InsOptions o = filter_options(d, k.calibrated);
  InsSolution s = run_ins_filter(ins_inputs(d), o, TangentFrame(d.options.path.origin));
  smooth_ins(s, o);
  const PoseTrajectory traj = to_pose_trajectory(to_navigation_solution(s, TimeScale::Relative));
  ASSERT_TRUE(traj.has_attitude);
  ASSERT_EQ(traj.sigma_position_m.size(), traj.size());
  ASSERT_EQ(traj.sigma_attitude_rad.size(), traj.size());

  // The street along the driven stretch: the path runs along t-east at y = 0, z = 0 (body origin);
  // the ground 0.5 m below the body origin, the scanner 1.5 m above it (a known lever arm).
  const ReferencePath path(d.options.path);
  const double x0 = path.state_at(kFirstSweep).p_t.x();
  const double x1 = path.state_at(kFirstSweep + kSweepEvery * (kSweeps - 1) + 0.1).p_t.x();
  StreetOptions street;
  street.length_m = (x1 - x0) + 200.0;
  street.origin = Eigen::Vector3d(0.5 * (x0 + x1), 0.0, -0.5);
  street.seed = 5;
  const Scene scene = make_street_scene(street);
  Eigen::Isometry3d T_body_scanner = Eigen::Isometry3d::Identity();
  T_body_scanner.translation() = Eigen::Vector3d(0.3, 0.0, 1.5);

  LidarOptions lidar = LidarOptions::hdl32e();
  lidar.range_noise_sigma_m = 0.0;  // isolates the trajectory's contribution
  lidar.threads = 2;
  const auto true_pose = [&path, &T_body_scanner](double t) { return pose(path.state_at(t)) * T_body_scanner; };
  const Georeferencer g(traj, T_body_scanner);

  std::vector<double> sigma_norm, err_norm;
  double e2 = 0.0, z2 = 0.0;
  std::size_t points = 0, axis_within = 0, maha_within = 0;
  double worst_pose_pos = 0.0, worst_pose_att = 0.0;  // pose errors in sigmas (per component, max)
  Eigen::Vector3d pose_pos_z2 = Eigen::Vector3d::Zero(), pose_att_z2 = Eigen::Vector3d::Zero();
  for (int j = 0; j < kSweeps; ++j) {
    const double t0 = kFirstSweep + kSweepEvery * j;
    const SimulatedScan scan = simulate_lidar_sweep(scene, lidar, true_pose, t0, j);
    GeoreferencedFrame out;
    g.georeference(scan.cloud, nullptr, out);
    ASSERT_EQ(out.world.size(), scan.cloud.size());

    // The pose error at the sweep's middle, in sigmas (diagnosis: which state, which direction).
    {
      const double tm = t0 + 0.05;
      const Eigen::Isometry3d Tt = pose(path.state_at(tm)), Te = g.T_world_body(tm);
      Eigen::Vector3d sp, sa;
      sigmas_at(traj, tm, sp, sa);
      const Eigen::Vector3d dp = (Tt.translation() - Te.translation()).cwiseQuotient(sp);
      const Eigen::AngleAxisd aa(Tt.linear() * Te.linear().transpose());  // R_true = R(dphi) R_est
      const Eigen::Vector3d dphi_h = R_world_h(Te.linear()).transpose() * (aa.angle() * aa.axis());
      const Eigen::Vector3d za = dphi_h.cwiseQuotient(sa);
      worst_pose_pos = std::max(worst_pose_pos, dp.cwiseAbs().maxCoeff());
      worst_pose_att = std::max(worst_pose_att, za.cwiseAbs().maxCoeff());
      pose_pos_z2 += dp.cwiseAbs2() / kSweeps;
      pose_att_z2 += za.cwiseAbs2() / kSweeps;
      std::printf("%s sweep %2d t=%.1f: pos err/sigma (E,N,U) %+6.2f %+6.2f %+6.2f  att err/sigma (r,p,h) %+6.2f %+6.2f "
                  "%+6.2f  sigma_pos %.3f %.3f %.3f m  sigma_att %.4f %.4f %.4f deg\n",
                  k.name, j, tm, dp.x(), dp.y(), dp.z(), za.x(), za.y(), za.z(), sp.x(), sp.y(), sp.z(),
                  sa.x() * 180 / kPi, sa.y() * 180 / kPi, sa.z() * 180 / kPi);
    }

    for (std::size_t n = 0; n < out.world.size(); ++n) {
      const std::size_t i = out.source_index[n];
      const double t = out.time[n];
      const Eigen::Vector3d e = out.world[n] - scan.truth.point_world[i];
      const Eigen::Isometry3d Te = g.T_world_body(t);
      const Eigen::Vector3d rho = Te.linear() * (T_body_scanner * scan.cloud.points[i]);
      Eigen::Vector3d sp, sa;
      sigmas_at(traj, t, sp, sa);
      const Eigen::Matrix3d Rwh = R_world_h(Te.linear());
      const Eigen::Matrix3d J = -skew(rho) * Rwh;  // de / d(dphi_h)
      const Eigen::Matrix3d C = Eigen::Matrix3d(sp.cwiseAbs2().asDiagonal()) + J * sa.cwiseAbs2().asDiagonal() * J.transpose();
      const Eigen::Vector3d sig = C.diagonal().cwiseSqrt();
      for (int a = 0; a < 3; ++a) {
        const double z = e(a) / sig(a);
        axis_within += std::abs(z) <= 3.0;
        z2 += z * z;
      }
      const double m2 = e.dot(C.ldlt().solve(e));
      maha_within += m2 <= kChi2_3_9973;
      e2 += e.squaredNorm();
      sigma_norm.push_back(sig.norm());
      err_norm.push_back(std::sqrt(m2 / 3.0));
      ++points;
    }
  }
  ASSERT_GT(points, 100000u);
  const double rms = std::sqrt(e2 / points);
  const double axis_frac = static_cast<double>(axis_within) / (3.0 * points);
  const double maha_frac = static_cast<double>(maha_within) / points;
  const double z_rms = std::sqrt(z2 / (3.0 * points));
  std::printf("%s: %zu points, RMS error %.4f m, median sigma (3-D) %.4f m, normalised per-axis RMS %.3f, "
              "per-axis within 3 sigma %.4f, Mahalanobis within chi2_3(0.9973) %.4f, median sqrt(m2/3) %.3f\n",
              k.name, points, rms, median(sigma_norm), z_rms, axis_frac, maha_frac, median(err_norm));
  std::printf("%s: pose error RMS in sigmas pos (E,N,U) %.2f %.2f %.2f att (r,p,h) %.2f %.2f %.2f; worst pos %.2f att %.2f\n",
              k.name, std::sqrt(pose_pos_z2.x()), std::sqrt(pose_pos_z2.y()), std::sqrt(pose_pos_z2.z()),
              std::sqrt(pose_att_z2.x()), std::sqrt(pose_att_z2.y()), std::sqrt(pose_att_z2.z()), worst_pose_pos,
              worst_pose_att);
  record("points", static_cast<double>(points));
  record("rms_error_m", rms);
  record("median_sigma_m", median(sigma_norm));
  record("normalised_error_rms", z_rms);
  record("fraction_within_3sigma_per_axis", axis_frac);
  record("fraction_within_chi2_3_9973", maha_frac);
  record("pose_position_error_rms_sigmas_E", std::sqrt(pose_pos_z2.x()));
  record("pose_position_error_rms_sigmas_N", std::sqrt(pose_pos_z2.y()));
  record("pose_position_error_rms_sigmas_U", std::sqrt(pose_pos_z2.z()));
  record("pose_attitude_error_rms_sigmas_roll", std::sqrt(pose_att_z2.x()));
  record("pose_attitude_error_rms_sigmas_pitch", std::sqrt(pose_att_z2.y()));
  record("pose_attitude_error_rms_sigmas_heading", std::sqrt(pose_att_z2.z()));
  EXPECT_GE(axis_frac, 0.99);
  EXPECT_GE(maha_frac, 0.99);
  // Not vacuous: sigmas inflated more than ~3x would pass the 3-sigma checks trivially (seen here:
  // 0.44 .. 0.98 over the cases; few independent samples, so no tight band around 1).
  EXPECT_GE(z_rms, 0.3);
}

INSTANTIATE_TEST_SUITE_P(Grades, GeoreferenceWithFilter,
                         ::testing::Values(Case{ImuGrade::tactical(), "tactical", true}, Case{ImuGrade::consumer(), "consumer", true},
                                           Case{ImuGrade::consumer(), "consumer_seed32", true, 32},
                                           Case{ImuGrade::consumer(), "consumer_seed33", true, 33},
                                           Case{ImuGrade::consumer(), "consumer_seed34", true, 34},
                                           Case{ImuGrade::tactical(), "tactical_uncalibrated", false},
                                           Case{ImuGrade::consumer(), "consumer_uncalibrated", false}),
                         [](const auto& info) { return std::string(info.param.name); });
