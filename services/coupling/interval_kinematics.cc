#include "coupling/interval_kinematics.h"

#include <algorithm>
#include <cmath>

#include "dem/core/cavity_model.h"
#include "dem/core/motion.h"

namespace pdsim {

std::string scheme_name(CouplingSchemeKind scheme) {
  return scheme == CouplingSchemeKind::kParallel ? "parallel" : "serial";
}

Mat3d multiply(const Mat3d& a, const Mat3d& b) {
  Mat3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      r.m[i][j] = 0;
      for (int k = 0; k < 3; ++k) r.m[i][j] += a.m[i][k] * b.m[k][j];
    }
  return r;
}

Mat3d transpose(const Mat3d& a) {
  Mat3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = a.m[j][i];
  return r;
}

Mat3d rotation_from_vector(const V3d& phi) {
  const double angle = norm(phi);
  if (angle == 0) return Mat3d{};
  return axis_angle(phi * (1 / angle), angle);
}

V3d rotation_vector(const Mat3d& r) {
  const double c = std::clamp(0.5 * (r.m[0][0] + r.m[1][1] + r.m[2][2] - 1), -1.0, 1.0);
  const double angle = std::acos(c);
  const V3d skew{r.m[2][1] - r.m[1][2], r.m[0][2] - r.m[2][0], r.m[1][0] - r.m[0][1]};
  // Small angles: R - R^T = 2 sin(angle) [axis]x, and angle / sin(angle) -> 1.
  const double s = std::sin(angle);
  return skew * (s > 1e-12 ? 0.5 * angle / s : 0.5);
}

IntervalKinematics IntervalKinematics::interpolated(const KinematicsSample& a, const KinematicsSample& b) {
  return IntervalKinematics(Mode::kInterpolate, a, b, b.time);
}

IntervalKinematics IntervalKinematics::extrapolated(const KinematicsSample& a, double end_time) {
  return IntervalKinematics(Mode::kExtrapolate, a, {}, end_time);
}

IntervalKinematics IntervalKinematics::frozen(const KinematicsSample& a) {
  return IntervalKinematics(Mode::kFrozen, a, {}, a.time);
}

namespace {

// Cubic Hermite of a value with end slopes over [0, h] at s = tau / h: value and rate.
struct Hermite {
  double h00, h10, h01, h11;     // basis for the value
  double d00, d10, d01, d11;     // their derivatives with respect to tau
  Hermite(double s, double h) {
    const double s2 = s * s, s3 = s2 * s;
    h00 = 2 * s3 - 3 * s2 + 1;  h10 = (s3 - 2 * s2 + s) * h;
    h01 = -2 * s3 + 3 * s2;     h11 = (s3 - s2) * h;
    d00 = (6 * s2 - 6 * s) / h; d10 = 3 * s2 - 4 * s + 1;
    d01 = (-6 * s2 + 6 * s) / h; d11 = 3 * s2 - 2 * s;
  }
  V3d value(const V3d& pa, const V3d& va, const V3d& pb, const V3d& vb) const {
    return pa * h00 + va * h10 + pb * h01 + vb * h11;
  }
  V3d rate(const V3d& pa, const V3d& va, const V3d& pb, const V3d& vb) const {
    return pa * d00 + va * d10 + pb * d01 + vb * d11;
  }
};

BodyKinematics interpolate(const BodyKinematics& a, const BodyKinematics& b, double tau, double h) {
  const double s = tau / h;
  const Hermite H(s, h);
  BodyKinematics k;
  k.position = H.value(a.position, a.velocity, b.position, b.velocity);
  k.velocity = H.rate(a.position, a.velocity, b.position, b.velocity);
  k.acceleration = a.acceleration * (1 - s) + b.acceleration * s;
  const V3d zero{}, turn = rotation_vector(multiply(b.rotation, transpose(a.rotation)));
  k.rotation = multiply(rotation_from_vector(H.value(zero, a.omega, turn, b.omega)), a.rotation);
  k.omega = H.rate(zero, a.omega, turn, b.omega);
  k.alpha = a.alpha * (1 - s) + b.alpha * s;
  return k;
}

BodyKinematics extrapolate(const BodyKinematics& a, double tau) {
  BodyKinematics k = a;
  k.position = a.position + a.velocity * tau + a.acceleration * (0.5 * tau * tau);
  k.velocity = a.velocity + a.acceleration * tau;
  k.rotation = multiply(rotation_from_vector(a.omega * tau + a.alpha * (0.5 * tau * tau)), a.rotation);
  k.omega = a.omega + a.alpha * tau;
  return k;
}

}  // namespace

BodyKinematics IntervalKinematics::at(int body, double t) const {
  const BodyKinematics& a = start_.bodies.at(static_cast<size_t>(body));
  const double tau = t - start_.time;
  switch (mode_) {
    case Mode::kInterpolate:
      return interpolate(a, end_.bodies.at(static_cast<size_t>(body)), tau, end_.time - start_.time);
    case Mode::kExtrapolate:
      return extrapolate(a, tau);
    case Mode::kFrozen:
      break;
  }
  return a;
}

}  // namespace pdsim
