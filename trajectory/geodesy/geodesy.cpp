#include "trajectory/geodesy/geodesy.hpp"

#include "core/constants.hpp"

#include <GeographicLib/Constants.hpp>
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace georeg::trajectory {
namespace {

constexpr double kHalfPi = kPi / 2;
// 90 deg * kRadPerDeg may round a few ulp above kHalfPi: a pole given in degrees must stay valid.
constexpr double kMaxLatRad = kHalfPi * (1 + 8 * std::numeric_limits<double>::epsilon());

std::string number(double value) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", value);
  return buf;
}

[[noreturn]] void fail(const std::string& name, const std::string& value, const std::string& problem) {
  throw std::invalid_argument("geodesy: " + name + " = " + value + " " + problem);
}

void require_finite(const std::string& name, double value) {
  if (!std::isfinite(value)) fail(name, number(value), "is not a finite number");
}

/// `max_abs` is 90 for degrees and kMaxLatRad for radians, so one check serves both edges.
void require_latitude(const std::string& name, double value, double max_abs, const char* range) {
  require_finite(name, value);
  if (std::abs(value) > max_abs) fail(name, number(value), std::string("is outside ") + range);
}

const Geodetic& require_geodetic(const Geodetic& p, const std::string& name) {
  require_latitude(name + ".lat_rad", p.lat_rad, kMaxLatRad, "[-pi/2, pi/2] rad (|latitude| > 90 deg)");
  require_finite(name + ".lon_rad", p.lon_rad);
  require_finite(name + ".height_m", p.height_m);
  return p;
}

void require_zone_number(const std::string& name, int zone) {
  if (zone < GeographicLib::UTMUPS::MINZONE || zone > GeographicLib::UTMUPS::MAXZONE)
    fail(name, std::to_string(zone), "is outside [0, 60] (1..60 UTM, 0 UPS)");
}

// GeographicLib works in degrees (its exact degree-based trigonometry keeps e.g. cos(90 deg) = 0).
// A pole in radians can land an ulp beyond +-90 deg; clamp so GeographicLib sees the pole.
double lat_to_deg(double lat_rad) { return std::clamp(lat_rad / kRadPerDeg, -90.0, 90.0); }
double to_deg(double angle_rad) { return angle_rad / kRadPerDeg; }

/// Reduce an angle to (-pi, pi], the range of GeographicLib's azimuths.
double reduce_angle_rad(double angle_rad) {
  const double r = std::remainder(angle_rad, 2 * kPi);
  return r <= -kPi ? r + 2 * kPi : r;
}

}  // namespace

Geodetic Geodetic::from_degrees(double lat_deg, double lon_deg, double height_m) {
  require_latitude("lat_deg", lat_deg, 90.0, "[-90, 90] deg");
  require_finite("lon_deg", lon_deg);
  require_finite("height_m", height_m);
  return {lat_deg * kRadPerDeg, lon_deg * kRadPerDeg, height_m};
}

double Geodetic::lat_deg() const { return to_deg(lat_rad); }
double Geodetic::lon_deg() const { return to_deg(lon_rad); }

Ecef geodetic_to_ecef(const Geodetic& p) {
  require_geodetic(p, "p");
  Ecef out;
  GeographicLib::Geocentric::WGS84().Forward(lat_to_deg(p.lat_rad), to_deg(p.lon_rad), p.height_m, out.xyz_m.x(),
                                             out.xyz_m.y(), out.xyz_m.z());
  return out;
}

Geodetic ecef_to_geodetic(const Ecef& p) {
  for (int i = 0; i < 3; ++i) require_finite("p.xyz_m[" + std::to_string(i) + "]", p.xyz_m[i]);
  double lat_deg = 0, lon_deg = 0;
  Geodetic out;
  GeographicLib::Geocentric::WGS84().Reverse(p.xyz_m.x(), p.xyz_m.y(), p.xyz_m.z(), lat_deg, lon_deg, out.height_m);
  out.lat_rad = lat_deg * kRadPerDeg;
  out.lon_rad = lon_deg * kRadPerDeg;
  return out;
}

Eigen::Matrix3d R_enu_ecef(const Geodetic& origin) {
  require_geodetic(origin, "origin");
  // Rows: east, north, up (ellipsoid normal) in ECEF, e.g. Groves (2013) eq. 2.150 with the NED
  // rows reordered to ENU. GeographicLib's Geocentric::Forward returns the same matrix transposed.
  const double sl = std::sin(origin.lat_rad), cl = std::cos(origin.lat_rad);
  const double so = std::sin(origin.lon_rad), co = std::cos(origin.lon_rad);
  Eigen::Matrix3d R;
  R << -so, co, 0.0,
       -sl * co, -sl * so, cl,
       cl * co, cl * so, sl;
  return R;
}

EnuFrame::EnuFrame(const Geodetic& origin)
    : origin_(require_geodetic(origin, "origin")),
      origin_ecef_(geodetic_to_ecef(origin)),
      R_enu_ecef_(trajectory::R_enu_ecef(origin)) {}

Eigen::Isometry3d EnuFrame::T_ecef_enu() const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_enu_ecef_.transpose();
  T.translation() = origin_ecef_.xyz_m;
  return T;
}

Enu EnuFrame::from_ecef(const Ecef& p) const { return {R_enu_ecef_ * (p.xyz_m - origin_ecef_.xyz_m)}; }
Ecef EnuFrame::to_ecef(const Enu& p) const { return {origin_ecef_.xyz_m + R_enu_ecef_.transpose() * p.enu_m}; }
Enu EnuFrame::from_geodetic(const Geodetic& p) const { return from_ecef(geodetic_to_ecef(p)); }
Geodetic EnuFrame::to_geodetic(const Enu& p) const {
  for (int i = 0; i < 3; ++i) require_finite("p.enu_m[" + std::to_string(i) + "]", p.enu_m[i]);
  return ecef_to_geodetic(to_ecef(p));
}

