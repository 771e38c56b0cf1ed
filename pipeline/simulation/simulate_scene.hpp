#pragma once
// A synthetic street for the scanner simulator (pipeline/simulation/simulate_scanner.hpp): ground plane,
// building blocks along both sides with façade relief, poles, parked cars and survey targets, as
// exact analytic primitives in a world frame (ENU metres: x east along the street, y north across
// it, z up; `origin` places the street centre, e.g. at UTM coordinates to test precision).
//
// Why the relief: a flat façade is a degenerate registration case (sliding along the street is
// unobservable). Pilasters (vertical ribs, every pilaster_spacing_m) fix the along-street
// direction; floor ledges between them fix height; gaps between blocks and the poles add more.
// Ribs and ledges are boxes that touch the wall and each other without overlapping (see the
// overlap note in pipeline/simulation/scene.hpp), so distance_to_surface is exact on every visible face.
//
// Layout (local coordinates, before `origin`): street axis y = 0, x in [-length/2, length/2];
// façades at y = +-width/2, blocks extend building_depth_m behind them; poles at
// y = +-(width/2 - pole_setback_m); cars parked with their centres at y = +-car_lane_offset_m.
// Random choices (block lengths, heights, car positions) come from simulation_engine(seed, 2000).

#include "pipeline/simulation/scene.hpp"
#include "pipeline/simulation/simulate_targets.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace georeg::simulation {

struct StreetOptions {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< world position of the street centre on the ground [m]
  double length_m = 120.0;       ///< along x [m], > 0
  double width_m = 16.0;         ///< façade to façade [m], > 2 (pole_setback_m + pole_radius_m)
  double slope_along = 0.0;      ///< ground dz/dx, |.| <= 0.2 (gently sloped)
  double slope_across = 0.0;     ///< ground dz/dy, |.| <= 0.2

  double block_length_min_m = 15.0;  ///< building block length drawn uniform in [min, max] [m], > 0
  double block_length_max_m = 30.0;  ///< [m], >= min
  double block_gap_m = 4.0;          ///< alley between blocks [m], >= 0
  double building_depth_m = 12.0;    ///< [m], > 0
  double height_min_m = 8.0;         ///< block height drawn uniform in [min, max] [m], > 0
  double height_max_m = 20.0;        ///< [m], >= min

  double pilaster_spacing_m = 3.5;   ///< rib spacing along a façade [m], > pilaster_width_m; 0 = no relief
  double pilaster_width_m = 0.4;     ///< [m], > 0
  double pilaster_depth_m = 0.25;    ///< protrusion from the wall [m], > 0
  double floor_height_m = 3.0;       ///< ledge spacing in height [m], > ledge_height_m
  double ledge_height_m = 0.2;       ///< [m], > 0
  double ledge_depth_m = 0.12;       ///< protrusion from the wall [m], in (0, pilaster_depth_m]

  double pole_spacing_m = 12.0;      ///< along each side [m]; 0 = no poles
  double pole_setback_m = 1.0;       ///< façade to pole axis [m], > pole_radius_m + pilaster_depth_m
  double pole_radius_m = 0.08;       ///< [m], > 0
  double pole_height_m = 6.0;        ///< [m], > 0

  int cars = 6;                      ///< parked cars (two stacked boxes each), >= 0
  double car_lane_offset_m = 4.5;    ///< |y| of parked car centres [m]
  double car_length_m = 4.5, car_width_m = 1.8, car_height_m = 1.5;  ///< [m], > 0

  double ground_reflectance = 0.15;  ///< asphalt, in [0, 1]
  double facade_reflectance = 0.55;  ///< render
  double pole_reflectance = 0.35;
  double car_reflectance = 0.3;

  std::vector<SphereTarget> spheres;              ///< local coordinates (before `origin`)
  std::vector<CheckerboardTarget> checkerboards;  ///< local coordinates (before `origin`)

  std::uint64_t seed = 1;
  GridOptions grid;

  /// Throws std::invalid_argument "StreetOptions.<field> = <value>: expected ...".
  void validate() const;
  /// Ground height at local (x, y) [m, relative to origin.z()].
  double ground_z(double x, double y) const { return slope_along * x + slope_across * y; }
};

/// Builds the street (grid built, ready to cast).
Scene make_street_scene(const StreetOptions& options);

}  // namespace georeg::simulation
