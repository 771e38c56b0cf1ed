#include "pipeline/simulation/scene_primitives.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace georeg::simulation {
namespace {

/// Unit length and orthogonality are checked to this tolerance (callers build axes from doubles).
constexpr double kAxisTolerance = 1e-9;

[[noreturn]] void bad_shape(const char* what, const std::string& field, const std::string& expected) {
  throw std::invalid_argument(std::string(what) + "." + field + ": expected " + expected);
}

void require_positive(double value, const char* what, const char* field) {
  if (!(value > 0.0) || !std::isfinite(value)) bad_shape(what, field, "a finite value > 0 m");
}

void require_finite(const Eigen::Vector3d& v, const char* what, const char* field) {
  if (!v.allFinite()) bad_shape(what, field, "finite coordinates");
}

void require_unit(const Eigen::Vector3d& v, const char* what, const char* field) {
  if (!v.allFinite() || std::abs(v.norm() - 1.0) > kAxisTolerance) bad_shape(what, field, "a unit vector");
}

Eigen::Vector3d facing(const Eigen::Vector3d& normal, const Eigen::Vector3d& direction) {
  return normal.dot(direction) > 0.0 ? Eigen::Vector3d(-normal) : normal;
}

}  // namespace

const char* shape_name(const Shape& shape) {
  static constexpr const char* kNames[] = {"rectangle", "box", "cylinder", "sphere"};
  return kNames[shape.index()];
}

void validate(const Shape& shape, const char* what) {
  struct Check {
    const char* what;
    void operator()(const Rectangle& s) const {
      require_finite(s.centre, what, "centre");
      require_unit(s.axis_u, what, "axis_u");
      require_unit(s.axis_v, what, "axis_v");
      if (std::abs(s.axis_u.dot(s.axis_v)) > kAxisTolerance) bad_shape(what, "axis_v", "orthogonal to axis_u");
      require_positive(s.half_u, what, "half_u");
      require_positive(s.half_v, what, "half_v");
    }
    void operator()(const Box& s) const {
      require_finite(s.centre, what, "centre");
      const Eigen::Matrix3d& R = s.R_world_box;
      if (!R.allFinite() || !(R.transpose() * R).isIdentity(kAxisTolerance) || R.determinant() < 0.0)
        bad_shape(what, "R_world_box", "a rotation matrix");
      for (int i = 0; i < 3; ++i) require_positive(s.half_extent(i), what, "half_extent");
    }
    void operator()(const Cylinder& s) const {
      require_finite(s.base_centre, what, "base_centre");
      require_positive(s.radius, what, "radius");
      require_positive(s.height, what, "height");
    }
    void operator()(const Sphere& s) const {
      require_finite(s.centre, what, "centre");
      require_positive(s.radius, what, "radius");
    }
  };
  std::visit(Check{what}, shape);
}

bool intersect(const Rectangle& s, const Ray& ray, double t_min, double t_max, SurfaceHit& hit) {
  const Eigen::Vector3d n = s.normal();
  const double denom = n.dot(ray.direction);
  if (denom == 0.0) return false;  // parallel: a plane seen edge-on has no area to hit
  const double t = n.dot(s.centre - ray.origin) / denom;
  if (!(t > t_min && t < t_max)) return false;
  const Eigen::Vector3d q = ray.origin + t * ray.direction - s.centre;
  if (std::abs(q.dot(s.axis_u)) > s.half_u || std::abs(q.dot(s.axis_v)) > s.half_v) return false;
  hit.t = t;
  hit.normal = denom < 0.0 ? n : Eigen::Vector3d(-n);
  return true;
}

// Slab method (Kay & Kajiya 1986) in the box frame, where the faces are axis-aligned.
bool intersect(const Box& s, const Ray& ray, double t_min, double t_max, SurfaceHit& hit) {
  const Eigen::Vector3d o = s.R_world_box.transpose() * (ray.origin - s.centre);
  const Eigen::Vector3d d = s.R_world_box.transpose() * ray.direction;
  double t_enter = -std::numeric_limits<double>::infinity(), t_exit = std::numeric_limits<double>::infinity();
  int axis_enter = -1, axis_exit = -1;
  for (int i = 0; i < 3; ++i) {
    const double h = s.half_extent(i);
    if (d(i) == 0.0) {
      if (std::abs(o(i)) > h) return false;  // parallel to this slab and outside it
      continue;
    }
    double ta = (-h - o(i)) / d(i), tb = (h - o(i)) / d(i);
    if (ta > tb) std::swap(ta, tb);
    if (ta > t_enter) t_enter = ta, axis_enter = i;
    if (tb < t_exit) t_exit = tb, axis_exit = i;
  }
  if (t_enter > t_exit) return false;
  double t = t_enter;
  int axis = axis_enter;
  if (!(t > t_min) || axis < 0) t = t_exit, axis = axis_exit;  // origin inside: the exit face is hit
  if (!(t > t_min && t < t_max) || axis < 0) return false;
  Eigen::Vector3d n_box = Eigen::Vector3d::Zero();
  n_box(axis) = d(axis) > 0.0 ? -1.0 : 1.0;  // faces the ray on entry and on exit alike
  hit.t = t;
  hit.normal = s.R_world_box * n_box;
  return true;
}

