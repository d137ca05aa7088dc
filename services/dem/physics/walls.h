// Analytic wall surfaces in the body frame. A cavity is a handful of surfaces (a box is six
// planes, a closed cylinder a side and two caps); each surface is a separate contact partner.
#pragma once

#include <cmath>

#include "dem/physics/vec3.h"

namespace pdsim {

enum class SurfaceKind : int { kPlane = 0, kCylinderInside = 1, kSphereInside = 2 };

template <class T>
struct WallSurface {
  SurfaceKind kind = SurfaceKind::kPlane;
  V3<T> origin;     // plane: a point on it; cylinder/sphere: the centre
  V3<T> direction;  // plane: unit normal towards the particles; cylinder: unit axis
  T radius = 0;     // cylinder/sphere: inner radius
};

// Distance from the point p to the surface, positive on the particles' side, and the unit
// normal from the surface towards p.
template <class T>
PDSIM_HD T surface_distance(const WallSurface<T>& w, const V3<T>& p, V3<T>* normal) {
  const V3<T> d = p - w.origin;
  if (w.kind == SurfaceKind::kPlane) {
    *normal = w.direction;
    return dot(d, w.direction);
  }
  V3<T> radial = d;
  if (w.kind == SurfaceKind::kCylinderInside) radial = d - w.direction * dot(d, w.direction);
  const T rho = norm(radial);
  // On the axis every direction is as good; take one that stays stable.
  *normal = rho > T(0) ? radial * (T(-1) / rho) : V3<T>{T(0), T(0), T(1)};
  return w.radius - rho;
}

}  // namespace pdsim
