// trajectory/geodesy/geodesy against Karney's exact reference points (GeographicLib test data, see
// $GEOREG_DATA/geodesy/README.md) and against closed-form or numeric checks: ECEF round trips,
// ENU axes, UTM at survey scale, south hemisphere, UPS, EPSG codes, azimuth vs grid bearing, and
// the bad-input errors. Each check prints the largest error it met.

#include "trajectory/geodesy/geodesy.hpp"

#include "core/constants.hpp"
#include "support/data.hpp"

#include <GeographicLib/TransverseMercator.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace gt = georeg::trajectory;

namespace {

constexpr double kWgs84A_m = 6378137.0;
constexpr double kWgs84F = 1 / 298.257223563;
constexpr double kUtmFalseEasting_m = 500000.0;
constexpr double kUtmFalseNorthingSouth_m = 10000000.0;

/// Whitespace-separated numeric table; `columns` per row. strtod, because the files write ".0033".
std::vector<std::vector<double>> read_table(const std::string& path, std::size_t columns) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path << " (set GEOREG_DATA)";
  std::vector<std::vector<double>> rows;
  std::string line, field;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::vector<double> row;
    while (fields >> field) row.push_back(std::strtod(field.c_str(), nullptr));
    if (row.empty()) continue;
    EXPECT_EQ(row.size(), columns) << path << " line " << rows.size() + 1;
    rows.push_back(row);
  }
  return rows;
}

/// Difference of two angles in degrees, reduced to [-180, 180] (azimuths and longitudes wrap).
double angle_diff_deg(double a_deg, double b_deg) { return std::remainder(a_deg - b_deg, 360.0); }
double angle_diff_rad(double a_rad, double b_rad) { return std::remainder(a_rad - b_rad, 2 * georeg::kPi); }

/// Largest |error| of one named check, printed at the end of the test that owns it.
struct MaxError {
  const char* name;
  const char* unit;
  double max = 0.0;
  void add(double error) { max = std::max(max, std::abs(error)); }
  ~MaxError() { std::printf("  max |error| %-34s %.3e %s\n", name, max, unit); }
};

void expect_invalid_argument(const std::function<void()>& call, std::initializer_list<const char*> must_contain) {
  try {
    call();
    ADD_FAILURE() << "no std::invalid_argument thrown";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    for (const char* part : must_contain)
      EXPECT_NE(what.find(part), std::string::npos) << "'" << what << "' does not mention '" << part << "'";
  }
}

}  // namespace

// --- Transverse Mercator / UTM: TMcoords-sample100.dat -------------------------------------------
// Columns: lat [deg], lon - lon0 [deg], x [m], y [m] (k0 = 0.9996, no false origin), gamma [deg], k.

TEST(Geodesy, RawTransverseMercatorReproducesKarneyPoints) {
  const auto rows = read_table(georeg::test::data_path("geodesy/TMcoords-sample100.dat"), 6);
  ASSERT_EQ(rows.size(), 100u);
  const auto& tm = GeographicLib::TransverseMercator::UTM();
  MaxError ex{"raw TM easting", "m"}, ey{"raw TM northing", "m"}, eg{"raw TM convergence", "deg"},
      ek{"raw TM scale", "-"}, elat{"raw TM inverse lat", "deg"}, elon{"raw TM inverse lon", "deg"};
  for (const auto& r : rows) {
    double x, y, gamma, k, lat, lon;
    tm.Forward(0.0, r[0], r[1], x, y, gamma, k);
    ex.add(x - r[2]), ey.add(y - r[3]), eg.add(gamma - r[4]), ek.add(k - r[5]);
    tm.Reverse(0.0, r[2], r[3], lat, lon, gamma, k);
    elat.add(lat - r[0]), elon.add(lon - r[1]), eg.add(gamma - r[4]), ek.add(k - r[5]);
  }
  EXPECT_LT(ex.max, 1e-4);
  EXPECT_LT(ey.max, 1e-4);
  EXPECT_LT(eg.max, 1e-9);
  EXPECT_LT(ek.max, 1e-12);
  EXPECT_LT(elat.max, 1e-9);
  EXPECT_LT(elon.max, 1e-9);
}

