#include "pipeline/simulation/scene.hpp"

#include "core/enum_names.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace georeg::simulation {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void bad_field(const std::string& field, const std::string& expected) {
  throw std::invalid_argument(field + ": expected " + expected);
}

/// Entry and exit of a ray through an axis-aligned box (slab method); false if it misses.
bool clip(const Eigen::AlignedBox3d& box, const Ray& ray, double& t_enter, double& t_exit) {
  t_enter = -kInf, t_exit = kInf;
  for (int i = 0; i < 3; ++i) {
    const double o = ray.origin(i), d = ray.direction(i);
    if (d == 0.0) {
      if (o < box.min()(i) || o > box.max()(i)) return false;
      continue;
    }
    double ta = (box.min()(i) - o) / d, tb = (box.max()(i) - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t_enter = std::max(t_enter, ta);
    t_exit = std::min(t_exit, tb);
  }
  return t_enter <= t_exit;
}

}  // namespace

namespace {
constexpr EnumName<SurfaceClass> kSurfaceClassNames[] = {
    {SurfaceClass::Ground, "ground"},
    {SurfaceClass::Facade, "facade"},
    {SurfaceClass::Pole, "pole"},
    {SurfaceClass::Car, "car"},
    {SurfaceClass::SphereTarget, "sphere_target"},
    {SurfaceClass::CheckerboardTarget, "checkerboard_target"},
    {SurfaceClass::Other, "other"},
};
}  // namespace

const char* to_string(SurfaceClass value) { return enum_name(kSurfaceClassNames, value); }

void GridOptions::validate() const {
  if (!(cells_per_primitive > 0.0) || !std::isfinite(cells_per_primitive))
    bad_field("GridOptions.cells_per_primitive", "a finite value > 0");
  if (max_cells_per_axis < 1) bad_field("GridOptions.max_cells_per_axis", ">= 1");
}

int Scene::add(const Primitive& p) {
  const std::string what = "Primitive[" + std::to_string(primitives_.size()) + "] (" + shape_name(p.shape) + ")";
  validate(p.shape, what.c_str());
  auto unit_interval = [&](double v) { return v >= 0.0 && v <= 1.0; };
  if (!unit_interval(p.reflectance)) bad_field(what + ".reflectance", "a value in [0, 1]");
  if (p.checker) {
    if (!std::holds_alternative<Rectangle>(p.shape)) bad_field(what + ".checker", "a Rectangle shape");
    if (!(p.checker->square_m > 0.0)) bad_field(what + ".checker.square_m", "> 0 m");
    if (!unit_interval(p.checker->black_reflectance)) bad_field(what + ".checker.black_reflectance", "[0, 1]");
    if (!unit_interval(p.checker->white_reflectance)) bad_field(what + ".checker.white_reflectance", "[0, 1]");
  }
  primitives_.push_back(p);
  primitive_bounds_.push_back(simulation::bounds(p.shape));
  bounds_.extend(primitive_bounds_.back());
  built_ = false;
  return static_cast<int>(primitives_.size() - 1);
}

void Scene::build(const GridOptions& options) {
  options.validate();
  cell_start_.clear();
  cell_items_.clear();
  if (primitives_.empty()) {
    cells_ = Eigen::Vector3i::Ones();
    cell_start_.assign(2, 0);
    built_ = true;
    return;
  }
  // Pad so that hits on the outermost faces are inside the grid, not lost to rounding at its edge.
  const Eigen::Vector3d extent0 = bounds_.sizes();
  const double pad = 1e-6 * extent0.maxCoeff() + 1e-9;
  const Eigen::Vector3d lo = bounds_.min().array() - pad, hi = bounds_.max().array() + pad;
  // A flat scene (one rectangle) would have zero volume: floor each extent at 1e-3 of the largest.
  const Eigen::Vector3d extent = (hi - lo).cwiseMax(1e-3 * (hi - lo).maxCoeff());
  const double cell_edge =
      std::cbrt(extent.prod() / (options.cells_per_primitive * static_cast<double>(primitives_.size())));
  for (int i = 0; i < 3; ++i) {
    cells_(i) = std::clamp(static_cast<int>(std::ceil(extent(i) / cell_edge)), 1, options.max_cells_per_axis);
    cell_size_(i) = (hi(i) - lo(i)) / cells_(i);
    if (!(cell_size_(i) > 0.0)) cell_size_(i) = 1.0;  // zero extent on this axis: one cell
  }
  grid_origin_ = lo;

  auto cell_range = [&](const Eigen::AlignedBox3d& b, Eigen::Vector3i& a, Eigen::Vector3i& z) {
    for (int i = 0; i < 3; ++i) {
      a(i) = std::clamp(static_cast<int>(std::floor((b.min()(i) - lo(i)) / cell_size_(i))), 0, cells_(i) - 1);
      z(i) = std::clamp(static_cast<int>(std::floor((b.max()(i) - lo(i)) / cell_size_(i))), 0, cells_(i) - 1);
    }
  };
  const std::size_t n_cells = static_cast<std::size_t>(cells_.x()) * cells_.y() * cells_.z();
  cell_start_.assign(n_cells + 1, 0);
  // Two passes (count, then fill) give a compact CSR layout: one array, cells contiguous.
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      for (std::size_t c = 0; c < n_cells; ++c) cell_start_[c + 1] += cell_start_[c];
      cell_items_.resize(cell_start_[n_cells]);
      fill.assign(cell_start_.begin(), cell_start_.end() - 1);
    }
    for (std::size_t p = 0; p < primitives_.size(); ++p) {
      Eigen::Vector3i a, z;
      cell_range(primitive_bounds_[p], a, z);
      for (int k = a.z(); k <= z.z(); ++k)
        for (int j = a.y(); j <= z.y(); ++j)
          for (int i = a.x(); i <= z.x(); ++i) {
            const std::size_t c = (static_cast<std::size_t>(k) * cells_.y() + j) * cells_.x() + i;
            if (pass == 0) ++cell_start_[c + 1];
            else cell_items_[fill[c]++] = static_cast<std::uint32_t>(p);
          }
    }
  }
  built_ = true;
}

