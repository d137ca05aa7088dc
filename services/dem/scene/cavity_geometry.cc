#include "dem/scene/cavity_geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace pdsim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Points placed exactly at the clearance limit (a grain touching the wall) must count as
// inside despite rounding in the subtraction; 1e-12 m is far below any grain size.
constexpr double kTolerance = 1e-12;

struct Point {
  double x, y, z;
};

Point point(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Point operator-(const Point& a, const Point& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Point operator*(const Point& a, double s) { return {a.x * s, a.y * s, a.z * s}; }
double dot(const Point& a, const Point& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
double norm(const Point& a) { return std::sqrt(dot(a, a)); }

// The unit vector along v, or false for a zero (or non-finite) vector.
bool unit(const Vec3& v, Point* u) {
  const Point p = point(v);
  const double n = norm(p);
  if (!(n > 0) || !std::isfinite(n)) return false;
  *u = p * (1 / n);
  return true;
}

void set(Vec3* v, double x, double y, double z) {
  v->set_x(x);
  v->set_y(y);
  v->set_z(z);
}

void set_around(const Point& c, const Point& half, Vec3* lo, Vec3* hi) {
  set(lo, c.x - half.x, c.y - half.y, c.z - half.z);
  set(hi, c.x + half.x, c.y + half.y, c.z + half.z);
}

bool plane_contains(const PlaneWall& w, const Point& p, double margin) {
  Point n;
  if (!unit(w.normal(), &n)) return false;
  return dot(p - point(w.point()), n) >= margin - kTolerance;
}

bool cylinder_contains(const CylinderWall& w, const Point& p, double margin) {
  Point a;
  if (!unit(w.axis(), &a)) return false;
  const Point d = p - point(w.center());
  const double axial = dot(d, a);
  const double radial = norm(d - a * axial);
  return std::abs(axial) <= 0.5 * w.length() - margin + kTolerance &&
         radial <= w.radius() - margin + kTolerance;
}

bool box_contains(const BoxWall& w, const Point& p, double margin) {
  const Point d = p - point(w.center());
  const Point h = point(w.half_extents());
  return std::abs(d.x) <= h.x - margin + kTolerance && std::abs(d.y) <= h.y - margin + kTolerance &&
         std::abs(d.z) <= h.z - margin + kTolerance;
}

bool sphere_contains(const SphereWall& w, const Point& p, double margin) {
  return norm(p - point(w.center())) <= w.radius() - margin + kTolerance;
}

// A closed cylinder's box: the axis segment's extent plus the end disks' extent,
// R sqrt(1 - a_i^2) along body axis i.
void cylinder_bounds(const CylinderWall& w, Vec3* lo, Vec3* hi) {
  Point a;
  if (!unit(w.axis(), &a)) {
    set(lo, -kInf, -kInf, -kInf);
    set(hi, kInf, kInf, kInf);
    return;
  }
  const double h = 0.5 * w.length();
  const double r = w.radius();
  auto extent = [&](double ai) {
    return h * std::abs(ai) + r * std::sqrt(std::max(0.0, 1 - ai * ai));
  };
  set_around(point(w.center()), {extent(a.x), extent(a.y), extent(a.z)}, lo, hi);
}

// A half-space is bounded only when its normal is a body axis: n = +e_i closes lo_i.
void plane_bounds(const PlaneWall& w, Vec3* lo, Vec3* hi) {
  set(lo, -kInf, -kInf, -kInf);
  set(hi, kInf, kInf, kInf);
  Point n;
  if (!unit(w.normal(), &n)) return;
  const Point p = point(w.point());
  if (n.x == 1) lo->set_x(p.x);
  if (n.x == -1) hi->set_x(p.x);
  if (n.y == 1) lo->set_y(p.y);
  if (n.y == -1) hi->set_y(p.y);
  if (n.z == 1) lo->set_z(p.z);
  if (n.z == -1) hi->set_z(p.z);
}

}  // namespace

double cavity_volume(const Cavity& cavity) {
  switch (cavity.shape_case()) {
    case Cavity::kPlane:
      return kInf;
    case Cavity::kCylinder:
      return kPi * cavity.cylinder().radius() * cavity.cylinder().radius() *
             cavity.cylinder().length();
    case Cavity::kBox: {
      const Vec3& h = cavity.box().half_extents();
      return 8 * h.x() * h.y() * h.z();
    }
    case Cavity::kSphere: {
      const double r = cavity.sphere().radius();
      return 4.0 / 3.0 * kPi * r * r * r;
    }
    case Cavity::SHAPE_NOT_SET:
      break;
  }
  return 0;
}

bool cavity_contains(const Cavity& cavity, const Vec3& p, double margin) {
  const Point q = point(p);
  switch (cavity.shape_case()) {
    case Cavity::kPlane:
      return plane_contains(cavity.plane(), q, margin);
    case Cavity::kCylinder:
      return cylinder_contains(cavity.cylinder(), q, margin);
    case Cavity::kBox:
      return box_contains(cavity.box(), q, margin);
    case Cavity::kSphere:
      return sphere_contains(cavity.sphere(), q, margin);
    case Cavity::SHAPE_NOT_SET:
      break;
  }
  return false;
}

void cavity_bounds(const Cavity& cavity, Vec3* lo, Vec3* hi) {
  switch (cavity.shape_case()) {
    case Cavity::kPlane:
      plane_bounds(cavity.plane(), lo, hi);
      return;
    case Cavity::kCylinder:
      cylinder_bounds(cavity.cylinder(), lo, hi);
      return;
    case Cavity::kBox:
      set_around(point(cavity.box().center()), point(cavity.box().half_extents()), lo, hi);
      return;
    case Cavity::kSphere: {
      const double r = cavity.sphere().radius();
      set_around(point(cavity.sphere().center()), {r, r, r}, lo, hi);
      return;
    }
    case Cavity::SHAPE_NOT_SET:
      break;
  }
  set(lo, kInf, kInf, kInf);
  set(hi, -kInf, -kInf, -kInf);
}

}  // namespace pdsim
