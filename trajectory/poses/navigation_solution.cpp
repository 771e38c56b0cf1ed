#include "trajectory/poses/navigation_solution.hpp"

#include "core/constants.hpp"
#include "io/text_parse.hpp"

#include <cmath>
#include <stdexcept>

namespace georeg::trajectory {

namespace {
/// A world point (easting, northing, height [m]) of a UTM world frame as a UTM coordinate.
Utm utm_point(const UtmZone& zone, const Eigen::Vector3d& p) {
  Utm u;
  u.zone = zone;
  u.easting_m = p.x();
  u.northing_m = p.y();
  u.height_m = p.z();
  return u;
}

Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d Rx(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }

/// Angle reduced to [0, 2 pi).
double wrap_two_pi(double a) {
  double r = std::fmod(a, 2 * kPi);
  if (r < 0) r += 2 * kPi;
  return r >= 2 * kPi ? 0.0 : r;  // fmod of a tiny negative value can round up to 2 pi
}

/// Where a world position is on the ellipsoid, with the rotation R_ecef_world (world axes in
/// ECEF) at that point. UTM axes are grid axes, so they depend on the point.
struct EcefPose {
  Ecef p;
  Eigen::Matrix3d R_ecef_world;
};

EcefPose world_to_ecef(const WorldFrame& w, const Eigen::Vector3d& p) {
  switch (w.kind) {
    case WorldFrame::Kind::Ecef:
      return {Ecef{p}, Eigen::Matrix3d::Identity()};
    case WorldFrame::Kind::LocalEnu: {
      const EnuFrame frame(w.origin);
      return {frame.to_ecef(Enu{p}), frame.R_enu_ecef().transpose()};
    }
    case WorldFrame::Kind::Utm: {
      const Geodetic g = utm_to_geodetic(utm_point(w.zone, p));
      const double gamma = geodetic_to_utm(g, w.zone.number).convergence_rad;
      // Grid north lies gamma clockwise of true north: R_enu_grid = Rz(-gamma).
      return {geodetic_to_ecef(g), R_enu_ecef(g).transpose() * Rz(-gamma)};
    }
    case WorldFrame::Kind::Unspecified:
      break;
  }
  throw std::invalid_argument("world frame 'unspecified' cannot be converted to or from a geodetic frame");
}

/// World position of an ECEF point in `w`, with R_world_ecef there.
std::pair<Eigen::Vector3d, Eigen::Matrix3d> ecef_to_world(const WorldFrame& w, const Ecef& p) {
  switch (w.kind) {
    case WorldFrame::Kind::Ecef:
      return {p.xyz_m, Eigen::Matrix3d::Identity()};
    case WorldFrame::Kind::LocalEnu: {
      const EnuFrame frame(w.origin);
      return {frame.from_ecef(p).enu_m, frame.R_enu_ecef()};
    }
    case WorldFrame::Kind::Utm: {
      const Geodetic g = ecef_to_geodetic(p);
      const Utm u = geodetic_to_utm(g, w.zone.number);
      double northing = u.northing_m;
      if (w.zone.number != 0 && u.zone.north != w.zone.north) northing += w.zone.north ? -1e7 : 1e7;
      return {Eigen::Vector3d(u.easting_m, northing, u.height_m), Rz(u.convergence_rad) * R_enu_ecef(g)};
    }
    case WorldFrame::Kind::Unspecified:
      break;
  }
  throw std::invalid_argument("world frame 'unspecified' cannot be converted to or from a geodetic frame");
}

bool same_frame(const WorldFrame& a, const WorldFrame& b) {
  if (a.kind != b.kind) return false;
  switch (a.kind) {
    case WorldFrame::Kind::LocalEnu:
      return a.origin.lat_rad == b.origin.lat_rad && a.origin.lon_rad == b.origin.lon_rad &&
             a.origin.height_m == b.origin.height_m;
    case WorldFrame::Kind::Utm:
      return a.zone.number == b.zone.number && a.zone.north == b.zone.north;
    default:
      return true;
  }
}

bool all_finite(const Eigen::Vector3d& v) { return v.allFinite(); }

std::string number(double v) {
  std::string s;
  io::append_number(s, v);
  return s;
}

}  // namespace

Eigen::Matrix3d R_level_body_from_rph(const Eigen::Vector3d& rph) {
  return Rz(kPi / 2 - rph.z()) * Ry(-rph.y()) * Rx(rph.x());
}

Eigen::Vector3d rph_from_R_level_body(const Eigen::Matrix3d& R) {
  // R = Rz(psi) Ry(theta) Rx(phi) with psi = pi/2 - heading, theta = -pitch, phi = roll:
  // R(2,0) = -sin(theta), R(2,1) = cos(theta) sin(phi), R(2,2) = cos(theta) cos(phi),
  // R(1,0) = sin(psi) cos(theta), R(0,0) = cos(psi) cos(theta). atan2 forms keep full accuracy
  // near pitch 0 (asin would lose digits only near +-90 deg; atan2 of the hypot is exact there too).
  const double pitch = std::atan2(R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  double roll = 0.0, psi = 0.0;
  if (std::hypot(R(2, 1), R(2, 2)) > 1e-12) {
    roll = std::atan2(R(2, 1), R(2, 2));
    psi = std::atan2(R(1, 0), R(0, 0));
  } else {  // gimbal lock: roll 0, the remaining rotation is yaw (from the body y axis)
    psi = std::atan2(-R(0, 1), R(1, 1));
  }
  return {roll, pitch, wrap_two_pi(kPi / 2 - psi)};
}

Eigen::Matrix3d R_world_level(const WorldFrame& world, const Eigen::Vector3d& p_world) {
  switch (world.kind) {
    case WorldFrame::Kind::Unspecified:
      return Eigen::Matrix3d::Identity();
    case WorldFrame::Kind::Utm: {
      return Rz(geodetic_to_utm(utm_to_geodetic(utm_point(world.zone, p_world)), world.zone.number).convergence_rad);
    }
    case WorldFrame::Kind::LocalEnu: {
      const EnuFrame frame(world.origin);
      const Geodetic g = frame.to_geodetic(Enu{p_world});
      return frame.R_enu_ecef() * R_enu_ecef(g).transpose();
    }
    case WorldFrame::Kind::Ecef:
      return R_enu_ecef(ecef_to_geodetic(Ecef{p_world})).transpose();
  }
  return Eigen::Matrix3d::Identity();
}

namespace {

/// Throws unless a conversion between the two frames has a geodetic meaning.
void check_convertible(const std::string& name, const WorldFrame& source, const WorldFrame& target) {
  using K = WorldFrame::Kind;
  if ((source.kind == K::Unspecified || target.kind == K::Unspecified) && source.kind != target.kind)
    throw std::invalid_argument("trajectory '" + name + "': cannot convert from world frame '" +
                                world_frame_string(source) + "' to '" + world_frame_string(target) +
                                "': an unspecified frame has no geodetic meaning");
}

/// A point of `source` in `target`, and the rotation of the axes there.
struct FrameChange {
  Eigen::Vector3d p;
  Eigen::Matrix3d R_target_source;
};
FrameChange change_frame(const WorldFrame& source, const WorldFrame& target, const Eigen::Vector3d& p_source) {
  const EcefPose e = world_to_ecef(source, p_source);
  const auto [p, R_target_ecef] = ecef_to_world(target, e.p);
  return {p, R_target_ecef * e.R_ecef_world};
}

/// 1-sigma per axis through a rotation, as diagonal variances (correlations are not kept).
Eigen::Vector3d rotated_sigmas(const Eigen::Matrix3d& R, const Eigen::Vector3d& sigma) {
  const Eigen::Matrix3d cov = sigma.cwiseAbs2().asDiagonal();
  return (R * cov * R.transpose()).diagonal().cwiseSqrt();
}

}  // namespace

PoseTrajectory to_world_frame(const PoseTrajectory& traj, const WorldFrame& target) {
  check_convertible(traj.name, traj.world, target);
  if (same_frame(traj.world, target)) return traj;  // exact: no round trip through ECEF
  PoseTrajectory out = traj;
  out.world = target;
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const Eigen::Isometry3d& T = traj.T_world_body[i];
    const FrameChange c = change_frame(traj.world, target, T.translation());
    Eigen::Isometry3d T_new = Eigen::Isometry3d::Identity();
    T_new.translation() = c.p;
    T_new.linear() = traj.has_attitude ? Eigen::Matrix3d(c.R_target_source * T.linear()) : Eigen::Matrix3d::Identity();
    out.T_world_body[i] = T_new;
    if (i < traj.sigma_position_m.size()) out.sigma_position_m[i] = rotated_sigmas(c.R_target_source, traj.sigma_position_m[i]);
  }
  return out;
}

NavigationSolution to_world_frame(const NavigationSolution& solution, const WorldFrame& target) {
  if (target.kind == WorldFrame::Kind::Ecef)
    throw std::invalid_argument("trajectory '" + solution.name + "': a navigation solution is E/N/U, never ECEF");
  check_convertible(solution.name, solution.world, target);
  if (same_frame(solution.world, target)) return solution;
  NavigationSolution out = solution;
  out.world = target;
  for (NavigationEpoch& e : out.epochs) {
    const FrameChange c = change_frame(solution.world, target, e.position_m);
    e.position_m = c.p;
    e.velocity_mps = c.R_target_source * e.velocity_mps;  // NaN stays NaN
    e.sigma_position_m = rotated_sigmas(c.R_target_source, e.sigma_position_m);
    e.sigma_velocity_mps = rotated_sigmas(c.R_target_source, e.sigma_velocity_mps);
    // roll, pitch, heading and their sigmas are level-frame quantities (true heading): unchanged.
  }
  return out;
}

std::string world_frame_string(const WorldFrame& w) {
  switch (w.kind) {
    case WorldFrame::Kind::Unspecified: return "unspecified";
    case WorldFrame::Kind::Ecef: return "ecef";
    case WorldFrame::Kind::Utm: return utm_epsg_string(w.zone);
    case WorldFrame::Kind::LocalEnu:
      return "local_enu lat=" + number(w.origin.lat_deg()) + " lon=" + number(w.origin.lon_deg()) +
             " h=" + number(w.origin.height_m);
  }
  return "unspecified";
}

WorldFrame parse_world_frame(const std::string& text) {
  std::vector<std::string_view> tok;
  io::split_tokens(text, tok);
  const char* expected =
      "expected 'local_enu lat=<deg> lon=<deg> h=<m>', 'EPSG:<utm code>', 'ecef' or 'unspecified'";
  if (tok.empty()) throw std::invalid_argument("world frame is empty; " + std::string(expected));
  WorldFrame w;
  if (tok.size() == 1 && io::iequals(tok[0], "unspecified")) return w;
  if (tok.size() == 1 && io::iequals(tok[0], "ecef")) {
    w.kind = WorldFrame::Kind::Ecef;
    return w;
  }
  if (tok.size() == 1) {  // EPSG code
    try {
      w.zone = utm_zone_from_epsg(tok[0]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("world frame " + io::quoted(text) + ": " + e.what() + "; " + expected);
    }
    w.kind = WorldFrame::Kind::Utm;
    return w;
  }
  if (io::iequals(tok[0], "local_enu") && tok.size() == 4) {
    double v[3];
    const char* keys[3] = {"lat=", "lon=", "h="};
    for (int k = 0; k < 3; ++k) {
      const std::string_view t = tok[1 + k];
      const std::size_t n = std::char_traits<char>::length(keys[k]);
      if (t.substr(0, n) != keys[k] || !io::parse_double(t.substr(n), v[k]) || !std::isfinite(v[k]))
        throw std::invalid_argument("world frame " + io::quoted(text) + ": bad " + io::quoted(t) + "; " + expected);
    }
    w.kind = WorldFrame::Kind::LocalEnu;
    try {
      w.origin = Geodetic::from_degrees(v[0], v[1], v[2]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("world frame " + io::quoted(text) + ": " + e.what());
    }
    return w;
  }
  throw std::invalid_argument("world frame " + io::quoted(text) + " not understood; " + expected);
}

PoseTrajectory to_pose_trajectory(const NavigationSolution& s) {
  PoseTrajectory out;
  out.name = s.name;
  out.time_scale = s.time_scale;
  out.world = s.world;
  out.has_attitude = !s.epochs.empty();
  bool sigma_p = !s.epochs.empty(), sigma_a = !s.epochs.empty();
  for (const NavigationEpoch& e : s.epochs) {
    out.has_attitude = out.has_attitude && all_finite(e.rph_rad);
    sigma_p = sigma_p && all_finite(e.sigma_position_m);
    sigma_a = sigma_a && all_finite(e.sigma_rph_rad);
  }
  out.t_s.reserve(s.size());
  out.T_world_body.reserve(s.size());
  for (const NavigationEpoch& e : s.epochs) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = e.position_m;
    if (out.has_attitude) T.linear() = R_world_level(s.world, e.position_m) * R_level_body_from_rph(e.rph_rad);
    out.t_s.push_back(e.t_s);
    out.T_world_body.push_back(T);
    if (sigma_p) out.sigma_position_m.push_back(e.sigma_position_m);
    if (sigma_a) out.sigma_attitude_rad.push_back(e.sigma_rph_rad);
  }
  return out;
}

NavigationSolution to_navigation_solution(const PoseTrajectory& traj_in) {
  PoseTrajectory enu;
  const PoseTrajectory* traj = &traj_in;
  if (traj_in.world.kind == WorldFrame::Kind::Ecef && !traj_in.empty()) {
    WorldFrame w;
    w.kind = WorldFrame::Kind::LocalEnu;
    w.origin = ecef_to_geodetic(Ecef{traj_in.T_world_body.front().translation()});
    enu = to_world_frame(traj_in, w);
    traj = &enu;
  }
  NavigationSolution s;
  s.name = traj->name;
  s.time_scale = traj->time_scale;
  s.world = traj->world;
  s.epochs.resize(traj->size());
  for (std::size_t i = 0; i < traj->size(); ++i) {
    NavigationEpoch& e = s.epochs[i];
    const Eigen::Isometry3d& T = traj->T_world_body[i];
    e.t_s = traj->t_s[i];
    e.position_m = T.translation();
    if (traj->has_attitude)
      e.rph_rad = rph_from_R_level_body(R_world_level(traj->world, e.position_m).transpose() * T.linear());
    if (i < traj->sigma_position_m.size()) e.sigma_position_m = traj->sigma_position_m[i];
    if (i < traj->sigma_attitude_rad.size()) e.sigma_rph_rad = traj->sigma_attitude_rad[i];
  }
  return s;
}

}  // namespace georeg::trajectory
