// Trajectory files and the attitude convention: roll / pitch / heading <-> R_level_body against the
// NED/FRD textbook form and by the body axes' directions; round trips of TUM, KITTI and the georeg
// CSV (times and positions bit-exact, rotations to rounding, at UTM scale too); world frames
// (local ENU, UTM with grid convergence, ECEF) converted both ways; format detection; malformed
// files raising io::InputError that names the file and the line; the comma2k19 readers on the real
// files.

#include "support/scratch_dir.hpp"
#include "core/constants.hpp"
#include "trajectory/poses/navigation_solution.hpp"
#include "trajectory/poses/pose_trajectory_io.hpp"

#include "io/error.hpp"
#include "support/data.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace fs = std::filesystem;
namespace gt = georeg::trajectory;

namespace {


class TrajectoryIo : public ::testing::Test {
 protected:
  std::string path(const std::string& name) const { return dir_.file(name); }
  std::string write(const std::string& name, const std::string& text) const { return dir_.write(name, text); }
  static std::string slurp(const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  /// The InputError message of reading `file` with `read`; a failure if none is thrown.
  template <class F>
  static std::string input_error(F&& read) {
    try {
      read();
    } catch (const georeg::io::InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "expected io::InputError";
    return "";
  }
  georeg::test::ScratchDir dir_;
};

gt::WorldFrame local_enu() {
  gt::WorldFrame w;
  w.kind = gt::WorldFrame::Kind::LocalEnu;
  w.origin = gt::Geodetic::from_degrees(37.7210000089, -122.472299089, 31.6392);
  return w;
}

gt::WorldFrame utm10() {
  gt::WorldFrame w;
  w.kind = gt::WorldFrame::Kind::Utm;
  w.zone = gt::UtmZone{10, true};
  return w;
}

/// Random poses with awkward numbers (full 17-digit doubles), times strictly increasing.
gt::PoseTrajectory random_trajectory(const gt::WorldFrame& world, Eigen::Vector3d centre, std::size_t n = 50,
                                     unsigned seed = 7) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  gt::PoseTrajectory t;
  t.name = "random";
  t.world = world;
  t.time_scale = gt::TimeScale::GpsWeekSeconds;
  double time = 404106.397000123;
  for (std::size_t i = 0; i < n; ++i) {
    time += 0.05 + 0.01 * (u(rng) + 1);
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    T.translation() = centre + 300.0 * Eigen::Vector3d(u(rng), u(rng), 0.1 * u(rng));
    t.t_s.push_back(time);
    t.T_world_body.push_back(T);
  }
  return t;
}

void expect_same_poses(const gt::PoseTrajectory& a, const gt::PoseTrajectory& b, double rot_tol) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.t_s[i], b.t_s[i]) << i;  // bit-exact: shortest round-trip printing
    EXPECT_EQ(a.T_world_body[i].translation(), b.T_world_body[i].translation()) << i;
    EXPECT_LE((a.T_world_body[i].linear() - b.T_world_body[i].linear()).cwiseAbs().maxCoeff(), rot_tol) << i;
  }
}

}  // namespace

// --- attitude convention -------------------------------------------------------------------------