Utm geodetic_to_utm(const Geodetic& p, int zone) {
  require_geodetic(p, "p");
  if (zone != kStandardZone) require_zone_number("zone", zone);
  Utm out;
  out.height_m = p.height_m;
  double gamma_deg = 0;
  try {
    GeographicLib::UTMUPS::Forward(lat_to_deg(p.lat_rad), to_deg(p.lon_rad), out.zone.number, out.zone.north,
                                   out.easting_m, out.northing_m, gamma_deg, out.scale, zone);
  } catch (const GeographicLib::GeographicErr& e) {
    // Raised when a forced zone puts the point outside the zone's allowed grid range.
    fail("p", "(" + number(p.lat_deg()) + " deg, " + number(p.lon_deg()) + " deg)",
         "cannot be projected into zone " + std::to_string(zone) + ": " + e.what());
  }
  out.convergence_rad = gamma_deg * kRadPerDeg;
  return out;
}

Geodetic utm_to_geodetic(const Utm& p) {
  require_zone_number("p.zone.number", p.zone.number);
  require_finite("p.easting_m", p.easting_m);
  require_finite("p.northing_m", p.northing_m);
  require_finite("p.height_m", p.height_m);
  double lat_deg = 0, lon_deg = 0;
  try {
    GeographicLib::UTMUPS::Reverse(p.zone.number, p.zone.north, p.easting_m, p.northing_m, lat_deg, lon_deg);
  } catch (const GeographicLib::GeographicErr& e) {
    fail("p", "(" + utm_epsg_string(p.zone) + ", " + number(p.easting_m) + " m, " + number(p.northing_m) + " m)",
         std::string("is outside the zone's grid range: ") + e.what());
  }
  return {lat_deg * kRadPerDeg, lon_deg * kRadPerDeg, p.height_m};
}

int utm_epsg(const UtmZone& zone) {
  require_zone_number("zone.number", zone.number);
  return GeographicLib::UTMUPS::EncodeEPSG(zone.number, zone.north);
}

std::string utm_epsg_string(const UtmZone& zone) { return "EPSG:" + std::to_string(utm_epsg(zone)); }

UtmZone utm_zone_from_epsg(int epsg) {
  UtmZone out;
  GeographicLib::UTMUPS::DecodeEPSG(epsg, out.number, out.north);
  if (out.number == GeographicLib::UTMUPS::INVALID)
    fail("epsg", std::to_string(epsg),
         "is not a WGS 84 / UTM or UPS code (expected 32601..32660, 32701..32760, 32661 or 32761)");
  return out;
}

UtmZone utm_zone_from_epsg(std::string_view text) {
  std::string_view digits = text;
  constexpr std::string_view kPrefix = "EPSG:";
  if (digits.size() >= kPrefix.size() &&
      std::equal(kPrefix.begin(), kPrefix.end(), digits.begin(),
                 [](char a, char b) { return a == std::toupper(static_cast<unsigned char>(b)); }))
    digits.remove_prefix(kPrefix.size());
  int code = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), code);
  if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size())
    fail("epsg", "\"" + std::string(text) + "\"", "is not of the form EPSG:<code>");
  return utm_zone_from_epsg(code);
}

double grid_bearing_from_azimuth_rad(double azimuth_rad, double convergence_rad) {
  require_finite("azimuth_rad", azimuth_rad);
  require_finite("convergence_rad", convergence_rad);
  return reduce_angle_rad(azimuth_rad - convergence_rad);
}

double azimuth_from_grid_bearing_rad(double bearing_rad, double convergence_rad) {
  require_finite("bearing_rad", bearing_rad);
  require_finite("convergence_rad", convergence_rad);
  return reduce_angle_rad(bearing_rad + convergence_rad);
}

GeodesicInverse geodesic_inverse(const Geodetic& p1, const Geodetic& p2) {
  require_geodetic(p1, "p1");
  require_geodetic(p2, "p2");
  double azi1_deg = 0, azi2_deg = 0;
  GeodesicInverse out;
  GeographicLib::Geodesic::WGS84().Inverse(lat_to_deg(p1.lat_rad), to_deg(p1.lon_rad), lat_to_deg(p2.lat_rad),
                                           to_deg(p2.lon_rad), out.distance_m, azi1_deg, azi2_deg);
  out.azimuth1_rad = azi1_deg * kRadPerDeg;
  out.azimuth2_rad = azi2_deg * kRadPerDeg;
  return out;
}

GeodesicDirect geodesic_direct(const Geodetic& start, double azimuth1_rad, double distance_m) {
  require_geodetic(start, "start");
  require_finite("azimuth1_rad", azimuth1_rad);
  require_finite("distance_m", distance_m);
  double lat2_deg = 0, lon2_deg = 0, azi2_deg = 0;
  GeographicLib::Geodesic::WGS84().Direct(lat_to_deg(start.lat_rad), to_deg(start.lon_rad), to_deg(azimuth1_rad),
                                          distance_m, lat2_deg, lon2_deg, azi2_deg);
  GeodesicDirect out;
  out.end = {lat2_deg * kRadPerDeg, lon2_deg * kRadPerDeg, start.height_m};
  out.azimuth2_rad = azi2_deg * kRadPerDeg;
  return out;
}

}  // namespace georeg::trajectory