// The same points through our UTM API in zone 31 (central meridian 3 deg E), mirrored into all
// four quadrants of the zone: west of the meridian the easting and the convergence change sign;
// south of the equator the northing is 10000 km - y and the convergence changes sign again.
TEST(Geodesy, UtmReproducesKarneyPointsInAllQuadrants) {
  const auto rows = read_table(georeg::test::data_path("geodesy/TMcoords-sample100.dat"), 6);
  ASSERT_EQ(rows.size(), 100u);
  constexpr int kZone = 31;
  constexpr double kLon0_deg = 3.0;
  MaxError ee{"UTM easting", "m"}, en{"UTM northing", "m"}, eg{"UTM convergence", "deg"}, ek{"UTM scale", "-"},
      elat{"UTM inverse lat", "deg"}, elon{"UTM inverse lon", "deg"};
  for (const double lat_sign : {1.0, -1.0}) {
    for (const double lon_sign : {1.0, -1.0}) {
      for (const auto& r : rows) {
        const double lat_deg = lat_sign * r[0], lon_deg = kLon0_deg + lon_sign * r[1];
        const bool north = lat_sign > 0;
        const gt::Utm utm = gt::geodetic_to_utm(gt::Geodetic::from_degrees(lat_deg, lon_deg, 123.0), kZone);
        ASSERT_EQ(utm.zone.number, kZone);
        ASSERT_EQ(utm.zone.north, north);
        ee.add(utm.easting_m - (kUtmFalseEasting_m + lon_sign * r[2]));
        en.add(utm.northing_m - (north ? r[3] : kUtmFalseNorthingSouth_m - r[3]));
        eg.add(utm.convergence_rad / georeg::kRadPerDeg - lat_sign * lon_sign * r[4]);
        ek.add(utm.scale - r[5]);
        EXPECT_EQ(utm.height_m, 123.0);

        gt::Utm grid;  // the exact grid coordinates of the reference, not our forward result
        grid.zone = {kZone, north};
        grid.easting_m = kUtmFalseEasting_m + lon_sign * r[2];
        grid.northing_m = north ? r[3] : kUtmFalseNorthingSouth_m - r[3];
        const gt::Geodetic back = gt::utm_to_geodetic(grid);
        elat.add(back.lat_deg() - lat_deg), elon.add(angle_diff_deg(back.lon_deg(), lon_deg));
      }
    }
  }
  EXPECT_LT(ee.max, 1e-4);
  EXPECT_LT(en.max, 1e-4);
  EXPECT_LT(eg.max, 1e-9);
  EXPECT_LT(ek.max, 1e-12);
  EXPECT_LT(elat.max, 1e-9);
  EXPECT_LT(elon.max, 1e-9);
}

// --- Geodesics: GeodTest-100.dat ---------------------------------------------------------------
// Columns: lat1, lon1 (= 0), azi1, lat2, lon2, azi2 [deg], s12 [m], a12 [deg], m12 [m], S12 [m^2].
//
// Two kinds of ill-conditioning are in the sample, and GeographicLib fed the file's degrees directly
// shows them too (so they are not ours):
//  - 14 lines run (nearly) to the conjugate point of their start, reduced length |m12| < 0.03 m:
//    an end-point displacement d turns the azimuths by d / m12 rad, so with inputs rounded to
//    1e-12 deg (0.1 um) the azimuths are not determined to 1e-9 deg (errors up to 1.4e-5 deg). For
//    them we check what is determined: s12, and that the returned azimuth, followed for s12,
//    arrives at point 2 (the geodesic found is a shortest path between the given points).
//  - lines ending within 0.01 deg of a pole: there a 2 nm displacement is 1e-9 deg of longitude.
//    Longitude errors are compared as arcs (dlon cos(lat2)), and the direct azi2 together with the
//    longitude (near a pole the meridian turns with it: the invariant is azi2 - dlon sin(lat2)).
constexpr double kConditionedM12_m = 10.0;  // the sample has none between 0.03 m and 29 m