TEST(AttitudeConvention, MatchesTheNedFrdTextbookFormAndTheAxes) {
  const Eigen::Matrix3d P = (Eigen::Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished();  // NED -> ENU
  const Eigen::Matrix3d D = Eigen::Vector3d(1, -1, -1).asDiagonal();                     // FLU -> FRD
  for (double r : {-170.0, -30.0, 0.0, 12.5, 179.0})
    for (double p : {-80.0, -5.0, 0.0, 33.0, 89.0})
      for (double h : {0.0, 0.001, 45.0, 181.0, 359.999}) {
        const Eigen::Vector3d rph(r * georeg::kRadPerDeg, p * georeg::kRadPerDeg, h * georeg::kRadPerDeg);
        const Eigen::Matrix3d R_ned_frd = (Eigen::AngleAxisd(rph.z(), Eigen::Vector3d::UnitZ()) *
                                           Eigen::AngleAxisd(rph.y(), Eigen::Vector3d::UnitY()) *
                                           Eigen::AngleAxisd(rph.x(), Eigen::Vector3d::UnitX()))
                                              .toRotationMatrix();
        const Eigen::Matrix3d R = gt::R_level_body_from_rph(rph);
        EXPECT_LT((R - P * R_ned_frd * D).cwiseAbs().maxCoeff(), 1e-15);
        // Body x (forward) in ENU.
        const Eigen::Vector3d x(std::cos(rph.y()) * std::sin(rph.z()), std::cos(rph.y()) * std::cos(rph.z()),
                                std::sin(rph.y()));
        EXPECT_LT((R.col(0) - x).norm(), 1e-15);
        // Round trip (heading in [0, 360)).
        const Eigen::Vector3d back = gt::rph_from_R_level_body(R);
        EXPECT_NEAR(back.x(), rph.x(), 1e-13);
        EXPECT_NEAR(back.y(), rph.y(), 1e-13);
        EXPECT_NEAR(std::remainder(back.z() - rph.z(), 2 * georeg::kPi), 0.0, 1e-13);
        EXPECT_GE(back.z(), 0.0);
        EXPECT_LT(back.z(), 2 * georeg::kPi);
      }
  // Plain words: heading 90 deg faces east; pitch +10 deg raises the nose; roll +10 deg lowers the
  // right side (raises the left, the body +y axis).
  EXPECT_LT((gt::R_level_body_from_rph({0, 0, 90 * georeg::kRadPerDeg}).col(0) - Eigen::Vector3d::UnitX()).norm(), 1e-15);
  EXPECT_GT(gt::R_level_body_from_rph({0, 10 * georeg::kRadPerDeg, 0}).col(0).z(), 0.17);
  EXPECT_GT(gt::R_level_body_from_rph({10 * georeg::kRadPerDeg, 0, 0}).col(1).z(), 0.17);
  // Gimbal lock: the yaw survives.
  const Eigen::Vector3d lock = gt::rph_from_R_level_body(gt::R_level_body_from_rph({0, 90 * georeg::kRadPerDeg, 30 * georeg::kRadPerDeg}));
  EXPECT_NEAR(lock.z(), 30 * georeg::kRadPerDeg, 1e-7);
}

TEST(AttitudeConvention, UtmHeadingIsTrueHeadingThroughTheGridConvergence) {
  // A point 1.2 deg east of zone 10's central meridian (-123 deg): gamma ~ +0.73 deg.
  const gt::Geodetic g = gt::Geodetic::from_degrees(37.72, -121.8, 30.0);
  const gt::Utm u = gt::geodetic_to_utm(g, 10);
  ASSERT_GT(u.convergence_rad, 0.5 * georeg::kRadPerDeg);
  gt::NavigationSolution s;
  s.world = utm10();
  gt::NavigationEpoch e;
  e.position_m = Eigen::Vector3d(u.easting_m, u.northing_m, u.height_m);
  e.rph_rad = Eigen::Vector3d(0, 0, 10 * georeg::kRadPerDeg);  // true heading 10 deg
  s.epochs.push_back(e);
  const gt::PoseTrajectory t = gt::to_pose_trajectory(s);
  const Eigen::Vector3d x = t.T_world_body[0].linear().col(0);
  const double bearing = std::atan2(x.x(), x.y());  // on the grid
  EXPECT_NEAR(bearing, gt::grid_bearing_from_azimuth_rad(10 * georeg::kRadPerDeg, u.convergence_rad), 1e-12);
  // The same pose in a local ENU at the point faces true azimuth 10 deg.
  gt::WorldFrame here;
  here.kind = gt::WorldFrame::Kind::LocalEnu;
  here.origin = g;
  const Eigen::Vector3d xe = gt::to_world_frame(t, here).T_world_body[0].linear().col(0);
  EXPECT_NEAR(std::atan2(xe.x(), xe.y()), 10 * georeg::kRadPerDeg, 1e-9);
  // And back to the navigation solution: 10 deg again.
  EXPECT_NEAR(gt::to_navigation_solution(t).epochs[0].rph_rad.z(), 10 * georeg::kRadPerDeg, 1e-12);
}

TEST(WorldFrames, ConversionsRoundTripAndStrings) {
  const gt::PoseTrajectory enu = random_trajectory(local_enu(), Eigen::Vector3d(100, -200, 3));
  gt::WorldFrame ecef;
  ecef.kind = gt::WorldFrame::Kind::Ecef;
  for (const gt::WorldFrame& w : {utm10(), ecef}) {
    const gt::PoseTrajectory back = gt::to_world_frame(gt::to_world_frame(enu, w), local_enu());
    for (std::size_t i = 0; i < enu.size(); ++i) {
      EXPECT_LT((back.T_world_body[i].translation() - enu.T_world_body[i].translation()).norm(), 1e-8);
      EXPECT_LT((back.T_world_body[i].linear() - enu.T_world_body[i].linear()).norm(), 1e-12);
    }
  }
  for (const gt::WorldFrame& w : {local_enu(), utm10(), ecef, gt::WorldFrame{}}) {
    const gt::WorldFrame p = gt::parse_world_frame(gt::world_frame_string(w));
    EXPECT_EQ(p.kind, w.kind);
    EXPECT_EQ(p.origin.lat_rad, w.origin.lat_rad);
    EXPECT_EQ(p.origin.lon_rad, w.origin.lon_rad);
    EXPECT_EQ(p.origin.height_m, w.origin.height_m);
    EXPECT_EQ(p.zone.number, w.zone.number);
  }
  EXPECT_EQ(gt::world_frame_string(utm10()), "EPSG:32610");
  EXPECT_THROW(gt::parse_world_frame("local_enu lat=1 lon=2"), std::invalid_argument);
  EXPECT_THROW(gt::parse_world_frame("EPSG:4326"), std::invalid_argument);
  EXPECT_THROW(gt::to_world_frame(gt::PoseTrajectory{}, utm10()), std::invalid_argument);  // unspecified
}

// A navigation solution into UTM (the CLI's --frame utm): position exact, velocity rotated into
// grid axes (a due-north velocity at +0.73 deg convergence gets a negative grid east component),
// true heading unchanged; and back.
TEST(WorldFrames, NavigationSolutionToUtmRotatesVelocitiesKeepsHeading) {
  const gt::Geodetic g = gt::Geodetic::from_degrees(37.72, -121.8, 30.0);  // 1.2 deg east of zone 10's meridian
  gt::WorldFrame here;
  here.kind = gt::WorldFrame::Kind::LocalEnu;
  here.origin = g;
  gt::NavigationSolution s;
  s.world = here;
  gt::NavigationEpoch e;
  e.rph_rad = Eigen::Vector3d(0.01, -0.02, 0.0);  // facing true north
  e.velocity_mps = Eigen::Vector3d(0.0, 10.0, 0.0);
  e.sigma_position_m = Eigen::Vector3d(0.1, 0.3, 0.5);
  e.sigma_velocity_mps = Eigen::Vector3d(0.01, 0.03, 0.05);
  e.sigma_rph_rad = Eigen::Vector3d(0.001, 0.002, 0.003);
  s.epochs.push_back(e);
  const gt::NavigationSolution u = gt::to_world_frame(s, utm10());
  const gt::Utm ref = gt::geodetic_to_utm(g, 10);
  const gt::NavigationEpoch& ue = u.epochs[0];
  EXPECT_NEAR(ue.position_m.x(), ref.easting_m, 1e-6);
  EXPECT_NEAR(ue.position_m.y(), ref.northing_m, 1e-6);
  EXPECT_NEAR(ue.position_m.z(), 30.0, 1e-6);
  EXPECT_NEAR(ue.velocity_mps.norm(), 10.0, 1e-9);
  EXPECT_NEAR(std::atan2(ue.velocity_mps.x(), ue.velocity_mps.y()), -ref.convergence_rad, 1e-9);  // grid bearing
  EXPECT_EQ(ue.rph_rad, e.rph_rad);
  EXPECT_EQ(ue.sigma_rph_rad, e.sigma_rph_rad);
  EXPECT_NEAR(ue.sigma_position_m.norm(), e.sigma_position_m.norm(), 1e-12);  // rotated, not scaled
  const gt::NavigationEpoch back = gt::to_world_frame(u, here).epochs[0];
  EXPECT_LT(back.position_m.norm(), 1e-6);
  EXPECT_LT((back.velocity_mps - e.velocity_mps).norm(), 1e-9);
  gt::WorldFrame ecef;
  ecef.kind = gt::WorldFrame::Kind::Ecef;
  EXPECT_THROW(gt::to_world_frame(s, ecef), std::invalid_argument);
}

// --- round trips ---------------------------------------------------------------------------------

TEST_F(TrajectoryIo, TumRoundTripAtUtmScale) {
  const gt::PoseTrajectory t = random_trajectory(utm10(), Eigen::Vector3d(551234.5678, 4175432.1234, 31.5));
  gt::write_trajectory(path("t.tum"), t);
  const gt::PoseTrajectory r = gt::read_trajectory(path("t.tum"));
  expect_same_poses(t, r, 2e-15);  // quaternion -> matrix: a few ulp
  EXPECT_EQ(r.world.kind, gt::WorldFrame::Kind::Utm);
  EXPECT_EQ(r.world.zone.number, 10);
  EXPECT_EQ(r.time_scale, gt::TimeScale::GpsWeekSeconds);
  EXPECT_TRUE(r.has_attitude);
  EXPECT_EQ(r.name, path("t.tum"));
  // Positions only survive as such.
  gt::PoseTrajectory p = t;
  p.has_attitude = false;
  for (auto& T : p.T_world_body) T.linear().setIdentity();
  gt::write_tum(path("p.txt"), p);
  EXPECT_FALSE(gt::read_trajectory(path("p.txt")).has_attitude);
  // A plain TUM file from another tool: no georeg comments, tabs, 6 digits.
  const gt::PoseTrajectory plain =
      gt::read_tum(write("plain.txt", "# timestamp tx ty tz qx qy qz qw\n1.0\t1 2 3 0 0 0 1\n1.1 1 2 3.5 0 0 0.707107 0.707107\n"));
  EXPECT_EQ(plain.world.kind, gt::WorldFrame::Kind::Unspecified);
  EXPECT_EQ(plain.size(), 2u);
  EXPECT_NEAR(plain.T_world_body[1].linear()(1, 0), 1.0, 1e-12);  // 90 deg about z
}

TEST_F(TrajectoryIo, KittiRoundTripWithTimesFileAndRate) {
  const gt::PoseTrajectory t = random_trajectory(gt::WorldFrame{}, Eigen::Vector3d(10, 20, 0));
  gt::write_trajectory(path("poses.kitti"), t);
  ASSERT_TRUE(fs::exists(path("poses.times")));
  gt::TrajectoryReadOptions o;
  const gt::PoseTrajectory r = gt::read_trajectory(path("poses.kitti"), o);
  expect_same_poses(t, r, 0.0);  // the matrix itself is written: exact
  o.kitti.rate_hz = 10.0;
  o.kitti.start_s = 5.0;
  o.format = gt::TrajectoryFormat::Kitti;
  const gt::PoseTrajectory rated = gt::read_trajectory(path("poses.kitti"), o);
  EXPECT_EQ(rated.t_s[3], 5.0 + 3 / 10.0);
  // A separately named times file.
  gt::KittiTimes kt;
  kt.times_path = path("times.txt");
  gt::write_kitti(path("other.kitti"), t, kt);
  expect_same_poses(t, gt::read_kitti(path("other.kitti"), kt), 0.0);
}

TEST_F(TrajectoryIo, CsvRoundTripOfEveryField) {
  for (const gt::WorldFrame& w : {local_enu(), utm10(), gt::WorldFrame{}}) {
    const Eigen::Vector3d centre = w.kind == gt::WorldFrame::Kind::Utm ? Eigen::Vector3d(551234.5, 4175432.1, 30)
                                                                      : Eigen::Vector3d(12, -34, 5);
    gt::NavigationSolution s = gt::to_navigation_solution(random_trajectory(w, centre));
    s.time_scale = gt::TimeScale::DeviceBoot;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (auto& e : s.epochs) {
      e.velocity_mps = Eigen::Vector3d(u(rng) * 20, -u(rng), u(rng) * 0.1);
      e.sigma_position_m = Eigen::Vector3d(u(rng), u(rng), u(rng));
      e.sigma_velocity_mps = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.1;
      e.sigma_rph_rad = Eigen::Vector3d(u(rng), u(rng), u(rng)) * georeg::kRadPerDeg;
    }
    s.epochs[4].velocity_mps.setConstant(std::numeric_limits<double>::quiet_NaN());  // unknown: empty fields
    gt::write_navigation_csv(path("nav.csv"), s);
    const std::string text = slurp(path("nav.csv"));
    EXPECT_EQ(text.rfind("# world: " + gt::world_frame_string(w) + "\n# time: device_boot\nt_s,E_m,N_m,U_m,lat_deg", 0), 0u)
        << text.substr(0, 200);
    const gt::NavigationSolution r = gt::read_navigation_csv(path("nav.csv"));
    ASSERT_EQ(r.size(), s.size());
    EXPECT_EQ(r.world.kind, w.kind);
    EXPECT_EQ(r.time_scale, gt::TimeScale::DeviceBoot);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const gt::NavigationEpoch &a = s.epochs[i], &b = r.epochs[i];
      EXPECT_EQ(a.t_s, b.t_s);
      EXPECT_EQ(a.position_m, b.position_m);
      EXPECT_EQ(a.sigma_position_m, b.sigma_position_m);
      EXPECT_EQ(a.sigma_velocity_mps, b.sigma_velocity_mps);
      if (i == 4) {
        EXPECT_TRUE(b.velocity_mps.array().isNaN().all());
      } else {
        EXPECT_EQ(a.velocity_mps, b.velocity_mps);
      }
      // Degrees in the file: one rounding each way.
      EXPECT_LT((a.rph_rad - b.rph_rad).cwiseAbs().maxCoeff(), 1e-15 * 8);
      EXPECT_LT((a.sigma_rph_rad - b.sigma_rph_rad).cwiseAbs().maxCoeff(), 1e-18 * 8);
    }
    // Through PoseTrajectory: the rotation back to rounding.
    const gt::PoseTrajectory pt = gt::to_pose_trajectory(s);
    EXPECT_EQ(pt.sigma_position_m.size(), s.size());
    gt::write_trajectory(path("pose.csv"), pt);
    expect_same_poses(pt, gt::read_trajectory(path("pose.csv")), 1e-14);
  }
  // The lat/lon columns agree with geodesy.
  gt::NavigationSolution s;
  s.world = local_enu();
  gt::NavigationEpoch e;
  e.position_m = Eigen::Vector3d(0, 0, 0);
  s.epochs.push_back(e);
  gt::write_navigation_csv(path("one.csv"), s);
  const std::string one = slurp(path("one.csv"));
  const std::size_t row = one.find("\n0,0,0,0,");
  ASSERT_NE(row, std::string::npos) << one;
  std::istringstream fields(one.substr(row + 9));
  double lat = 0, lon = 0, h = 0;
  char comma = 0;
  fields >> lat >> comma >> lon >> comma >> h;
  // Through ECEF and back: GeographicLib's ~1e-10 m.
  EXPECT_NEAR(lat, 37.7210000089, 1e-12);
  EXPECT_NEAR(lon, -122.472299089, 1e-12);
  EXPECT_NEAR(h, 31.6392, 1e-8);
  EXPECT_NE(one.find(",,,,,,,,,,,,,,,\n"), std::string::npos) << one;  // no attitude, velocity, sigmas
  EXPECT_FALSE(gt::read_trajectory(path("one.csv")).has_attitude);
}

