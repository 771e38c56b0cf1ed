#pragma once
// The analytic surfaces the scanner simulator ray-casts: plane patch (rectangle), oriented box,
// vertical cylinder, sphere. Each has an exact ray intersection, an exact distance from a point to
// its surface and an axis-aligned bound (for the scene's grid, pipeline/simulation/scene.hpp).
//
// Why analytic shapes and not meshes: the truth of a simulated point is then exact to rounding
// (a noise-free point lies on its surface to ~1e-12 m at street scale), so georeferencing and
// registration tests can measure errors of 0.1 mm without a tessellation error underneath.
//
// Conventions: metres, world frame (whatever frame the scene is built in, ENU for the street).
// Solids (box, cylinder, sphere) are closed surfaces; a ray starting inside one hits its inside.
// The rectangle is two-sided. SurfaceHit::normal always faces the ray (normal · direction <= 0),
// which is what an incidence angle needs.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <variant>

namespace georeg::simulation {

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< unit length (callers normalise)
};

struct SurfaceHit {
  double t = 0.0;  ///< ray parameter = range along the unit direction [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, facing the ray
};

/// Plane patch centre + s axis_u + r axis_v, |s| <= half_u, |r| <= half_v; plane normal axis_u x axis_v.
struct Rectangle {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_u = Eigen::Vector3d::UnitX();  ///< unit
  Eigen::Vector3d axis_v = Eigen::Vector3d::UnitY();  ///< unit, orthogonal to axis_u
  double half_u = 0.5, half_v = 0.5;                  ///< half side lengths [m], > 0
  Eigen::Vector3d normal() const { return axis_u.cross(axis_v); }
};

/// Oriented box: points centre + R_world_box q with |q_i| <= half_extent_i.
struct Box {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_world_box = Eigen::Matrix3d::Identity();  ///< rotation (columns: box axes)
  Eigen::Vector3d half_extent = Eigen::Vector3d::Constant(0.5);  ///< [m], each > 0
};

/// Closed vertical cylinder (axis = world +z): radius about base_centre, z in [base z, base z + height].
struct Cylinder {
  Eigen::Vector3d base_centre = Eigen::Vector3d::Zero();
  double radius = 0.1;  ///< [m], > 0
  double height = 1.0;  ///< [m], > 0
};

struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0725;  ///< [m], > 0
};

using Shape = std::variant<Rectangle, Box, Cylinder, Sphere>;

/// "rectangle", "box", "cylinder", "sphere".
const char* shape_name(const Shape& shape);

/// Throws std::invalid_argument naming `what` and the field (non-positive size, non-unit axis, NaN).
void validate(const Shape& shape, const char* what);

/// Closest intersection with t in (t_min, t_max); false if none. `ray.direction` must be unit.
bool intersect(const Rectangle& shape, const Ray& ray, double t_min, double t_max, SurfaceHit& hit);
bool intersect(const Box& shape, const Ray& ray, double t_min, double t_max, SurfaceHit& hit);
bool intersect(const Cylinder& shape, const Ray& ray, double t_min, double t_max, SurfaceHit& hit);
bool intersect(const Sphere& shape, const Ray& ray, double t_min, double t_max, SurfaceHit& hit);
bool intersect(const Shape& shape, const Ray& ray, double t_min, double t_max, SurfaceHit& hit);

/// Euclidean distance from p to the shape's surface (not its volume: 0 only on the surface) [m].
double distance_to_surface(const Rectangle& shape, const Eigen::Vector3d& p);
double distance_to_surface(const Box& shape, const Eigen::Vector3d& p);
double distance_to_surface(const Cylinder& shape, const Eigen::Vector3d& p);
double distance_to_surface(const Sphere& shape, const Eigen::Vector3d& p);
double distance_to_surface(const Shape& shape, const Eigen::Vector3d& p);

/// Tight axis-aligned bounds of the surface.
Eigen::AlignedBox3d bounds(const Shape& shape);

}  // namespace georeg::simulation
