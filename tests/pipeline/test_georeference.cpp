// Georeferencing (pipeline/georeferencing/georeference.hpp, scanner_calibration.hpp) on a simulated drive whose
// truth is exact: 10 m/s along the street, an HDL-32E at 10 Hz, a trajectory sampled at 200 Hz
// with heading / roll / pitch oscillations (so de-skew has rotation to undo as well). The simulator
// casts every firing column from the pose interpolated (linear + SLERP, the test's own code) from
// the same samples, so the georeferenced points must land on the scene surfaces to rounding.
// Checked: <= 2 mm RMS with de-skew from per-point time and from azimuth timing; the façade
// doubling without de-skew (~ speed x sweep time); lever arm + boresight from calib.yaml; UTM-scale
// coordinates through LAS write/read to 0.1 mm, the grid scale k, thread-count independence;
// the pose cache against exact SLERP; malformed calib.yaml errors.

#include "support/scratch_dir.hpp"
#include "core/constants.hpp"
#include "io/error.hpp"
#include "io/las.hpp"
#include "pipeline/georeferencing/georeference.hpp"
#include "pipeline/georeferencing/scanner_calibration.hpp"
#include "pipeline/simulation/simulate_scanner.hpp"
#include "pipeline/simulation/simulate_scene.hpp"
#include "trajectory/time/interpolation.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>

using namespace georeg;
using namespace georeg::pipeline;
using namespace georeg::simulation;
namespace fs = std::filesystem;