TEST_F(TrajectoryIo, EcefTrajectoryIsWrittenToCsvInALocalEnu) {
  gt::WorldFrame ecef;
  ecef.kind = gt::WorldFrame::Kind::Ecef;
  const gt::PoseTrajectory enu = random_trajectory(local_enu(), Eigen::Vector3d(0, 0, 0));
  const gt::PoseTrajectory e = gt::to_world_frame(enu, ecef);
  gt::write_trajectory(path("e.csv"), e);
  const gt::PoseTrajectory r = gt::read_trajectory(path("e.csv"));
  EXPECT_EQ(r.world.kind, gt::WorldFrame::Kind::LocalEnu);
  const gt::PoseTrajectory back = gt::to_world_frame(r, ecef);
  for (std::size_t i = 0; i < e.size(); ++i) {
    EXPECT_LT((back.T_world_body[i].translation() - e.T_world_body[i].translation()).norm(), 1e-8);
    EXPECT_LT((back.T_world_body[i].linear() - e.T_world_body[i].linear()).norm(), 1e-12);
  }
}

// --- formats and bad input -----------------------------------------------------------------------

TEST_F(TrajectoryIo, FormatDetectionAndOverride) {
  EXPECT_EQ(gt::trajectory_format_from_path("a/b.TUM"), gt::TrajectoryFormat::Tum);
  EXPECT_EQ(gt::trajectory_format_from_path("b.txt"), gt::TrajectoryFormat::Tum);
  EXPECT_EQ(gt::trajectory_format_from_path("b.kitti"), gt::TrajectoryFormat::Kitti);
  EXPECT_EQ(gt::trajectory_format_from_path("b.csv"), gt::TrajectoryFormat::GeoregCsv);
  EXPECT_THROW(gt::trajectory_format_from_path("b.xyz"), georeg::io::InputError);
  EXPECT_EQ(gt::parse_trajectory_format("comma2k19-gnss"), gt::TrajectoryFormat::Comma2k19Gnss);
  EXPECT_THROW(gt::parse_trajectory_format("evo"), std::invalid_argument);
  // Override: a TUM file named .dat.
  const std::string f = write("t.dat", "1 0 0 0 0 0 0 1\n");
  gt::TrajectoryReadOptions o;
  o.format = gt::TrajectoryFormat::Tum;
  EXPECT_EQ(gt::read_trajectory(f, o).size(), 1u);
  EXPECT_NE(input_error([&] { gt::read_trajectory(f); }).find("extension"), std::string::npos);
  EXPECT_THROW(gt::write_trajectory(path("x.csv"), gt::read_trajectory(f, o), gt::TrajectoryFormat::Comma2k19),
               std::invalid_argument);
}

