#include "dem/core/cavity_model.h"

#include <algorithm>
#include <cmath>

#include "dem/scene/cavity_geometry.h"

namespace pdsim {

V3d to_v3(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

V3d unit(const V3d& v) {
  const double n = norm(v);
  return n > 0 ? v * (1.0 / n) : v;
}

int CavitySet::index(const std::string& name) const {
  for (size_t i = 0; i < cavities.size(); ++i)
    if (cavities[i].name == name) return static_cast<int>(i);
  return -1;
}

double CavitySet::clearance(int cavity, const V3d& p) const {
  const CavityModel& c = cavities[cavity];
  double d = std::numeric_limits<double>::infinity();
  V3d n;
  for (int s = c.first_surface; s < c.first_surface + c.surface_count; ++s)
    d = std::min(d, surface_distance(surfaces[s], p, &n));
  return d;
}

namespace cavity_detail {
namespace {

WallSurface<double> plane(const V3d& point, const V3d& normal) {
  return {SurfaceKind::kPlane, point, unit(normal), 0.0};
}

void add_box(const BoxWall& b, std::vector<WallSurface<double>>* out) {
  const V3d c = to_v3(b.center()), h = to_v3(b.half_extents());
  const V3d axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const double half[3] = {h.x, h.y, h.z};
  for (int a = 0; a < 3; ++a) {
    out->push_back(plane(c - axes[a] * half[a], axes[a]));
    out->push_back(plane(c + axes[a] * half[a], -axes[a]));
  }
}

void add_cylinder(const CylinderWall& cyl, std::vector<WallSurface<double>>* out) {
  const V3d c = to_v3(cyl.center()), a = unit(to_v3(cyl.axis()));
  const double half = 0.5 * cyl.length(), r = cyl.radius();
  out->push_back({SurfaceKind::kCylinderInside, c, a, r});
  out->push_back(plane(c - a * half, a));
  out->push_back(plane(c + a * half, -a));
}

}  // namespace

void add_shape(const Cavity& cavity, CavityModel* m, std::vector<WallSurface<double>>* out) {
  Vec3 lo, hi;
  cavity_bounds(cavity, &lo, &hi);
  m->lo = to_v3(lo);
  m->hi = to_v3(hi);
  switch (cavity.shape_case()) {
    case Cavity::kBox: add_box(cavity.box(), out); break;
    case Cavity::kCylinder: add_cylinder(cavity.cylinder(), out); break;
    case Cavity::kSphere: {
      const V3d c = to_v3(cavity.sphere().center());
      const double r = cavity.sphere().radius();
      out->push_back({SurfaceKind::kSphereInside, c, V3d{0, 0, 1}, r});
      break;
    }
    case Cavity::kPlane:
    default:
      out->push_back(plane(to_v3(cavity.plane().point()), to_v3(cavity.plane().normal())));
      m->bounded = false;
      break;
  }
}

}  // namespace cavity_detail
}  // namespace pdsim
