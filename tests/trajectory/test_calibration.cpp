// Sensor error models and on-the-fly calibration from GNSS baselines: exact on simulated drives,
// and on the real comma2k19 drive against the values its reference implies (folder README).

#include "support/data.hpp"
#include "core/constants.hpp"
#include "trajectory/calibration/baseline_calibration.hpp"
#include "trajectory/geodesy/geodesy.hpp"
#include "io/npy.hpp"
#include "trajectory/calibration/sensor_error_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace georeg::trajectory;

namespace {

TimeSeries<1> scalar_series(const std::string& name, const std::vector<double>& t, const std::vector<double>& v) {
  return make_scalar_series(name, TimeScale::Relative, t, v);
}

const std::string kComma = "trajectory/comma2k19_example1/original/";

NpyArray comma(const std::string& relative) { return read_npy(georeg::test::data_path(kComma + relative)); }

}  // namespace

TEST(SensorErrorModel, LinearModelInclinationAndLeverArm) {
  const LinearErrorModel m{0.01, -0.2};
  EXPECT_DOUBLE_EQ(m.correct(10.0), 1.01 * 10.0 - 0.2);
  EXPECT_NEAR(m.correct(m.raw_for(3.7)), 3.7, 1e-15);
  EXPECT_NEAR(correct_inclination(0.5, 0.05), 0.5 - kStandardGravity * 0.05, 1e-15);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(georeg::kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d ref = reduce_lever_arm(Eigen::Vector3d(10, 20, 3), R, Eigen::Vector3d(1.0, 0.0, 1.5));
  EXPECT_LT((ref - Eigen::Vector3d(10, 19, 1.5)).norm(), 1e-12);
}

TEST(BaselineCalibration, RecoversSimulatedScaleAndOffsetExactly) {
  // A drive of 12 m/s: straight, then a left curve of radius 150 m; 10 Hz GNSS, 100 Hz sensors.
  std::vector<double> t_gnss, course, t_sens, odo, gyro;
  std::vector<Eigen::Vector2d> en;
  const double v = 12.0, radius = 150.0, t_turn = 30.0, true_scale = 1.0087, offset = 0.0123;
  auto state = [&](double t, Eigen::Vector2d& p, double& az, double& rate) {
    if (t < t_turn) {
      p = {0.0, v * t};
      az = 0.0;
      rate = 0.0;
    } else {
      const double ang = v * (t - t_turn) / radius;  // turning left: azimuth decreases
      p = {-radius * (1.0 - std::cos(ang)), v * t_turn + radius * std::sin(ang)};
      az = -ang;
      rate = -v / radius;
    }
  };
  for (int k = 0; k <= 900; ++k) {
    const double t = 0.1 * k;
    Eigen::Vector2d p;
    double az, rate;
    state(t, p, az, rate);
    t_gnss.push_back(t);
    en.push_back(p);
    course.push_back(az);
  }
  for (int k = 0; k <= 9000; ++k) {
    const double t = 0.01 * k;
    Eigen::Vector2d p;
    double az, rate;
    state(t, p, az, rate);
    t_sens.push_back(t);
    odo.push_back(v / true_scale);  // the odometer reads short; scale = true / odometer distance
    gyro.push_back(rate + offset);
  }
  const CalibrationEstimate s = odometer_scale_from_gnss(t_gnss, en, scalar_series("odo", t_sens, odo), 100.0, 2.0);
  EXPECT_NEAR(s.value, true_scale, 2e-4);  // chords of 2 m on the curve: path shorter by ~1e-5
  EXPECT_GE(s.baselines(), 9u);
  const CalibrationEstimate g = gyro_z_offset_from_gnss(t_gnss, course, scalar_series("gyro", t_sens, gyro), 10.0);
  // Exact but for the trapezoid across the rate step at the start of the curve (one 0.01 s sample).
  EXPECT_NEAR(g.value, offset, 2e-5);
  EXPECT_LT(g.std_dev, 5e-5);
  EXPECT_THROW(odometer_scale_from_gnss(t_gnss, en, scalar_series("odo", t_sens, odo), 5000.0), std::invalid_argument);
}

TEST(BaselineCalibration, Comma2k19OdometerScaleAndGyroOffset) {
  // u-blox fixes: columns lat, lon, speed, utc_ms, altitude (ellipsoidal), bearing [deg]; times t_boot.
  const NpyArray fix = comma("processed_log/GNSS/live_gnss_ublox/value");
  const std::vector<double> t_fix = comma("processed_log/GNSS/live_gnss_ublox/t").column();
  const EnuFrame frame(Geodetic::from_degrees(fix.at(0, 0), fix.at(0, 1), fix.at(0, 4)));
  std::vector<Eigen::Vector2d> en;
  std::vector<double> course;
  for (std::size_t i = 0; i < fix.rows(); ++i) {
    const Enu p = frame.from_geodetic(Geodetic::from_degrees(fix.at(i, 0), fix.at(i, 1), fix.at(i, 4)));
    en.emplace_back(p.enu_m.x(), p.enu_m.y());
    course.push_back(fix.at(i, 5) * georeg::kPi / 180.0);
  }
  const TimeSeries<1> can = scalar_series("can_speed", comma("processed_log/CAN/speed/t").column(),
                                          comma("processed_log/CAN/speed/value").column());
  const CalibrationEstimate scale = odometer_scale_from_gnss(t_fix, en, can, 100.0, 10.0);
  RecordProperty("odometer_scale", std::to_string(scale.value) + " +- " + std::to_string(scale.sigma_mean) + " (" +
                                       std::to_string(scale.baselines()) + " baselines)");
  EXPECT_NEAR(scale.value, 1.0 / 0.9914, 0.002 * 1.0087);  // README: CAN / reference speed = 0.9914
  EXPECT_GE(scale.baselines(), 5u);

  // Gyro z offset of the raw (uncalibrated) down-axis gyro from GNSS course changes, against the
  // reference: mean(gyro_uncal_down - reference heading rate) over the drive.
  const std::vector<double> t_imu = comma("processed_log/IMU/gyro_uncalibrated/t").column();
  const std::vector<double> gyro_down = comma("processed_log/IMU/gyro_uncalibrated/value").column(2);
  const TimeSeries<1> gyro = scalar_series("gyro_uncal_down", t_imu, gyro_down);
  const CalibrationEstimate offset = gyro_z_offset_from_gnss(t_fix, course, gyro, 10.0);

  const std::vector<double> t_ref = read_npy(georeg::test::data_path("trajectory/comma2k19_example1/original/global_pose/frame_times")).column();
  const NpyArray q = read_npy(georeg::test::data_path("trajectory/comma2k19_example1/original/global_pose/frame_orientations"));
  const NpyArray pos = read_npy(georeg::test::data_path("trajectory/comma2k19_example1/original/global_pose/frame_positions"));
  std::vector<double> heading;
  for (std::size_t i = 0; i < q.rows(); ++i) {
    const Eigen::Quaterniond qi(q.at(i, 0), q.at(i, 1), q.at(i, 2), q.at(i, 3));  // w, x, y, z
    const Geodetic g = ecef_to_geodetic(Ecef{Eigen::Vector3d(pos.at(i, 0), pos.at(i, 1), pos.at(i, 2))});
    const Eigen::Vector3d fwd = R_enu_ecef(g) * (qi.normalized().toRotationMatrix() * Eigen::Vector3d::UnitX());
    heading.push_back(std::atan2(fwd.x(), fwd.y()));
  }
  // Reference offset: gyro integrated over the reference span minus the reference heading change.
  double integral = 0.0;
  for (std::size_t k = 0; k + 1 < t_imu.size(); ++k) {
    if (t_imu[k] >= t_ref.front() && t_imu[k + 1] <= t_ref.back()) integral += 0.5 * (gyro_down[k] + gyro_down[k + 1]) * (t_imu[k + 1] - t_imu[k]);
  }
  double d_heading = 0.0;
  for (std::size_t i = 1; i < heading.size(); ++i) d_heading += std::remainder(heading[i] - heading[i - 1], 2 * georeg::kPi);
  const double reference_offset = (integral - d_heading) / (t_ref.back() - t_ref.front());
  RecordProperty("gyro_z_offset", std::to_string(offset.value) + " +- " + std::to_string(offset.sigma_mean) +
                                      " rad/s, reference " + std::to_string(reference_offset));
  EXPECT_NEAR(offset.value, reference_offset, 0.005);
  EXPECT_GT(std::abs(reference_offset), 0.05);  // the Android bias the raw gyro carries (README: +0.068 rad/s)
}