void Scene::fill_hit(int index, const Ray& ray, const SurfaceHit& surface, SceneHit& hit) const {
  hit.range = surface.t;
  hit.point = ray.origin + surface.t * ray.direction;
  hit.normal = surface.normal;
  hit.primitive = index;
  hit.reflectance = reflectance_at(index, hit.point);
}

bool Scene::intersect_all(const Ray& ray, double t_min, double t_max, SceneHit& hit) const {
  double best = t_max;
  int best_index = -1;
  SurfaceHit s, best_surface;
  for (std::size_t p = 0; p < primitives_.size(); ++p)
    if (simulation::intersect(primitives_[p].shape, ray, t_min, best, s))
      best = s.t, best_index = static_cast<int>(p), best_surface = s;
  if (best_index < 0) return false;
  fill_hit(best_index, ray, best_surface, hit);
  return true;
}

bool Scene::intersect(const Ray& ray, double t_min, double t_max, SceneHit& hit) const {
  if (!built_) throw std::logic_error("Scene::intersect: grid is stale, call Scene::build() after Scene::add()");
  if (primitives_.empty()) return false;
  const Eigen::AlignedBox3d grid(grid_origin_, grid_origin_ + cell_size_.cwiseProduct(cells_.cast<double>()));
  double t_enter, t_exit;
  if (!clip(grid, ray, t_enter, t_exit)) return false;
  const double t_start = std::max(t_enter, t_min), t_end = std::min(t_exit, t_max);
  if (t_start > t_end) return false;

  // Amanatides & Woo: the cell of the entry point, then per axis the ray parameter of the next
  // cell boundary (t_next) and the parameter step between boundaries (t_delta).
  const Eigen::Vector3d entry = ray.origin + t_start * ray.direction;
  Eigen::Vector3i cell, step;
  Eigen::Vector3d t_next, t_delta;
  for (int i = 0; i < 3; ++i) {
    cell(i) = std::clamp(static_cast<int>(std::floor((entry(i) - grid_origin_(i)) / cell_size_(i))), 0, cells_(i) - 1);
    const double d = ray.direction(i);
    if (d > 0.0) {
      step(i) = 1;
      t_next(i) = (grid_origin_(i) + (cell(i) + 1) * cell_size_(i) - ray.origin(i)) / d;
      t_delta(i) = cell_size_(i) / d;
    } else if (d < 0.0) {
      step(i) = -1;
      t_next(i) = (grid_origin_(i) + cell(i) * cell_size_(i) - ray.origin(i)) / d;
      t_delta(i) = -cell_size_(i) / d;
    } else {
      step(i) = 0;
      t_next(i) = kInf;
      t_delta(i) = kInf;
    }
  }

  double best = t_max;
  int best_index = -1;
  SurfaceHit s, best_surface;
  while (true) {
    const std::size_t c = (static_cast<std::size_t>(cell.z()) * cells_.y() + cell.y()) * cells_.x() + cell.x();
    for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
      const std::uint32_t p = cell_items_[k];
      if (simulation::intersect(primitives_[p].shape, ray, t_min, best, s))
        best = s.t, best_index = static_cast<int>(p), best_surface = s;
    }
    int axis;
    t_next.minCoeff(&axis);
    const double t_cell_exit = t_next(axis);
    // A hit beyond this cell may still be beaten by a primitive listed only in a later cell.
    if (best_index >= 0 && best <= t_cell_exit) break;
    if (t_cell_exit > t_end) break;
    cell(axis) += step(axis);
    if (cell(axis) < 0 || cell(axis) >= cells_(axis)) break;
    t_next(axis) += t_delta(axis);
  }
  if (best_index < 0) return false;
  fill_hit(best_index, ray, best_surface, hit);
  return true;
}

SurfaceDistance Scene::distance_to_surface(const Eigen::Vector3d& p) const {
  // Brute force with a bound: a primitive whose box is farther than the best so far cannot win.
  SurfaceDistance best{kInf, -1};
  for (std::size_t i = 0; i < primitives_.size(); ++i) {
    if (primitive_bounds_[i].exteriorDistance(p) >= best.distance) continue;
    const double d = simulation::distance_to_surface(primitives_[i].shape, p);
    if (d < best.distance) best = {d, static_cast<int>(i)};
  }
  return best;
}

double Scene::reflectance_at(int index, const Eigen::Vector3d& p) const {
  const Primitive& prim = primitives_.at(static_cast<std::size_t>(index));
  if (!prim.checker) return prim.reflectance;
  const Rectangle& r = std::get<Rectangle>(prim.shape);
  const Eigen::Vector3d q = p - r.centre;
  const auto i = static_cast<long>(std::floor((q.dot(r.axis_u) + r.half_u) / prim.checker->square_m));
  const auto j = static_cast<long>(std::floor((q.dot(r.axis_v) + r.half_v) / prim.checker->square_m));
  return ((i + j) & 1) == 0 ? prim.checker->black_reflectance : prim.checker->white_reflectance;
}

}  // namespace georeg::simulation
