// A small 3-vector for the physics kernels: no Eigen here, so nvcc sees plain code.
#pragma once

#include <cmath>

#include "dem/physics/hd.h"

namespace pdsim {

template <class T>
struct V3 {
  T x{0}, y{0}, z{0};

  PDSIM_HD V3() = default;
  PDSIM_HD V3(T x_, T y_, T z_) : x(x_), y(y_), z(z_) {}
  template <class U>
  PDSIM_HD explicit V3(const V3<U>& o)
      : x(static_cast<T>(o.x)), y(static_cast<T>(o.y)), z(static_cast<T>(o.z)) {}

  PDSIM_HD V3& operator+=(const V3& o) { x += o.x; y += o.y; z += o.z; return *this; }
  PDSIM_HD V3& operator-=(const V3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
  PDSIM_HD V3& operator*=(T s) { x *= s; y *= s; z *= s; return *this; }
};

template <class T> PDSIM_HD V3<T> operator+(V3<T> a, const V3<T>& b) { return a += b; }
template <class T> PDSIM_HD V3<T> operator-(V3<T> a, const V3<T>& b) { return a -= b; }
template <class T> PDSIM_HD V3<T> operator-(const V3<T>& a) { return {-a.x, -a.y, -a.z}; }
template <class T> PDSIM_HD V3<T> operator*(V3<T> a, T s) { return a *= s; }
template <class T> PDSIM_HD V3<T> operator*(T s, V3<T> a) { return a *= s; }
template <class T> PDSIM_HD T dot(const V3<T>& a, const V3<T>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
template <class T> PDSIM_HD V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class T> PDSIM_HD T norm2(const V3<T>& a) { return dot(a, a); }
template <class T> PDSIM_HD T norm(const V3<T>& a) { return std::sqrt(dot(a, a)); }

using V3d = V3<double>;

// A rotation matrix, row-major, body -> world: x_world = R x_body.
struct Mat3d {
  double m[3][3]{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  PDSIM_HD V3d apply(const V3d& v) const {
    return {m[0][0] * v.x + m[0][1] * v.y + m[0][2] * v.z,
            m[1][0] * v.x + m[1][1] * v.y + m[1][2] * v.z,
            m[2][0] * v.x + m[2][1] * v.y + m[2][2] * v.z};
  }
  PDSIM_HD V3d apply_transpose(const V3d& v) const {
    return {m[0][0] * v.x + m[1][0] * v.y + m[2][0] * v.z,
            m[0][1] * v.x + m[1][1] * v.y + m[2][1] * v.z,
            m[0][2] * v.x + m[1][2] * v.y + m[2][2] * v.z};
  }
};

}  // namespace pdsim
