#include "pipeline/simulation/simulate_scene.hpp"

#include "pipeline/simulation/simulate_path.hpp"  // simulation_engine

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

namespace georeg::simulation {
namespace {

/// simulation_engine stream of the street layout (simulate_scanner.cpp: 1000, 2^20 + sweep).
constexpr std::uint64_t kStreetStream = 2000;
/// Building blocks and poles reach this far below the ground so no gap shows under a sloped ground [m].
constexpr double kBelowGround_m = 1.0;
/// Ground clearance of a parked car's body [m]; the body takes this share of the rest of its height.
constexpr double kCarClearance_m = 0.2, kCarBodyShare = 0.55;

void require(bool ok, const std::string& field, double value, const std::string& expected) {
  detail::require_option(ok, "StreetOptions." + field, value, expected);
}

void require_positive(double v, const char* field) { require(v > 0.0 && std::isfinite(v), field, v, "> 0"); }

void require_reflectance(double v, const char* field) { require(v >= 0.0 && v <= 1.0, field, v, "in [0, 1]"); }

/// Adds axis-aligned boxes given by local corner bounds, shifted by the street origin.
class Builder {
 public:
  Builder(Scene& scene, const Eigen::Vector3d& origin) : scene_(scene), origin_(origin) {}

  void box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, SurfaceClass surface, double reflectance) {
    Box b;
    b.centre = origin_ + 0.5 * (lo + hi);
    b.half_extent = 0.5 * (hi - lo);
    add(b, surface, reflectance);
  }

  void add(const Shape& shape, SurfaceClass surface, double reflectance) {
    Primitive p;
    p.shape = shape;
    p.surface = surface;
    p.reflectance = reflectance;
    scene_.add(p);
  }

 private:
  Scene& scene_;
  Eigen::Vector3d origin_;
};

/// The ground patch and its unit normal (the cars stand along it).
struct Ground {
  Rectangle patch;
  Eigen::Vector3d n;
};

/// Lays out a street (StreetOptions) into a scene: ground, building blocks, poles and parked cars,
/// in that order, from one random stream.
class StreetLayout {
 public:
  StreetLayout(const StreetOptions& o, Scene& scene)
      : o_(o), add_(scene, o.origin), rng_(simulation_engine(o.seed, kStreetStream)), half_w_(0.5 * o.width_m),
        half_l_(0.5 * o.length_m) {}

  /// One plane patch through the local origin, axes along the two slopes, reaching past the street
  /// ends and behind the blocks (its footprint is a rectangle in the sloped plane).
  Ground ground() {
    Ground g;
    g.n = Eigen::Vector3d(-o_.slope_along, -o_.slope_across, 1.0).normalized();
    Rectangle& ground = g.patch;
    ground.centre = o_.origin;
    ground.axis_u = Eigen::Vector3d(1.0, 0.0, o_.slope_along).normalized();  // orthogonal to n by construction
    ground.axis_v = g.n.cross(ground.axis_u);
    ground.half_u = half_l_ + o_.building_depth_m + 10.0;
    ground.half_v = half_w_ + o_.building_depth_m + 10.0;
    add_.add(ground, SurfaceClass::Ground, o_.ground_reflectance);
    return g;
  }

  /// Building blocks with pilasters and ledges, side by side along each façade line.
  void blocks() {
    for (const double side : {1.0, -1.0}) {
      const double y_wall = side * half_w_;  // façade plane
      const double y_back = side * (half_w_ + o_.building_depth_m);
      for (double x0 = -half_l_; x0 < half_l_ - 0.5 * o_.block_length_min_m;) {
        const double x1 = std::min(half_l_, x0 + uniform(o_.block_length_min_m, o_.block_length_max_m));
        const double height = uniform(o_.height_min_m, o_.height_max_m);
        const double z_low = std::min({o_.ground_z(x0, y_wall), o_.ground_z(x1, y_wall), o_.ground_z(x0, y_back),
                                       o_.ground_z(x1, y_back)}) - kBelowGround_m;
        const double z_ground = o_.ground_z(0.5 * (x0 + x1), y_wall);
        const double z_top = std::max(o_.ground_z(x0, y_wall), o_.ground_z(x1, y_wall)) + height;
        add_.box({x0, std::min(y_wall, y_back), z_low}, {x1, std::max(y_wall, y_back), z_top}, SurfaceClass::Facade,
                 o_.facade_reflectance);
        if (o_.pilaster_spacing_m > 0.0) facade_relief(side, x0, x1, y_wall, z_low, z_ground, z_top);
        x0 = x1 + o_.block_gap_m;
      }
    }
  }

