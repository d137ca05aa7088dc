// Volume, containment and bounding box of the analytic cavity shapes of scene.proto, in the
// body frame. Used to validate a scene before any solver state exists (explicit particles
// inside their cavity, random packings that can fit).
#pragma once

#include "scene.pb.h"

namespace pdsim {

// Inner volume in m^3: pi R^2 L (cylinder), 8 hx hy hz (box), 4/3 pi R^3 (sphere), +infinity
// for a plane (a half-space), 0 when no shape is set.
double cavity_volume(const Cavity& cavity);

// True when p (body frame, m) lies inside the cavity with at least `margin` m of clearance to
// every wall (plane: on the side the normal points to). Axes and normals need not be unit
// vectors; a zero axis or normal, or no shape, contains nothing.
bool cavity_contains(const Cavity& cavity, const Vec3& p, double margin);

// Axis-aligned bounding box of the cavity's inside in the body frame, m. A plane is unbounded
// (+-infinity) except on the side its normal closes when it is along a body axis; a zero axis
// or normal gives the whole space; no shape gives an empty box (lo = +inf, hi = -inf).
void cavity_bounds(const Cavity& cavity, Vec3* lo, Vec3* hi);

}  // namespace pdsim