TEST_F(TrajectoryIo, MalformedFilesNameFileLineAndExpectation) {
  struct Case {
    const char* name;
    const char* text;
    std::vector<std::string> phrases;
  };
  const std::vector<Case> cases = {
      {"short.tum", "# c\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n", {"line 3", "7 values", "expected 8"}},
      {"junk.tum", "1 0 0 0 0 0 0 1\n2 0 x 0 0 0 0 1\n", {"line 2", "'x'", "not a finite number"}},
      {"back.tum", "1 0 0 0 0 0 0 1\n\n1 0 0 0 0 0 0 1\n", {"line 3", "strictly increasing"}},
      {"quat.tum", "1 0 0 0 0 0 0 2\n", {"line 1", "unit quaternion"}},
      {"world.tum", "# world: local_enu lat=95 lon=0 h=0\n1 0 0 0 0 0 0 1\n", {"line 1", "lat"}},
      {"time.tum", "# time: tai\n1 0 0 0 0 0 0 1\n", {"line 1", "unknown time scale"}},
      {"empty_body.tum", "# only comments\n", {"no pose"}},
      {"nocol.csv", "# world: unspecified\nt_s,E_m,N_m\n1,2,3\n", {"line 2", "missing column 'U_m'"}},
      {"badnum.csv", "t_s,E_m,N_m,U_m,heading_deg\n1,0,0,0,10\n2,0,0,0,1O\n", {"line 3", "heading_deg", "'1O'"}},
      {"emptyreq.csv", "t_s,E_m,N_m,U_m\n1,0,,0\n", {"line 2", "N_m is empty"}},
      {"ecef.csv", "# world: ecef\nt_s,E_m,N_m,U_m\n1,0,0,0\n", {"world 'ecef'"}},
      {"short.kitti", "1 0 0 0 0 1 0 0 0 0 1\n", {"line 1", "11 values", "expected 12"}},
      {"skew.kitti", "2 0 0 0 0 1 0 0 0 0 1 0\n", {"line 1", "not a rotation"}},
  };
  for (const Case& c : cases) {
    const std::string f = write(c.name, c.text);
    const std::string msg = input_error([&] {
      gt::TrajectoryReadOptions o;
      o.kitti.rate_hz = 10;
      gt::read_trajectory(f, o);
    });
    EXPECT_EQ(msg.rfind(f, 0), 0u) << c.name << ": " << msg;  // starts with the file
    for (const std::string& p : c.phrases) EXPECT_NE(msg.find(p), std::string::npos) << c.name << ": " << msg;
  }
  // KITTI times: missing, wrong count, going back.
  const std::string k = write("k.kitti", "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 1 0 1 0 0 0 0 1 0\n");
  EXPECT_NE(input_error([&] { gt::read_kitti(k); }).find("k.times"), std::string::npos);
  write("k.times", "0.5\n");
  EXPECT_NE(input_error([&] { gt::read_kitti(k); }).find("1 times; expected one per pose"), std::string::npos);
  write("k.times", "0.5\n0.4\n");
  const std::string back = input_error([&] { gt::read_kitti(k); });
  EXPECT_NE(back.find("k.times: line 2"), std::string::npos) << back;
  // Missing file.
  EXPECT_NE(input_error([&] { gt::read_trajectory(path("none.tum")); }).find("none.tum"), std::string::npos);
}