  /// Poles along both kerbs.
  void poles() {
    if (o_.pole_spacing_m > 0.0)
      for (const double side : {1.0, -1.0})
        for (double x = -half_l_ + 0.5 * o_.pole_spacing_m; x < half_l_; x += o_.pole_spacing_m) {
          const double y = side * (half_w_ - o_.pole_setback_m);
          Cylinder c;
          c.base_centre = o_.origin + Eigen::Vector3d(x, y, o_.ground_z(x, y) - kBelowGround_m);
          c.radius = o_.pole_radius_m;
          c.height = o_.pole_height_m + kBelowGround_m;
          add_.add(c, SurfaceClass::Pole, o_.pole_reflectance);
        }
  }

  /// Parked cars: alternating sides, placed at random without overlap (a car that finds no place in
  /// 100 draws is left out).
  void cars(const Ground& g) {
    const Eigen::Matrix3d R_ground = (Eigen::Matrix3d() << g.patch.axis_u, g.patch.axis_v, g.n).finished();
    std::vector<std::pair<double, double>> parked;  // (side, x)
    for (int i = 0; i < o_.cars; ++i) {
      const double side = (i % 2 == 0) ? -1.0 : 1.0;
      for (int attempt = 0; attempt < 100; ++attempt) {
        const double x = uniform(-half_l_ + o_.car_length_m, half_l_ - o_.car_length_m);
        const bool free = std::none_of(parked.begin(), parked.end(), [&](const auto& p) {
          return p.first == side && std::abs(p.second - x) < o_.car_length_m + 1.0;
        });
        if (!free) continue;
        parked.emplace_back(side, x);
        car(g, R_ground, x, side * o_.car_lane_offset_m);
        break;
      }
    }
  }

 private:
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }

  /// Pilasters at even spacing over the block [x0, x1] and ledges between them, one per floor.
  void facade_relief(double side, double x0, double x1, double y_wall, double z_low, double z_ground, double z_top) {
    const int ribs = static_cast<int>(std::floor((x1 - x0) / o_.pilaster_spacing_m));
    const double hw = 0.5 * o_.pilaster_width_m;
    const double y_rib = y_wall - side * o_.pilaster_depth_m, y_ledge = y_wall - side * o_.ledge_depth_m;
    std::vector<double> ledge_ends{x0};  // ledge segments run between the ribs
    for (int k = 0; k < ribs; ++k) {
      const double xc = x0 + (k + 0.5) * (x1 - x0) / ribs;
      add_.box({xc - hw, std::min(y_wall, y_rib), z_low}, {xc + hw, std::max(y_wall, y_rib), z_top},
               SurfaceClass::Facade, o_.facade_reflectance);
      ledge_ends.push_back(xc - hw);
      ledge_ends.push_back(xc + hw);
    }
    ledge_ends.push_back(x1);
    for (double z = z_ground + o_.floor_height_m; z + o_.ledge_height_m < z_top; z += o_.floor_height_m)
      for (std::size_t k = 0; k + 1 < ledge_ends.size(); k += 2)
        if (ledge_ends[k + 1] > ledge_ends[k])
          add_.box({ledge_ends[k], std::min(y_wall, y_ledge), z},
                   {ledge_ends[k + 1], std::max(y_wall, y_ledge), z + o_.ledge_height_m}, SurfaceClass::Facade,
                   o_.facade_reflectance);
  }

  /// A car at (x, y): a body and a cabin box resting on the (sloped) ground.
  void car(const Ground& g, const Eigen::Matrix3d& R_ground, double x, double y) {
    const Eigen::Vector3d foot = o_.origin + Eigen::Vector3d(x, y, o_.ground_z(x, y));
    const double body_h = kCarBodyShare * (o_.car_height_m - kCarClearance_m);
    const double cabin_h = o_.car_height_m - kCarClearance_m - body_h;
    Box body;
    body.R_world_box = R_ground;
    body.half_extent = Eigen::Vector3d(0.5 * o_.car_length_m, 0.5 * o_.car_width_m, 0.5 * body_h);
    body.centre = foot + (kCarClearance_m + 0.5 * body_h) * g.n;
    add_.add(body, SurfaceClass::Car, o_.car_reflectance);
    Box cabin = body;
    cabin.half_extent = Eigen::Vector3d(0.3 * o_.car_length_m, 0.45 * o_.car_width_m, 0.5 * cabin_h);
    cabin.centre = foot + (kCarClearance_m + body_h + 0.5 * cabin_h) * g.n - 0.1 * o_.car_length_m * g.patch.axis_u;
    add_.add(cabin, SurfaceClass::Car, o_.car_reflectance);
  }

