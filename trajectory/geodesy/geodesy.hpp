#pragma once
// WGS 84 geodesy for georeferencing: geodetic <-> ECEF <-> local ENU (stated origin) <-> UTM/UPS
// (with grid convergence and point scale), the EPSG codes of the WGS 84 / UTM and UPS zones, true
// azimuth vs grid bearing, and the geodesic direct/inverse problems. All of it is a thin, unit-safe
// layer over GeographicLib (Karney), which does the mathematics:
//  - ECEF:      GeographicLib::Geocentric (closed-form reverse: Vermeille 2002, J. Geodesy 76:451,
//               made robust for all inputs in Karney 2011, arXiv:1102.1215 appendix B),
//  - UTM/UPS:   GeographicLib::UTMUPS (transverse Mercator to 6th order in n, Karney 2011,
//               "Transverse Mercator with an accuracy of a few nanometers", J. Geodesy 85:475;
//               polar stereographic for UPS), accurate to about 5 nm,
//  - geodesics: GeographicLib::Geodesic (Karney 2013, "Algorithms for geodesics", J. Geodesy 87:43),
//               accurate to about 15 nm for any pair of points, antipodal ones included.
//
// Units: angles are radians inside (degrees only through Geodetic::from_degrees / lat_deg() /
// lon_deg()), lengths metres. Heights are ellipsoidal (height above the WGS 84 ellipsoid, "h" of a
// GNSS receiver); no geoid model is applied anywhere here, so an orthometric (MSL) height must be
// turned into h by the caller (h = H + N) before it enters these functions.
//
// Errors: a latitude outside [-90 deg, 90 deg], a NaN or infinite input, a zone outside [0, 60], a
// grid coordinate outside GeographicLib's allowed UTM/UPS range or an EPSG code that is no WGS 84
// UTM/UPS zone raise std::invalid_argument naming the parameter and its value.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <string_view>

namespace georeg::trajectory {

/// Geodetic position on WGS 84.
struct Geodetic {
  double lat_rad = 0.0;   ///< geodetic latitude [rad], in [-pi/2, pi/2]
  double lon_rad = 0.0;   ///< longitude [rad], east positive; any value (reduced where needed)
  double height_m = 0.0;  ///< ellipsoidal height above WGS 84 [m] (not MSL: no geoid here)

  /// From degrees, the unit of files and users. Throws std::invalid_argument for |lat| > 90 deg
  /// or a non-finite value, naming lat_deg / lon_deg / height_m.
  static Geodetic from_degrees(double lat_deg, double lon_deg, double height_m = 0.0);
  double lat_deg() const;
  double lon_deg() const;
};

/// Earth-centred, earth-fixed WGS 84 Cartesian position: X towards (0 deg, 0 deg), Y towards
/// (0 deg, 90 deg E), Z towards the north pole [m].
struct Ecef {
  Eigen::Vector3d xyz_m = Eigen::Vector3d::Zero();
};

/// Position in a local east-north-up tangent frame; meaningful only together with the EnuFrame
/// (its geodetic origin) it was computed in.
struct Enu {
  Eigen::Vector3d enu_m = Eigen::Vector3d::Zero();  ///< east, north, up [m]
};

Ecef geodetic_to_ecef(const Geodetic& p);
/// Error below 7 nm within 5000 km of the ellipsoid (GeographicLib's bound; one ulp of an ECEF
/// coordinate is already 0.9 nm). At a pole the longitude is undefined and returned as 0.
Geodetic ecef_to_geodetic(const Ecef& p);

/// Rotation taking ECEF vector components to ENU components at `origin` (v_enu = R * v_ecef);
/// its rows are the east, north and up unit vectors in ECEF. Only lat/lon of `origin` matter:
/// "up" is the ellipsoid normal. R_ecef_enu is its transpose.
Eigen::Matrix3d R_enu_ecef(const Geodetic& origin);

/// A local ENU tangent frame with its stated geodetic origin (the `world` frame of docs/design.md when
/// no UTM zone is used). Cartesian, not a map projection: the tangent plane leaves the ellipsoid
/// (up = 7.8 cm at 1 km, 7.8 m at 10 km from the origin), so heights far out are not "h".
class EnuFrame {
 public:
  explicit EnuFrame(const Geodetic& origin);

  const Geodetic& origin() const { return origin_; }
  const Ecef& origin_ecef() const { return origin_ecef_; }
  const Eigen::Matrix3d& R_enu_ecef() const { return R_enu_ecef_; }
  /// Pose of the ENU frame in ECEF: p_ecef = T_ecef_enu * p_enu.
  Eigen::Isometry3d T_ecef_enu() const;