TEST(Geodesy, GeodesicInverseAndDirectReproduceKarneyLines) {
  const auto rows = read_table(georeg::test::data_path("geodesy/GeodTest-100.dat"), 10);
  ASSERT_EQ(rows.size(), 100u);
  MaxError es{"geodesic inverse s12", "m"}, ea1{"geodesic inverse azi1 (|m12|>=10m)", "deg"},
      ea2{"geodesic inverse azi2 (|m12|>=10m)", "deg"}, eill{"geodesic inverse azi (|m12|<10m)", "deg"},
      earrive{"geodesic inverse arrival (lat, lon arc)", "deg"}, elat{"geodesic direct lat2", "deg"},
      elon{"geodesic direct lon2 arc", "deg"}, elonraw{"geodesic direct lon2 raw", "deg"},
      eda2{"geodesic direct azi2 (pole-aware)", "deg"};
  int ill_conditioned = 0;
  for (const auto& r : rows) {
    const auto p1 = gt::Geodetic::from_degrees(r[0], r[1]);
    const auto p2 = gt::Geodetic::from_degrees(r[3], r[4]);
    const double cos_lat2 = std::cos(p2.lat_rad), sin_lat2 = std::sin(p2.lat_rad);

    const gt::GeodesicInverse inv = gt::geodesic_inverse(p1, p2);
    es.add(inv.distance_m - r[6]);
    const double da1 = angle_diff_deg(inv.azimuth1_rad / georeg::kRadPerDeg, r[2]);
    const double da2 = angle_diff_deg(inv.azimuth2_rad / georeg::kRadPerDeg, r[5]);
    if (std::abs(r[8]) >= kConditionedM12_m) {
      ea1.add(da1), ea2.add(da2);
    } else {
      ++ill_conditioned;
      eill.add(da1), eill.add(da2);
    }
    const gt::Geodetic arrived = gt::geodesic_direct(p1, inv.azimuth1_rad, inv.distance_m).end;
    earrive.add(arrived.lat_deg() - r[3]);
    earrive.add(angle_diff_deg(arrived.lon_deg(), r[4]) * cos_lat2);

    const gt::GeodesicDirect dir = gt::geodesic_direct(p1, r[2] * georeg::kRadPerDeg, r[6]);
    const double dlon = angle_diff_deg(dir.end.lon_deg(), r[4]);
    elat.add(dir.end.lat_deg() - r[3]);
    elon.add(dlon * cos_lat2);
    elonraw.add(dlon);
    eda2.add(angle_diff_deg(dir.azimuth2_rad / georeg::kRadPerDeg, r[5]) - dlon * sin_lat2);
  }
  EXPECT_EQ(ill_conditioned, 14);
  EXPECT_LT(eill.max, 1e-4);  // still the reference's geodesic, not e.g. its mirror image
  EXPECT_LT(es.max, 1e-4);
  EXPECT_LT(ea1.max, 1e-9);
  EXPECT_LT(ea2.max, 1e-9);
  EXPECT_LT(earrive.max, 1e-9);
  EXPECT_LT(elat.max, 1e-9);
  EXPECT_LT(elon.max, 1e-9);
  EXPECT_LT(eda2.max, 1e-9);
}

// --- ECEF ----------------------------------------------------------------------------------------

