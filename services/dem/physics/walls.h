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

// Distance to the surface of the point `d` away from its origin, positive on the particles'
// side, and the unit normal from the surface towards the point.
template <class T>
PDSIM_HD T offset_distance(const WallSurface<T>& w, const V3<T>& d, V3<T>* normal) {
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

// Distance from the point p to the surface (offset_distance).
template <class T>
PDSIM_HD T surface_distance(const WallSurface<T>& w, const V3<T>& p, V3<T>* normal) {
  return offset_distance(w, p - w.origin, normal);
}

// The same for the point p + low, a float position and what its rounding left out
// (compensated.h). The offset from the surface's origin is taken before the low part is added:
// the distance then resolves to a float's precision at the offset (5e-10 m at 4 mm), not at the
// position (7e-9 m at 60 mm), and a contact's overlap moves smoothly instead of in whole steps.
template <class T>
PDSIM_HD T surface_distance(const WallSurface<T>& w, const V3<T>& p, const V3<T>& low, V3<T>* normal) {
  return offset_distance(w, (p - w.origin) + low, normal);
}

}  // namespace pdsim