  Enu from_ecef(const Ecef& p) const;
  Ecef to_ecef(const Enu& p) const;
  Enu from_geodetic(const Geodetic& p) const;
  Geodetic to_geodetic(const Enu& p) const;

 private:
  Geodetic origin_;
  Ecef origin_ecef_;
  Eigen::Matrix3d R_enu_ecef_;
};

/// A WGS 84 UTM zone or a UPS cap.
struct UtmZone {
  int number = 0;     ///< UTM zone 1..60, or 0 for UPS (polar stereographic)
  bool north = true;  ///< hemisphere: true = north (EPSG 326zz / 32661), false = south (327zz / 32761)
};

/// Zone argument of geodetic_to_utm: pick the standard zone (UTM for -80 deg <= lat < 84 deg with
/// the Norway/Svalbard exceptions, else UPS). A value in [0, 60] forces that zone instead.
inline constexpr int kStandardZone = -1;

/// UTM/UPS grid position. Eastings carry the false easting (500 km UTM, 2000 km UPS); southern
/// UTM northings carry the false northing of 10000 km.
struct Utm {
  UtmZone zone;
  double easting_m = 0.0;
  double northing_m = 0.0;
  double height_m = 0.0;  ///< ellipsoidal height [m], carried through unchanged
  /// Grid (meridian) convergence gamma [rad]: the angle from true north clockwise to grid north,
  /// positive east of the central meridian in the north (GeographicLib's sign). Hence
  /// grid bearing = azimuth - gamma (see grid_bearing_from_azimuth_rad).
  double convergence_rad = 0.0;
  /// Point scale k [-]: grid distance / ellipsoid distance (0.9996 on a UTM central meridian,
  /// 0.994 at a UPS pole).
  double scale = 1.0;
};

/// Geodetic -> UTM/UPS in the standard zone, or in the forced `zone` (0..60; a forced UTM zone
/// may be used outside its 6 deg strip, a neighbour zone's overlap). The hemisphere follows the
/// latitude sign. Throws std::invalid_argument for a bad zone or a point out of the zone's range.
Utm geodetic_to_utm(const Geodetic& p, int zone = kStandardZone);
/// UTM/UPS -> geodetic from zone, easting, northing and height (convergence_rad and scale of the
/// input are outputs of the forward conversion and ignored here).
Geodetic utm_to_geodetic(const Utm& p);

/// EPSG code of the WGS 84 / UTM zone (326zz north, 327zz south) or UPS (32661 north, 32761 south).
int utm_epsg(const UtmZone& zone);
/// "EPSG:32632" for zone 32 north.
std::string utm_epsg_string(const UtmZone& zone);
/// Inverse of utm_epsg; any other code (e.g. 4326) throws std::invalid_argument naming it.
UtmZone utm_zone_from_epsg(int epsg);
/// Parses "EPSG:32632" (prefix case-insensitive, or the bare number); anything else throws.
UtmZone utm_zone_from_epsg(std::string_view text);

/// Grid bearing [rad] of a direction whose true azimuth (clockwise from north) is `azimuth_rad`,
/// at a point of convergence `convergence_rad` (Utm::convergence_rad): bearing = azimuth - gamma,
/// reduced to (-pi, pi]. The projection is conformal, so this is exact at the point (a finite
/// line also bends on the grid: the "arc-to-chord" correction, not applied here).
double grid_bearing_from_azimuth_rad(double azimuth_rad, double convergence_rad);
/// Inverse: azimuth = bearing + gamma, reduced to (-pi, pi].
double azimuth_from_grid_bearing_rad(double bearing_rad, double convergence_rad);

/// Geodesic between two points on the ellipsoid (heights ignored).
struct GeodesicInverse {
  double distance_m = 0.0;    ///< s12, geodesic length [m]
  double azimuth1_rad = 0.0;  ///< azi1, forward azimuth at point 1, clockwise from north, (-pi, pi]
  double azimuth2_rad = 0.0;  ///< azi2, forward azimuth at point 2 (not the back azimuth)
};
GeodesicInverse geodesic_inverse(const Geodetic& p1, const Geodetic& p2);

/// End of the geodesic leaving `start` with azimuth `azimuth1_rad` for `distance_m` (may be < 0).
struct GeodesicDirect {
  Geodetic end;               ///< lat/lon of point 2; height copied from start
  double azimuth2_rad = 0.0;  ///< forward azimuth at point 2
};
GeodesicDirect geodesic_direct(const Geodetic& start, double azimuth1_rad, double distance_m);

}  // namespace georeg::trajectory