namespace {

constexpr double kSpeed = 10.0, kT0 = 1000.0, kSweep = 0.1;
constexpr int kSweeps = 10;

void record(const std::string& key, double value) {
  std::ostringstream text;
  text << std::setprecision(5) << value;
  ::testing::Test::RecordProperty(key, text.str());
}

/// The drive's body poses at 200 Hz: x forward along the street at 10 m/s, small heading, roll and
/// pitch oscillations, body origin `height` above the street's centre line.
trajectory::PoseTrajectory drive(const Eigen::Vector3d& origin, double height) {
  trajectory::PoseTrajectory traj;
  traj.name = "simulated drive";
  for (int k = -10; k <= 220; ++k) {
    const double tau = 0.005 * k, t = kT0 + tau;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(3.0 * kRadPerDeg * std::sin(kPi * tau), Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(0.4 * kRadPerDeg * std::sin(2 * kPi * 0.9 * tau), Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(0.5 * kRadPerDeg * std::sin(2 * kPi * 1.3 * tau), Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    T.translation() = origin + Eigen::Vector3d(-6.0 + kSpeed * tau, 0.3 * std::sin(0.5 * tau), height);
    traj.t_s.push_back(t);
    traj.T_world_body.push_back(T);
    traj.sigma_position_m.emplace_back(0.01 + 0.001 * k, 0.012, 0.02);
    traj.sigma_attitude_rad.emplace_back(0.01 * kRadPerDeg, 0.01 * kRadPerDeg, 0.05 * kRadPerDeg);
  }
  return traj;
}

/// The test's own pose interpolation (independent of the georeferencer's pose cache).
Eigen::Isometry3d reference_pose(const trajectory::PoseTrajectory& traj, double t) {
  const trajectory::Bracket b = trajectory::bracket_epochs(traj.t_s, traj.name, {t}).front();
  const Eigen::Isometry3d& A = traj.T_world_body[b.i0];
  const Eigen::Isometry3d& B = traj.T_world_body[std::min(b.i0 + 1, traj.size() - 1)];
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = trajectory::slerp_shortest(Eigen::Quaterniond(A.linear()), Eigen::Quaterniond(B.linear()), b.weight)
                   .toRotationMatrix();
  T.translation() = (1.0 - b.weight) * A.translation() + b.weight * B.translation();
  return T;
}

struct Drive {
  Scene scene;
  trajectory::PoseTrajectory traj;
  Eigen::Isometry3d T_body_scanner;
  std::vector<SimulatedScan> sweeps;
};

Drive simulate_drive(const Eigen::Vector3d& origin, const Eigen::Isometry3d& T_body_scanner, double body_height,
                     int sweeps = kSweeps) {
  StreetOptions street;
  street.origin = origin;
  Drive d{make_street_scene(street), drive(origin, body_height), T_body_scanner, {}};
  LidarOptions lidar = LidarOptions::hdl32e();
  lidar.range_noise_sigma_m = 0.0;  // isolates georeferencing; range noise would add in quadrature
  lidar.threads = 2;
  const auto pose = [&d](double t) { return reference_pose(d.traj, t) * d.T_body_scanner; };
  for (int k = 0; k < sweeps; ++k) d.sweeps.push_back(simulate_lidar_sweep(d.scene, lidar, pose, kT0 + kSweep * k, k));
  return d;
}

const Drive& identity_drive() {
  static const Drive d = simulate_drive(Eigen::Vector3d::Zero(), Eigen::Isometry3d::Identity(), 1.8);
  return d;
}

struct Errors {
  double rms_truth = 0.0, max_truth = 0.0;  ///< |p - exact hit point|
  double rms_surface = 0.0;                 ///< distance to the scene surface (every 5th point)
  std::size_t points = 0;
};

Errors errors(const Drive& d, const std::vector<io::PointCloud>& clouds) {
  Errors e;
  double s2 = 0.0, d2 = 0.0;
  std::size_t nd = 0;
  for (std::size_t f = 0; f < clouds.size(); ++f) {
    const SimulatedScan& scan = d.sweeps[f];
    EXPECT_EQ(clouds[f].size(), scan.cloud.size());
    for (std::size_t i = 0; i < clouds[f].size(); ++i) {
      const double err = (clouds[f].points[i] - scan.truth.point_world[i]).norm();
      s2 += err * err;
      e.max_truth = std::max(e.max_truth, err);
      if (i % 5 == 0) {
        const double ds = d.scene.distance_to_surface(clouds[f].points[i]).distance;
        d2 += ds * ds;
        ++nd;
      }
    }
    e.points += clouds[f].size();
  }
  e.rms_truth = std::sqrt(s2 / static_cast<double>(e.points));
  e.rms_surface = std::sqrt(d2 / static_cast<double>(nd));
  return e;
}

std::string temp_path(const std::string& name) {
  static const georeg::test::ScratchDir dir;
  return dir.file(name);
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

}  // namespace

TEST(Georeference, DeskewedDriveLiesOnTheSurfaces) {
  const Drive& d = identity_drive();
  const Georeferencer g(d.traj, d.T_body_scanner);
  std::vector<io::PointCloud> clouds;
  for (const SimulatedScan& s : d.sweeps) clouds.push_back(g.georeference(s.cloud));
  const Errors e = errors(d, clouds);
  EXPECT_LE(e.rms_surface, 0.002);
  EXPECT_LE(e.rms_truth, 0.002);
  EXPECT_LT(e.max_truth, 1e-6);  // the pose cache's bound is ~1e-9 of the range
  ASSERT_TRUE(clouds[0].has_intensity() && clouds[0].has_ring() && clouds[0].has_time());
  EXPECT_EQ(clouds[0].intensity[7], d.sweeps[0].cloud.intensity[7]);
  EXPECT_EQ(clouds[0].time[7], d.sweeps[0].cloud.time[7]);
  record("deskew_points", static_cast<double>(e.points));
  record("deskew_rms_to_surface_m", e.rms_surface);
  record("deskew_rms_to_truth_m", e.rms_truth);
  record("deskew_max_to_truth_m", e.max_truth);
}

TEST(Georeference, AzimuthTimingWithoutPointTimes) {
  // The same sweeps with their time field removed: times come from the sweep start / end and
  // each point's azimuth (the HDL-32E spins clockwise from azimuth 0).
  const Drive& d = identity_drive();
  const Georeferencer g(d.traj, d.T_body_scanner);
  std::vector<io::PointCloud> clouds;
  double max_dt = 0.0;
  for (int k = 0; k < kSweeps; ++k) {
    io::PointCloud scan = d.sweeps[k].cloud;
    const std::vector<double> true_time = scan.time;
    scan.time.clear();
    FrameTiming timing{kT0 + kSweep * k, kT0 + kSweep * (k + 1), 0.0, true};
    clouds.push_back(g.georeference(scan, timing));
    for (std::size_t i = 0; i < scan.size(); ++i) max_dt = std::max(max_dt, std::abs(clouds.back().time[i] - true_time[i]));
  }
  const Errors e = errors(d, clouds);
  EXPECT_LT(max_dt, 1e-9);
  EXPECT_LE(e.rms_surface, 0.002);
  EXPECT_LT(e.max_truth, 1e-6);
  record("azimuth_timing_max_time_error_s", max_dt);
  record("azimuth_timing_rms_to_surface_m", e.rms_surface);

  io::PointCloud no_time = d.sweeps[0].cloud;
  no_time.time.clear();
  EXPECT_THROW(g.georeference(no_time), std::invalid_argument);
}

TEST(Georeference, WithoutDeskewTheFacadeDoubles) {
  // One pose per sweep (its start): a point fired dt after the start lands v dt behind where it
  // belongs, so where the sweep closes the same façade shows twice, ~ speed x sweep time apart.
  const Drive& d = identity_drive();
  GeoreferenceOptions o;
  o.deskew = false;
  const Georeferencer g(d.traj, d.T_body_scanner, o);
  std::vector<io::PointCloud> clouds;
  for (const SimulatedScan& s : d.sweeps) clouds.push_back(g.georeference(s.cloud));
  const Errors e = errors(d, clouds);
  // Along-track offset of façade points at the sweep's end vs its start (first / last 5 %).
  double doubling_sum = 0.0;
  int sweeps_used = 0;
  for (int k = 0; k < kSweeps; ++k) {
    const SimulatedScan& s = d.sweeps[k];
    double early = 0.0, late = 0.0;
    std::size_t n_early = 0, n_late = 0;
    for (std::size_t i = 0; i < s.cloud.size(); ++i) {
      if (d.scene.primitives()[s.truth.primitive[i]].surface != SurfaceClass::Facade) continue;
      const double along = (clouds[k].points[i] - s.truth.point_world[i]).x();
      const double phase = (s.cloud.time[i] - (kT0 + kSweep * k)) / kSweep;
      if (phase < 0.05) early += along, ++n_early;
      if (phase > 0.95) late += along, ++n_late;
    }
    if (n_early > 100 && n_late > 100) {
      doubling_sum += early / n_early - late / n_late;
      ++sweeps_used;
    }
  }
  ASSERT_GT(sweeps_used, kSweeps / 2);
  const double doubling = doubling_sum / sweeps_used;
  EXPECT_NEAR(doubling, 0.95 * kSpeed * kSweep, 0.1 * kSpeed * kSweep);  // phases 0.025 and 0.975 on average
  EXPECT_GT(e.rms_surface, 0.05);
  record("no_deskew_facade_doubling_m", doubling);
  record("no_deskew_expected_speed_x_sweep_m", kSpeed * kSweep);
  record("no_deskew_rms_to_surface_m", e.rms_surface);
  record("no_deskew_rms_to_truth_m", e.rms_truth);
}

TEST(Georeference, LeverArmAndBoresightFromCalibrationYaml) {
  ScannerCalibration c;
  c.lever_arm_m = {0.4, -0.25, 1.3};
  c.boresight_rpy_rad = Eigen::Vector3d(0.8, -0.5, 92.0) * kRadPerDeg;
  c.lever_arm_sigma_m = Eigen::Vector3d::Constant(0.005);
  c.boresight_sigma_rad = Eigen::Vector3d::Constant(0.01 * kRadPerDeg);
  const std::string yaml = temp_path("calib.yaml");
  write_scanner_calibration(yaml, c);
  const ScannerCalibration read = read_scanner_calibration(yaml);
  fs::remove(yaml);
  EXPECT_TRUE(read.T_body_scanner().isApprox(c.T_body_scanner(), 1e-14));
  EXPECT_NEAR(read.boresight_sigma_rad.x(), 0.01 * kRadPerDeg, 1e-18);
  // Yaw 90 deg turns the scanner x axis onto body y.
  EXPECT_TRUE(boresight_rotation({0, 0, 90 * kRadPerDeg}).col(0).isApprox(Eigen::Vector3d::UnitY(), 1e-15));

  const Drive d = simulate_drive(Eigen::Vector3d::Zero(), c.T_body_scanner(), 0.5, 4);
  const Georeferencer g(d.traj, read.T_body_scanner());
  const Georeferencer wrong(d.traj, Eigen::Isometry3d::Identity());
  std::vector<io::PointCloud> clouds, uncalibrated;
  for (const SimulatedScan& s : d.sweeps) {
    clouds.push_back(g.georeference(s.cloud));
    uncalibrated.push_back(wrong.georeference(s.cloud));
  }
  const Errors e = errors(d, clouds), u = errors(d, uncalibrated);
  EXPECT_LE(e.rms_surface, 0.002);
  EXPECT_LT(e.max_truth, 1e-6);
  EXPECT_GT(u.rms_truth, 1.0);  // the calibration matters
  record("lever_boresight_rms_to_surface_m", e.rms_surface);
  record("lever_boresight_uncalibrated_rms_to_truth_m", u.rms_truth);
}

TEST(Georeference, UtmScaleThroughLasKeepsTenthMillimetre) {
  const Eigen::Vector3d origin(500123.4567, 5400789.0123, 250.0);
  const Drive d = simulate_drive(origin, Eigen::Isometry3d::Identity(), 1.8, 3);
  trajectory::PoseTrajectory traj = d.traj;
  traj.world.kind = trajectory::WorldFrame::Kind::Utm;
  traj.world.zone = {32, true};
  GeoreferenceOptions o;
  o.grid_scale = false;  // the simulated world is Cartesian: compare without the projection's scale
  const Georeferencer g(traj, d.T_body_scanner, o);

  FrameSource source;
  source.count = d.sweeps.size();
  source.load = [&d](std::size_t i, ScanFrame& f) { f.cloud = d.sweeps[i].cloud; };
  const std::string las1 = temp_path("utm_1.las"), las3 = temp_path("utm_3.las");
  LasOutputOptions lo;
  const GeoreferenceSummary s1 = georeference_to_las(g, source, las1, lo);
  lo.threads = 3;
  lo.frames_in_flight = 2;  // batches that do not divide the frame count
  std::size_t progress_calls = 0;
  const GeoreferenceSummary s3 =
      georeference_to_las(g, source, las3, lo, [&](std::size_t, std::size_t, std::uint64_t) { ++progress_calls; });
  EXPECT_EQ(progress_calls, d.sweeps.size());

  const io::LasFile f1 = io::read_las_file(las1), f3 = io::read_las_file(las3);
  EXPECT_EQ(f1.points.records.size(), s1.points_written);
  EXPECT_TRUE(f1.points.records == f3.points.records) << "output depends on the thread count";
  EXPECT_EQ(s1.points_written, s3.points_written);
  EXPECT_EQ(f1.header.point_format, 6);
  const std::string wkt = io::las_wkt(f1.header).value_or("");
  EXPECT_NE(wkt.find("UTM zone 32N"), std::string::npos) << wkt;
  EXPECT_NE(wkt.find("\"32632\""), std::string::npos) << wkt;
  EXPECT_TRUE(s1.has_sigmas);
  EXPECT_GT(s1.sigma_horizontal_max_m, s1.sigma_horizontal_min_m);

  // Every record against the in-memory double result: within half the 0.1 mm resolution.
  double max_diff = 0.0, s2 = 0.0;
  std::size_t r = 0;
  for (std::size_t k = 0; k < d.sweeps.size(); ++k) {
    const io::PointCloud c = g.georeference(d.sweeps[k].cloud);
    for (std::size_t i = 0; i < c.size(); ++i, ++r) {
      const io::LasPoint& p = f1.points.records[r];
      const Eigen::Vector3d q(p.x * f1.header.scale[0] + f1.header.offset[0], p.y * f1.header.scale[1] + f1.header.offset[1],
                              p.z * f1.header.scale[2] + f1.header.offset[2]);
      max_diff = std::max(max_diff, (q - c.points[i]).cwiseAbs().maxCoeff());
      const double ds = d.scene.distance_to_surface(q).distance;
      s2 += ds * ds;
      ASSERT_EQ(p.point_source_id, k);
      ASSERT_EQ(p.gps_time, c.time[i]);
      ASSERT_EQ(p.intensity, static_cast<std::uint16_t>(std::lround(c.intensity[i])));
    }
  }
  EXPECT_EQ(r, f1.points.records.size());
  EXPECT_LE(max_diff, 0.5e-4 + 1e-9);
  const double rms_surface = std::sqrt(s2 / static_cast<double>(r));
  EXPECT_LE(rms_surface, 0.002);
  EXPECT_TRUE(s1.bounds.min().x() > 500000.0 && s1.bounds.max().y() < 5401000.0);
  record("utm_las_max_coordinate_error_m", max_diff);
  record("utm_las_rms_to_surface_m", rms_surface);

  // The voxel filter keeps one point per voxel and counts the rest.
  lo.voxel_m = 0.5;
  const GeoreferenceSummary sv = georeference_to_las(g, source, las3, lo);
  EXPECT_LT(sv.points_written, s1.points_written / 3);
  EXPECT_EQ(sv.points_written + sv.dropped_voxel, s1.points_written);
  fs::remove(las1);
  fs::remove(las3);

  // Grid scale on: horizontal offsets from the body shrink by k = 0.9996 near the central meridian.
  o.deskew = false;  // one pose, so the body origin of every point is the same
  const Georeferencer cartesian(traj, d.T_body_scanner, o);
  o.grid_scale = true;
  const Georeferencer grid(traj, d.T_body_scanner, o);
  const io::PointCloud a = cartesian.georeference(d.sweeps[0].cloud), b = grid.georeference(d.sweeps[0].cloud);
  const Eigen::Vector3d body = g.T_world_body(d.sweeps[0].cloud.time.front()).translation();
  double max_k_err = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const Eigen::Vector3d da = a.points[i] - body, db = b.points[i] - body;
    max_k_err = std::max({max_k_err, (db.head<2>() - 0.9996 * da.head<2>()).norm(), std::abs(db.z() - da.z())});
  }
  EXPECT_LT(max_k_err, 1e-6);
}

TEST(Georeference, FailureLeavesNoFile) {
  const Drive& d = identity_drive();
  const Georeferencer g(d.traj, d.T_body_scanner);
  FrameSource source;
  source.count = 3;
  source.load = [&d](std::size_t i, ScanFrame& f) {
    f.cloud = d.sweeps[i].cloud;
    if (i == 2) f.cloud.time.clear();  // neither time nor timing
  };
  source.name = [](std::size_t i) { return "scan_" + std::to_string(i) + ".pcd"; };
  const std::string las = temp_path("fail.las");
  try {
    georeference_to_las(g, source, las);
    FAIL() << "expected an error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("scan_2.pcd"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(las));
}

TEST(Georeference, PoseCacheMatchesSlerpFiltersAndGaps) {
  // A 10 Hz trajectory turning at 60 deg/s (coarser and faster than any real sensor log).
  trajectory::PoseTrajectory traj;
  for (int k = 0; k <= 20; ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(60 * kRadPerDeg * 0.1 * k, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(0.05 * k * k * kRadPerDeg, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(3.0 * k, 0.1 * k * k, 0.0);
    traj.t_s.push_back(0.1 * k + (k > 15 ? 0.5 : 0.0));  // a 0.6 s gap between poses 15 and 16
    traj.T_world_body.push_back(T);
  }
  Eigen::Isometry3d T_bs = Eigen::Isometry3d::Identity();
  T_bs.translation() = Eigen::Vector3d(0.5, 0.1, 1.5);
  GeoreferenceOptions o;
  o.max_gap_s = 0.3;
  o.min_range_m = 2.0;
  o.max_range_m = 120.0;
  const Georeferencer g(traj, T_bs, o);
  io::PointCloud scan;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-100.0, 100.0), ut(-0.1, 2.3);
  for (int i = 0; i < 20000; ++i) {
    scan.points.emplace_back(u(rng), u(rng), 0.2 * u(rng));
    scan.time.push_back(ut(rng));  // unsorted: the cursor's binary-search fallback
  }
  GeoreferencedFrame f;
  g.georeference(scan, nullptr, f);
  double max_err = 0.0;
  std::size_t expected_kept = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double t = scan.time[i], r = scan.points[i].norm();
    const bool in_gap = t > traj.t_s[15] && t < traj.t_s[16];
    if (t >= 0.0 && t <= traj.t_s.back() && !in_gap && r >= 2.0 && r <= 120.0) ++expected_kept;
  }
  for (std::size_t k = 0; k < f.world.size(); ++k) {
    const std::uint32_t i = f.source_index[k];
    max_err = std::max(max_err, (f.world[k] - g.T_world_body(scan.time[i]) * T_bs * scan.points[i]).norm());
  }
  EXPECT_EQ(f.world.size(), expected_kept);
  EXPECT_EQ(f.stats.points_out + f.stats.dropped_range + f.stats.dropped_no_pose, scan.size());
  EXPECT_GT(f.stats.dropped_no_pose, 1000u);
  EXPECT_LT(max_err, 2e-7);  // 1.25e-9 x range (<= 0.2 um at 120 m)
  record("pose_cache_max_error_m_at_120m", max_err);

  // Elevation window and azimuth sector.
  GeoreferenceOptions w;
  w.min_elevation_rad = -10 * kRadPerDeg;
  w.max_elevation_rad = 5 * kRadPerDeg;
  w.sector_start_rad = -45 * kRadPerDeg;
  w.sector_span_rad = 90 * kRadPerDeg;
  const Georeferencer gw(traj, T_bs, w);
  gw.georeference(scan, nullptr, f);
  for (std::size_t k = 0; k < f.world.size(); ++k) {
    const Eigen::Vector3d& p = scan.points[f.source_index[k]];
    ASSERT_LE(std::abs(std::atan2(p.y(), p.x())), 45 * kRadPerDeg + 1e-12);
    const double el = std::asin(p.z() / p.norm());
    ASSERT_TRUE(el >= -10 * kRadPerDeg - 1e-12 && el <= 5 * kRadPerDeg + 1e-12);
  }
  EXPECT_GT(f.stats.dropped_angle, scan.size() / 2);
  EXPECT_GT(f.world.size(), 100u);
}

TEST(Georeference, TransformSpeed) {
  // Measured, not asserted (docs/design.md: speed lives in bench/).
  const Drive& d = identity_drive();
  const Georeferencer g(d.traj, d.T_body_scanner);
  GeoreferencedFrame f;
  std::size_t points = 0;
  g.georeference(d.sweeps[0].cloud, nullptr, f);  // buffers grown once
  const auto start = std::chrono::steady_clock::now();
  for (int rep = 0; rep < 5; ++rep) {
    for (const SimulatedScan& s : d.sweeps) {
      g.georeference(s.cloud, nullptr, f);
      points += f.world.size();
    }
  }
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  record("georeference_points_per_s_1thread", static_cast<double>(points) / sec);
  std::printf("georeference: %.1f M points/s on one thread (%zu points)\n", points / sec / 1e6, points);
}

TEST(ScannerCalibrationYaml, MalformedFilesNameTheKey) {
  const std::string path = temp_path("bad_calib.yaml");
  const auto expect_error = [&](const std::string& text, const std::vector<std::string>& phrases) {
    write_text(path, text);
    try {
      read_scanner_calibration(path);
      ADD_FAILURE() << "no error for: " << text;
    } catch (const io::InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find(path), std::string::npos) << msg;
      for (const std::string& p : phrases) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
    }
  };
  expect_error("lever_arm_m: [0, 0, 1]\nboresight_deg: [0, 0, 0]\nlever_arm: [1, 2, 3]\n", {"lever_arm", "unknown key", "line 3"});
  expect_error("boresight_deg: [0, 0, 0]\n", {"lever_arm_m", "missing"});
  expect_error("lever_arm_m: [0, 0, 1]\n", {"boresight_deg", "missing"});
  expect_error("lever_arm_m: [0, 0]\nboresight_deg: [0, 0, 0]\n", {"lever_arm_m", "three numbers"});
  expect_error("lever_arm_m: [0, abc, 1]\nboresight_deg: [0, 0, 0]\n", {"lever_arm_m", "'abc'"});
  expect_error("lever_arm_m: [0, 0, 1]\nboresight_deg: [0, 0, 0]\nboresight_sigma_deg: -0.1\n",
               {"boresight_sigma_deg", ">= 0"});
  expect_error("lever_arm_m: [0, 0, 1\nboresight_deg: [0, 0, 0]\n", {"YAML syntax error"});
  expect_error("- 1\n- 2\n", {"mapping"});
  fs::remove(path);
  EXPECT_THROW(read_scanner_calibration(temp_path("missing.yaml")), io::InputError);

  // One sigma for all three axes.
  write_text(path, "lever_arm_m: [0.1, 0.2, 1.5]\nlever_arm_sigma_m: 0.003\nboresight_deg: [0, 0, 90]\n");
  const ScannerCalibration c = read_scanner_calibration(path);
  fs::remove(path);
  EXPECT_EQ(c.lever_arm_sigma_m, Eigen::Vector3d::Constant(0.003));
  EXPECT_NEAR(c.boresight_rpy_rad.z(), kPi / 2, 1e-15);
}