TEST_F(TrajectoryIo, FailedWriteLeavesNothing) {
  const gt::PoseTrajectory t = random_trajectory(gt::WorldFrame{}, Eigen::Vector3d::Zero(), 3);
  EXPECT_THROW(gt::write_trajectory(path("no/such/dir/t.tum"), t), georeg::io::InputError);
  EXPECT_TRUE(dir_.entries() == 0);
}

// --- real data -----------------------------------------------------------------------------------

TEST(TrajectoryIoReal, Comma2k19ReferenceAndFixes) {
  const std::string dir = georeg::test::data_path("trajectory/comma2k19_example1/csv/");
  const gt::PoseTrajectory ref = gt::read_comma2k19_pose_csv(dir + "reference_pose.csv");
  ASSERT_EQ(ref.size(), 1200u);
  EXPECT_EQ(ref.world.kind, gt::WorldFrame::Kind::Ecef);
  EXPECT_EQ(ref.time_scale, gt::TimeScale::DeviceBoot);
  EXPECT_DOUBLE_EQ(ref.t_s.front(), 46408.547498);
  // The body (camera, in FLU) points along the direction of travel (README: cos 0.997-0.998),
  // northbound, nose within a few degrees of level, z up.
  const gt::NavigationSolution nav = gt::to_navigation_solution(ref);
  double min_cos = 1;
  for (std::size_t i = 0; i + 1 < ref.size(); ++i) {
    const Eigen::Vector3d v = ref.T_world_body[i + 1].translation() - ref.T_world_body[i].translation();
    min_cos = std::min(min_cos, v.normalized().dot(ref.T_world_body[i].linear().col(0)));
  }
  EXPECT_GT(min_cos, 0.99);
  for (const gt::NavigationEpoch& e : nav.epochs) {
    EXPECT_LT(std::abs(std::remainder(e.rph_rad.z(), 2 * georeg::kPi)), 25 * georeg::kRadPerDeg);
    EXPECT_LT(std::abs(e.rph_rad.y()), 8 * georeg::kRadPerDeg);  // README: pitch -6.2 .. -0.3 deg
    EXPECT_LT(std::abs(e.rph_rad.x()), 5 * georeg::kRadPerDeg);
  }
  const gt::PoseTrajectory fixes = gt::read_comma2k19_gnss_csv(dir + "gnss_ublox_fix.csv");
  ASSERT_EQ(fixes.size(), 579u);
  EXPECT_FALSE(fixes.has_attitude);
  const gt::Geodetic g0 = gt::ecef_to_geodetic(gt::Ecef{fixes.T_world_body[0].translation()});
  EXPECT_NEAR(g0.lat_deg(), 37.7209977, 1e-9);
  EXPECT_NEAR(g0.height_m, 33.37, 1e-6);
  // The reference survives a CSV round trip (written in the local ENU at its start).
  const georeg::test::ScratchDir scratch;
  const std::string out = scratch.file("comma2k19.csv");
  gt::write_trajectory(out, ref);
  const gt::PoseTrajectory back = gt::to_world_frame(gt::read_trajectory(out), ref.world);
  for (std::size_t i = 0; i < ref.size(); ++i) {
    EXPECT_LT((back.T_world_body[i].translation() - ref.T_world_body[i].translation()).norm(), 1e-8);
    EXPECT_LT((back.T_world_body[i].linear() - ref.T_world_body[i].linear()).norm(), 1e-12);
  }
}
