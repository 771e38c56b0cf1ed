#pragma once
// A simulated scene: analytic primitives (pipeline/simulation/scene_primitives.hpp) with a reflectance and a
// semantic class each, the closest hit of a ray over all of them, and the exact distance from a
// point to the scene surface (the truth georeferencing and registration tests measure against).
//
// Closest hit runs on a uniform grid over the primitives' bounds, traversed cell by cell with the
// 3-D DDA of Amanatides & Woo (1987, "A fast voxel traversal algorithm for ray tracing"). A grid
// suits this scene: a street is a few hundred primitives of similar size spread along a box, and a
// ray from a scanner inside it visits a few dozen cells. A primitive spanning many cells (ground,
// building blocks) is listed in each and re-tested per cell; the test is a few flops.
//
// Overlapping solids: the closest hit is the hit on the union of the solids. distance_to_surface is
// the minimum over the primitives' own surfaces, so where solids overlap a point near a buried face
// can read closer than it is to the visible surface. make_street_scene (simulate_scene.hpp) only
// lets solids touch, never overlap, except below the ground plane (blocks and poles reach 1 m into
// it so that no gap opens under a sloped ground); buried faces are never hit.
//
// Thread safety: intersect, distance_to_surface and reflectance_at are const and may run on many
// threads; add and build may not run concurrently with anything.

#include "pipeline/simulation/scene_primitives.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace georeg::simulation {

/// What a primitive stands for; tests group errors by it, target detection checks against it.
enum class SurfaceClass : std::uint8_t { Ground, Facade, Pole, Car, SphereTarget, CheckerboardTarget, Other };

/// "ground", "facade", "pole", "car", "sphere_target", "checkerboard_target", "other".
const char* to_string(SurfaceClass surface);

/// Black and white squares over a Rectangle, square (0, 0) (at -half_u, -half_v) black. Squares
/// count from the corner, so with an even count per side four squares meet at the centre.
struct CheckerPattern {
  double square_m = 0.15;         ///< side of one square [m], > 0
  double black_reflectance = 0.05;  ///< in [0, 1]
  double white_reflectance = 0.9;   ///< in [0, 1]
};

struct Primitive {
  Shape shape;
  SurfaceClass surface = SurfaceClass::Other;
  double reflectance = 0.5;  ///< Lambertian reflectance in [0, 1] (unless `checker` is set)
  std::optional<CheckerPattern> checker;  ///< Rectangle only: reflectance from the pattern
  int target_id = -1;  ///< survey target id (SphereTarget / CheckerboardTarget), else -1
};

struct SceneHit {
  double range = 0.0;  ///< distance from the ray origin [m]
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< exact hit point (origin + range direction)
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); ///< unit surface normal facing the ray
  int primitive = -1;       ///< index into Scene::primitives()
  double reflectance = 0.0; ///< at the hit point (checker pattern evaluated)
};

struct SurfaceDistance {
  double distance = 0.0;  ///< [m]
  int primitive = -1;     ///< the nearest primitive
};

struct GridOptions {
  double cells_per_primitive = 8.0;  ///< target cell count / primitive count, > 0 (Wald et al. use 3..10)
  int max_cells_per_axis = 256;      ///< cap per axis, >= 1
  void validate() const;
};

class Scene {
 public:
  /// Validates the primitive (std::invalid_argument naming the field) and returns its index.
  /// The grid is stale until build() is called again.
  int add(const Primitive& primitive);

  /// Builds the grid over the current primitives. Call after the last add(), before intersect().
  void build(const GridOptions& options = {});

  const std::vector<Primitive>& primitives() const { return primitives_; }
  std::size_t size() const { return primitives_.size(); }
  /// Union of the primitives' bounds (empty box when there are none).
  const Eigen::AlignedBox3d& bounds() const { return bounds_; }

  /// Closest hit with range in (t_min, t_max); false if none. Throws std::logic_error when the grid
  /// is stale (add() after build()). `ray.direction` must be unit.
  bool intersect(const Ray& ray, double t_min, double t_max, SceneHit& hit) const;

  /// Reference version of intersect: every primitive tested, no grid (for tests and to check the grid).
  bool intersect_all(const Ray& ray, double t_min, double t_max, SceneHit& hit) const;

  /// Exact distance from p to the nearest primitive surface (see the header note on overlaps).
  SurfaceDistance distance_to_surface(const Eigen::Vector3d& p) const;

  /// Reflectance of primitive `index` at surface point p (the checker pattern where there is one).
  double reflectance_at(int index, const Eigen::Vector3d& p) const;

 private:
  void fill_hit(int index, const Ray& ray, const SurfaceHit& surface, SceneHit& hit) const;

  std::vector<Primitive> primitives_;
  std::vector<Eigen::AlignedBox3d> primitive_bounds_;
  Eigen::AlignedBox3d bounds_;
  // Grid: cell (i, j, k) lists primitive indices cell_items_[cell_start_[c] .. cell_start_[c + 1]).
  bool built_ = false;
  Eigen::Vector3d grid_origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d cell_size_ = Eigen::Vector3d::Ones();
  Eigen::Vector3i cells_ = Eigen::Vector3i::Ones();
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_items_;
};

}  // namespace georeg::simulation