TEST(Geodesy, EcefMatchesClosedFormOnAxes) {
  const double b_m = kWgs84A_m * (1 - kWgs84F);
  const gt::Ecef equator = gt::geodetic_to_ecef(gt::Geodetic::from_degrees(0, 0, 0));
  EXPECT_NEAR((equator.xyz_m - Eigen::Vector3d(kWgs84A_m, 0, 0)).norm(), 0.0, 1e-9);
  const gt::Ecef east = gt::geodetic_to_ecef(gt::Geodetic::from_degrees(0, 90, 100));
  EXPECT_NEAR((east.xyz_m - Eigen::Vector3d(0, kWgs84A_m + 100, 0)).norm(), 0.0, 1e-9);
  const gt::Ecef pole = gt::geodetic_to_ecef(gt::Geodetic::from_degrees(90, 0, 10000));
  EXPECT_NEAR((pole.xyz_m - Eigen::Vector3d(0, 0, b_m + 10000)).norm(), 0.0, 1e-9);
  const gt::Ecef south_pole = gt::geodetic_to_ecef(gt::Geodetic::from_degrees(-90, 0, 0));
  EXPECT_NEAR((south_pole.xyz_m - Eigen::Vector3d(0, 0, -b_m)).norm(), 0.0, 1e-9);
}

TEST(Geodesy, EcefRoundTripIncludingPolesAndTenKilometres) {
  MaxError eh{"ECEF round trip height", "m"}, elat{"ECEF round trip lat", "rad"}, elon{"ECEF round trip lon", "rad"};
  for (const double lat_deg : {-90.0, -67.3, -0.5, 0.0, 30.0, 48.75, 89.9999, 90.0}) {
    for (const double lon_deg : {-179.5, 0.0, 9.0, 135.25}) {
      for (const double h_m : {-120.0, 0.0, 500.0, 10000.0}) {
        const auto p = gt::Geodetic::from_degrees(lat_deg, lon_deg, h_m);
        const gt::Geodetic back = gt::ecef_to_geodetic(gt::geodetic_to_ecef(p));
        eh.add(back.height_m - h_m);
        elat.add(back.lat_rad - p.lat_rad);
        // At a pole the longitude is undefined (returned as 0); only lat and h carry information.
        if (std::abs(lat_deg) < 90) elon.add(angle_diff_rad(back.lon_rad, p.lon_rad));
      }
    }
  }
  // One ulp of an ECEF coordinate (6.4e6 m) is 0.93 nm and GeographicLib bounds Geocentric at 7 nm,
  // so 1e-9 m is below what double ECEF can round-trip; 3 nm (measured: 2.1 nm) guards regressions.
  EXPECT_LT(eh.max, 3e-9);
  EXPECT_LT(elat.max, 1e-12);
  EXPECT_LT(elon.max, 1e-12);
}

// --- ENU -----------------------------------------------------------------------------------------