// Mantle: the 2-D circle problem in the xy plane, solved from the point of closest approach
// (as for the sphere below: no cancellation between two large terms); then the two caps.
bool intersect(const Cylinder& s, const Ray& ray, double t_min, double t_max, SurfaceHit& hit) {
  const Eigen::Vector3d o = ray.origin - s.base_centre;
  const Eigen::Vector3d& d = ray.direction;
  const double r2 = s.radius * s.radius;
  double best = t_max;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 0.0) {
    const double tc = -(o.x() * d.x() + o.y() * d.y()) / a;
    const double px = o.x() + tc * d.x(), py = o.y() + tc * d.y();
    const double disc = r2 - (px * px + py * py);
    if (disc >= 0.0) {
      const double h = std::sqrt(disc / a);
      for (const double t : {tc - h, tc + h}) {
        const double z = o.z() + t * d.z();
        if (t > t_min && t < best && z >= 0.0 && z <= s.height) {
          best = t;
          normal = Eigen::Vector3d(o.x() + t * d.x(), o.y() + t * d.y(), 0.0) / s.radius;
          break;
        }
      }
    }
  }
  if (d.z() != 0.0) {
    for (const double zc : {0.0, s.height}) {
      const double t = (zc - o.z()) / d.z();
      if (!(t > t_min && t < best)) continue;
      const double x = o.x() + t * d.x(), y = o.y() + t * d.y();
      if (x * x + y * y <= r2) best = t, normal = Eigen::Vector3d::UnitZ();
    }
  }
  if (normal.isZero()) return false;
  hit.t = best;
  hit.normal = facing(normal, d);
  return true;
}

// Geometric form (Haines et al., "Precision improvements for ray/sphere intersection", Ray
// Tracing Gems 2019, ch. 7): the discriminant r^2 - |perpendicular|^2 avoids subtracting two
// squared distances of ~1e3 m^2 to find one of ~5e-3 m^2 (a 7 cm target 30 m away).
bool intersect(const Sphere& s, const Ray& ray, double t_min, double t_max, SurfaceHit& hit) {
  const Eigen::Vector3d l = ray.origin - s.centre;
  const double tc = -l.dot(ray.direction);
  const Eigen::Vector3d perp = l + tc * ray.direction;
  const double disc = s.radius * s.radius - perp.squaredNorm();
  if (disc < 0.0) return false;
  const double h = std::sqrt(disc);
  const double t = tc - h > t_min ? tc - h : tc + h;
  if (!(t > t_min && t < t_max)) return false;
  hit.t = t;
  hit.normal = facing((l + t * ray.direction) / s.radius, ray.direction);
  return true;
}

bool intersect(const Shape& shape, const Ray& ray, double t_min, double t_max, SurfaceHit& hit) {
  return std::visit([&](const auto& s) { return intersect(s, ray, t_min, t_max, hit); }, shape);
}

double distance_to_surface(const Rectangle& s, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = p - s.centre;
  const double du = std::max(std::abs(q.dot(s.axis_u)) - s.half_u, 0.0);
  const double dv = std::max(std::abs(q.dot(s.axis_v)) - s.half_v, 0.0);
  const double dn = q.dot(s.normal());
  return std::sqrt(du * du + dv * dv + dn * dn);
}

double distance_to_surface(const Box& s, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = (s.R_world_box.transpose() * (p - s.centre)).cwiseAbs() - s.half_extent;
  if ((q.array() > 0.0).any()) return q.cwiseMax(0.0).norm();  // outside: to the nearest face, edge or corner
  return -q.maxCoeff();                                          // inside: to the nearest face
}

double distance_to_surface(const Cylinder& s, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = p - s.base_centre;
  const double dr = std::hypot(q.x(), q.y()) - s.radius;       // > 0 outside the mantle
  const double dz = std::max(-q.z(), q.z() - s.height);        // > 0 beyond a cap
  if (dr > 0.0 || dz > 0.0) return std::hypot(std::max(dr, 0.0), std::max(dz, 0.0));
  return std::min(-dr, -dz);
}

double distance_to_surface(const Sphere& s, const Eigen::Vector3d& p) {
  return std::abs((p - s.centre).norm() - s.radius);
}

double distance_to_surface(const Shape& shape, const Eigen::Vector3d& p) {
  return std::visit([&](const auto& s) { return distance_to_surface(s, p); }, shape);
}

Eigen::AlignedBox3d bounds(const Shape& shape) {
  struct Bound {
    Eigen::AlignedBox3d operator()(const Rectangle& s) const {
      const Eigen::Vector3d e = s.half_u * s.axis_u.cwiseAbs() + s.half_v * s.axis_v.cwiseAbs();
      return {s.centre - e, s.centre + e};
    }
    Eigen::AlignedBox3d operator()(const Box& s) const {
      const Eigen::Vector3d e = s.R_world_box.cwiseAbs() * s.half_extent;
      return {s.centre - e, s.centre + e};
    }
    Eigen::AlignedBox3d operator()(const Cylinder& s) const {
      const Eigen::Vector3d e(s.radius, s.radius, 0.0);
      return {s.base_centre - e, s.base_centre + e + Eigen::Vector3d(0.0, 0.0, s.height)};
    }
    Eigen::AlignedBox3d operator()(const Sphere& s) const {
      const Eigen::Vector3d e = Eigen::Vector3d::Constant(s.radius);
      return {s.centre - e, s.centre + e};
    }
  };
  return std::visit(Bound{}, shape);
}

}  // namespace georeg::simulation