  const StreetOptions& o_;
  Builder add_;
  std::mt19937_64 rng_;
  const double half_w_, half_l_;
};

}  // namespace

void StreetOptions::validate() const {
  require(origin.allFinite(), "origin", origin.norm(), "finite coordinates");
  require_positive(length_m, "length_m");
  require(std::abs(slope_along) <= 0.2, "slope_along", slope_along, "|slope| <= 0.2");
  require(std::abs(slope_across) <= 0.2, "slope_across", slope_across, "|slope| <= 0.2");
  require_positive(block_length_min_m, "block_length_min_m");
  require(block_length_max_m >= block_length_min_m, "block_length_max_m", block_length_max_m, ">= block_length_min_m");
  require(block_gap_m >= 0.0, "block_gap_m", block_gap_m, ">= 0 m");
  require_positive(building_depth_m, "building_depth_m");
  require_positive(height_min_m, "height_min_m");
  require(height_max_m >= height_min_m, "height_max_m", height_max_m, ">= height_min_m");
  require_positive(pilaster_width_m, "pilaster_width_m");
  require(pilaster_spacing_m == 0.0 || pilaster_spacing_m > pilaster_width_m, "pilaster_spacing_m",
          pilaster_spacing_m, "0 (no relief) or > pilaster_width_m");
  require_positive(pilaster_depth_m, "pilaster_depth_m");
  require_positive(ledge_height_m, "ledge_height_m");
  require(floor_height_m > ledge_height_m, "floor_height_m", floor_height_m, "> ledge_height_m");
  require(ledge_depth_m > 0.0 && ledge_depth_m <= pilaster_depth_m, "ledge_depth_m", ledge_depth_m,
          "in (0, pilaster_depth_m]");
  require(pole_spacing_m >= 0.0, "pole_spacing_m", pole_spacing_m, ">= 0 m (0 = no poles)");
  require_positive(pole_radius_m, "pole_radius_m");
  require_positive(pole_height_m, "pole_height_m");
  require(pole_setback_m > pole_radius_m + pilaster_depth_m, "pole_setback_m", pole_setback_m,
          "> pole_radius_m + pilaster_depth_m (poles clear of the façade relief)");
  require(cars >= 0, "cars", cars, ">= 0");
  require_positive(car_length_m, "car_length_m");
  require_positive(car_width_m, "car_width_m");
  require(car_height_m > kCarClearance_m, "car_height_m", car_height_m, "> 0.2 m (the ground clearance)");
  if (cars > 0) {
    require(car_lane_offset_m - 0.5 * car_width_m >= 0.0, "car_lane_offset_m", car_lane_offset_m,
            ">= car_width_m / 2 (cars on their own side)");
    require(car_lane_offset_m + 0.5 * car_width_m < 0.5 * width_m - pole_setback_m - pole_radius_m,
            "car_lane_offset_m", car_lane_offset_m, "cars clear of the poles: + car_width_m/2 < width_m/2 - pole_setback_m - pole_radius_m");
    require(length_m > 2.0 * car_length_m, "length_m", length_m, "> 2 car_length_m when there are cars");
  }
  require(width_m > 2.0 * (pole_setback_m + pole_radius_m), "width_m", width_m, "> 2 (pole_setback_m + pole_radius_m)");
  require_reflectance(ground_reflectance, "ground_reflectance");
  require_reflectance(facade_reflectance, "facade_reflectance");
  require_reflectance(pole_reflectance, "pole_reflectance");
  require_reflectance(car_reflectance, "car_reflectance");
  for (const auto& s : spheres) s.validate();
  for (const auto& b : checkerboards) b.validate();
  grid.validate();
}

Scene make_street_scene(const StreetOptions& o) {
  o.validate();
  Scene scene;
  StreetLayout street(o, scene);
  const Ground ground = street.ground();
  street.blocks();
  street.poles();
  street.cars(ground);
  for (SphereTarget s : o.spheres) {
    s.centre += o.origin;
    add_target(scene, s);
  }
  for (CheckerboardTarget b : o.checkerboards) {
    b.centre += o.origin;
    add_target(scene, b);
  }
  scene.build(o.grid);
  return scene;
}

}  // namespace georeg::simulation