TEST(Geodesy, EnuOriginIsZeroAndAxesPointEastNorthUp) {
  const auto origin = gt::Geodetic::from_degrees(48.75, 9.1, 310.0);
  const gt::EnuFrame frame(origin);
  EXPECT_LT(frame.from_geodetic(origin).enu_m.norm(), 1e-9);

  // Small offsets: a latitude step d moves north by M d, a longitude step east by N cos(lat) d
  // (M, N: meridian and prime-vertical radii of curvature at the origin's height), one metre of
  // height moves up by 1 m. With d = 1e-7 rad (0.6 m) the neglected second order is ~1e-7 m.
  const double e2 = kWgs84F * (2 - kWgs84F), s = std::sin(origin.lat_rad);
  const double w = std::sqrt(1 - e2 * s * s);
  const double N_m = kWgs84A_m / w + origin.height_m;
  const double M_m = kWgs84A_m * (1 - e2) / (w * w * w) + origin.height_m;
  const double d_rad = 1e-7;
  auto offset = [&](double dlat_rad, double dlon_rad, double dh_m) {
    return frame.from_geodetic({origin.lat_rad + dlat_rad, origin.lon_rad + dlon_rad, origin.height_m + dh_m}).enu_m;
  };
  MaxError eaxis{"ENU axis offsets", "m"};
  const Eigen::Vector3d north = offset(d_rad, 0, 0), east = offset(0, d_rad, 0), up = offset(0, 0, 1.0);
  for (const double err : {(north - Eigen::Vector3d(0, M_m * d_rad, 0)).norm(),
                           (east - Eigen::Vector3d(N_m * std::cos(origin.lat_rad) * d_rad, 0, 0)).norm(),
                           (up - Eigen::Vector3d(0, 0, 1)).norm()})
    eaxis.add(err);
  EXPECT_LT(eaxis.max, 1e-6);

  // R_enu_ecef is a rotation; T_ecef_enu maps ENU back to ECEF; a point 5 km away round-trips.
  const Eigen::Matrix3d R = frame.R_enu_ecef();
  EXPECT_LT((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
  EXPECT_LT((R - gt::R_enu_ecef(origin)).norm(), 1e-15);
  const auto far = gt::Geodetic::from_degrees(48.78, 9.15, 250.0);
  const gt::Enu far_enu = frame.from_geodetic(far);
  EXPECT_LT((frame.T_ecef_enu() * far_enu.enu_m - gt::geodetic_to_ecef(far).xyz_m).norm(), 1e-8);
  const gt::Geodetic back = frame.to_geodetic(far_enu);
  MaxError etrip{"ENU round trip (lat, lon rad; h m)", "-"};
  etrip.add(back.lat_rad - far.lat_rad), etrip.add(back.lon_rad - far.lon_rad), etrip.add(back.height_m - far.height_m);
  EXPECT_LT(etrip.max, 1e-9);
}

// --- UTM / UPS at survey scale --------------------------------------------------------------------

TEST(Geodesy, UtmOnCentralMeridianNear500000By5400000) {
  // On the central meridian the easting is the false easting, gamma = 0, k = k0 = 0.9996 and the
  // northing is k0 times the meridian arc from the equator, which a geodesic along the meridian
  // gives independently of the projection code.
  const auto p = gt::Geodetic::from_degrees(48.7456, 9.0, 300.0);
  const gt::Utm utm = gt::geodetic_to_utm(p);
  EXPECT_EQ(utm.zone.number, 32);
  EXPECT_TRUE(utm.zone.north);
  EXPECT_EQ(gt::utm_epsg(utm.zone), 32632);
  EXPECT_EQ(gt::utm_epsg_string(utm.zone), "EPSG:32632");
  const double arc_m = gt::geodesic_inverse(gt::Geodetic::from_degrees(0, 9.0), p).distance_m;
  EXPECT_NEAR(utm.easting_m, 500000.0, 1e-9);
  EXPECT_NEAR(utm.northing_m, 0.9996 * arc_m, 1e-6);
  EXPECT_NEAR(utm.northing_m, 5400000.0, 1000.0);  // it is the intended survey-scale point
  EXPECT_NEAR(utm.convergence_rad, 0.0, 1e-15);
  EXPECT_NEAR(utm.scale, 0.9996, 1e-15);
  std::printf("  UTM 32N CM point: N %.6f m vs 0.9996 * meridian arc: diff %.3e m\n", utm.northing_m,
              utm.northing_m - 0.9996 * arc_m);

  // Off the meridian, at ~10^6 m coordinates: a 1 mm grid step survives the round trip (double).
  gt::Utm grid = gt::geodetic_to_utm(gt::Geodetic::from_degrees(48.7456, 9.1234, 300.0));
  grid.easting_m += 0.001;
  const gt::Utm again = gt::geodetic_to_utm(gt::utm_to_geodetic(grid), grid.zone.number);
  EXPECT_NEAR(again.easting_m, grid.easting_m, 1e-8);
  EXPECT_NEAR(again.northing_m, grid.northing_m, 1e-8);
  EXPECT_EQ(again.height_m, 300.0);
}

TEST(Geodesy, UtmSouthHemisphereMirrorsTheNorth) {
  const auto south = gt::Geodetic::from_degrees(-33.8568, 151.2153, 5.0);  // Sydney
  const gt::Utm s = gt::geodetic_to_utm(south);
  EXPECT_EQ(s.zone.number, 56);
  EXPECT_FALSE(s.zone.north);
  EXPECT_EQ(gt::utm_epsg(s.zone), 32756);
  const gt::UtmZone parsed = gt::utm_zone_from_epsg("EPSG:32756");
  EXPECT_EQ(parsed.number, 56);
  EXPECT_FALSE(parsed.north);
  // The ellipsoid is symmetric about the equator: same easting, northing 10000 km - y, -gamma.
  const gt::Utm n = gt::geodetic_to_utm(gt::Geodetic::from_degrees(33.8568, 151.2153, 5.0));
  EXPECT_NEAR(s.easting_m, n.easting_m, 1e-9);
  EXPECT_NEAR(s.northing_m, kUtmFalseNorthingSouth_m - n.northing_m, 1e-8);
  EXPECT_NEAR(s.convergence_rad, -n.convergence_rad, 1e-15);
  EXPECT_GT(s.convergence_rad, 0.0);  // west of the central meridian (153 E) in the south
  EXPECT_NEAR(s.scale, n.scale, 1e-15);
  const gt::Geodetic back = gt::utm_to_geodetic(s);
  EXPECT_NEAR(back.lat_deg(), -33.8568, 1e-9);
  EXPECT_NEAR(back.lon_deg(), 151.2153, 1e-9);
}

TEST(Geodesy, StandardZoneExceptionsAndForcedZone) {
  EXPECT_EQ(gt::geodetic_to_utm(gt::Geodetic::from_degrees(60.0, 5.0)).zone.number, 32);  // Norway
  EXPECT_EQ(gt::geodetic_to_utm(gt::Geodetic::from_degrees(78.0, 10.0)).zone.number, 33);  // Svalbard
  EXPECT_EQ(gt::geodetic_to_utm(gt::Geodetic::from_degrees(60.0, 5.0), 31).zone.number, 31);
  // Forcing the neighbour zone gives a consistent position in it (same point back).
  const auto p = gt::Geodetic::from_degrees(50.0, 11.99);
  const gt::Utm z33 = gt::geodetic_to_utm(p, 33);
  EXPECT_EQ(z33.zone.number, 33);
  EXPECT_LT(z33.easting_m, 300000.0);
  const gt::Geodetic back = gt::utm_to_geodetic(z33);
  EXPECT_NEAR(back.lat_deg(), 50.0, 1e-9);
  EXPECT_NEAR(back.lon_deg(), 11.99, 1e-9);
}

TEST(Geodesy, UpsNearThePoles) {
  const gt::Utm pole = gt::geodetic_to_utm(gt::Geodetic::from_degrees(90.0, 0.0));
  EXPECT_EQ(pole.zone.number, 0);
  EXPECT_TRUE(pole.zone.north);
  EXPECT_EQ(gt::utm_epsg(pole.zone), 32661);
  EXPECT_NEAR(pole.easting_m, 2000000.0, 1e-9);
  EXPECT_NEAR(pole.northing_m, 2000000.0, 1e-9);
  EXPECT_NEAR(pole.scale, 0.994, 1e-12);  // UPS central scale
  const gt::Utm south_pole = gt::geodetic_to_utm(gt::Geodetic::from_degrees(-90.0, 0.0));
  EXPECT_EQ(gt::utm_epsg(south_pole.zone), 32761);

  // At 89.9 N, 90 E the point lies due grid-east of the pole (north: x = 2000 km + rho sin(lon),
  // y = 2000 km - rho cos(lon)); rho = the meridian arc from the pole times the scale, which grows
  // from 0.994 by only ~(rho / 2R)^2 = 8e-7 over those 11 km (polar stereographic).
  const auto p = gt::Geodetic::from_degrees(89.9, 90.0, 50.0);
  const gt::Utm ups = gt::geodetic_to_utm(p);
  EXPECT_EQ(ups.zone.number, 0);
  EXPECT_NEAR(ups.northing_m, 2000000.0, 1e-6);
  const double arc_m = gt::geodesic_inverse(gt::Geodetic::from_degrees(90.0, 90.0), p).distance_m;
  EXPECT_NEAR(ups.easting_m - 2000000.0, 0.994 * arc_m, 0.01);
  EXPECT_GT(ups.scale, 0.994);
  const gt::Geodetic back = gt::utm_to_geodetic(ups);
  EXPECT_NEAR(back.lat_deg(), 89.9, 1e-9);
  EXPECT_NEAR(back.lon_deg(), 90.0, 1e-9);
  EXPECT_EQ(back.height_m, 50.0);
}

// --- Azimuth vs grid bearing -----------------------------------------------------------------------
// Numeric check of the sign: step +-10 m along a true azimuth with the geodesic direct problem,
// take the grid bearing atan2(dE, dN) of the chord (central difference: the grid curvature of the
// line cancels to first order) and compare with azimuth - gamma. The wrong sign would be off by
// 2 gamma (> 1e-3 rad at each point chosen).

TEST(Geodesy, GridBearingIsAzimuthMinusConvergence) {
  MaxError eb{"grid bearing vs numeric", "rad"};
  // North east and west of the central meridian, south west and east of it.
  for (const auto& point : {gt::Geodetic::from_degrees(48.75, 10.5), gt::Geodetic::from_degrees(48.75, 7.2),
                            gt::Geodetic::from_degrees(-33.9, 151.2), gt::Geodetic::from_degrees(-12.0, 16.9)}) {
    const gt::Utm here = gt::geodetic_to_utm(point);
    ASSERT_GT(std::abs(here.convergence_rad), 1e-3);
    for (const double azimuth_deg : {0.0, 30.0, 90.0, 135.0, -160.0, 200.0, 315.0}) {
      const double azimuth_rad = azimuth_deg * georeg::kRadPerDeg;
      auto grid_step = [&](double distance_m) {
        return gt::geodetic_to_utm(gt::geodesic_direct(point, azimuth_rad, distance_m).end, here.zone.number);
      };
      const gt::Utm ahead = grid_step(10.0), behind = grid_step(-10.0);
      const double numeric_rad = std::atan2(ahead.easting_m - behind.easting_m, ahead.northing_m - behind.northing_m);
      const double bearing_rad = gt::grid_bearing_from_azimuth_rad(azimuth_rad, here.convergence_rad);
      eb.add(angle_diff_rad(bearing_rad, numeric_rad));
      EXPECT_GT(bearing_rad, -georeg::kPi);
      EXPECT_LE(bearing_rad, georeg::kPi);
      EXPECT_NEAR(angle_diff_rad(gt::azimuth_from_grid_bearing_rad(bearing_rad, here.convergence_rad), azimuth_rad),
                  0.0, 1e-15);
    }
  }
  EXPECT_LT(eb.max, 1e-9);
}

// --- EPSG -------------------------------------------------------------------------------------------

TEST(Geodesy, EpsgCodesRoundTrip) {
  for (const bool north : {true, false}) {
    for (const int zone : {0, 1, 32, 60}) {
      const int code = gt::utm_epsg({zone, north});
      const int expected = zone == 0 ? (north ? 32661 : 32761) : (north ? 32600 : 32700) + zone;
      EXPECT_EQ(code, expected);
      const gt::UtmZone back = gt::utm_zone_from_epsg(code);
      EXPECT_EQ(back.number, zone);
      EXPECT_EQ(back.north, north);
      const gt::UtmZone parsed = gt::utm_zone_from_epsg(gt::utm_epsg_string({zone, north}));
      EXPECT_EQ(parsed.number, zone);
      EXPECT_EQ(parsed.north, north);
    }
  }
  EXPECT_EQ(gt::utm_zone_from_epsg("epsg:32701").number, 1);
  EXPECT_EQ(gt::utm_zone_from_epsg("32632").number, 32);
}

TEST(Geodesy, BadEpsgIsRejectedByName) {
  expect_invalid_argument([] { gt::utm_zone_from_epsg("EPSG:4326"); }, {"epsg", "4326", "UTM"});
  expect_invalid_argument([] { gt::utm_zone_from_epsg(32600); }, {"epsg", "32600"});
  expect_invalid_argument([] { gt::utm_zone_from_epsg(32662); }, {"epsg", "32662"});
  expect_invalid_argument([] { gt::utm_zone_from_epsg("EPSG:"); }, {"epsg", "EPSG:<code>"});
  expect_invalid_argument([] { gt::utm_zone_from_epsg("EPSG:32632x"); }, {"epsg", "32632x"});
  expect_invalid_argument([] { gt::utm_zone_from_epsg("UTM32N"); }, {"epsg", "UTM32N"});
  expect_invalid_argument([] { gt::utm_epsg({61, true}); }, {"zone.number", "61"});
}

// --- Bad input ----------------------------------------------------------------------------------------

TEST(Geodesy, BadInputNamesParameterAndValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_invalid_argument([] { gt::Geodetic::from_degrees(90.5, 0.0); }, {"lat_deg", "90.5", "[-90, 90]"});
  expect_invalid_argument([] { gt::Geodetic::from_degrees(-91.0, 0.0); }, {"lat_deg", "-91"});
  expect_invalid_argument([&] { gt::Geodetic::from_degrees(10.0, nan); }, {"lon_deg", "nan"});
  expect_invalid_argument([&] { gt::Geodetic::from_degrees(10.0, 0.0, nan); }, {"height_m", "nan"});
  expect_invalid_argument([] { gt::geodetic_to_ecef({2.0, 0.0, 0.0}); }, {"p.lat_rad", "2", "90 deg"});
  expect_invalid_argument([&] { gt::ecef_to_geodetic({Eigen::Vector3d(1e6, nan, 0)}); }, {"p.xyz_m[1]", "nan"});
  expect_invalid_argument([&] { gt::EnuFrame frame({nan, 0.0, 0.0}); }, {"origin.lat_rad", "nan"});
  expect_invalid_argument([&] { gt::R_enu_ecef({0.5, 0.1, nan}); }, {"origin.height_m", "nan"});
  expect_invalid_argument([&] { gt::geodesic_inverse({0.1, 0.2, 0}, {0.1, nan, 0}); }, {"p2.lon_rad", "nan"});
  expect_invalid_argument([&] { gt::geodesic_direct({0.1, 0.2, 0}, nan, 100.0); }, {"azimuth1_rad", "nan"});
  expect_invalid_argument([&] { gt::grid_bearing_from_azimuth_rad(0.1, nan); }, {"convergence_rad", "nan"});

  const auto p = gt::Geodetic::from_degrees(48.0, 9.0);
  expect_invalid_argument([&] { gt::geodetic_to_utm(p, 61); }, {"zone", "61", "[0, 60]"});
  expect_invalid_argument([&] { gt::geodetic_to_utm(p, -2); }, {"zone", "-2"});
  expect_invalid_argument([&] { gt::geodetic_to_utm(p, 0); }, {"p", "zone 0"});  // UPS at 48 N: out of range
  gt::Utm bad;
  bad.zone = {61, true};
  expect_invalid_argument([&] { gt::utm_to_geodetic(bad); }, {"p.zone.number", "61"});
  bad.zone = {32, true};
  bad.easting_m = nan;
  expect_invalid_argument([&] { gt::utm_to_geodetic(bad); }, {"p.easting_m", "nan"});
  bad.easting_m = 5e6;  // far outside the zone's [0, 1000 km] eastings
  bad.northing_m = 5.4e6;
  expect_invalid_argument([&] { gt::utm_to_geodetic(bad); }, {"EPSG:32632", "grid range"});
}
