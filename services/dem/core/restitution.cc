#include "dem/core/restitution.h"

#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "dem/scene/value_range.h"

namespace pdsim {
namespace {

// Dimensionless impact: x'' = -max(0, k(x) + c(x) x'), x(0) = 0, x'(0) = 1 (unit mass, speed and
// stiffness). Returns the rebound speed when the force vanishes during restitution (after that
// the particle flies freely) or when the overlap closes.
double rebound_speed(const std::function<double(double, double)>& force, double dt) {
  double x = 0.0, v = 1.0;
  auto accel = [&](double xx, double vv) { return xx > 0 ? -std::fmax(0.0, force(xx, vv)) : 0.0; };
  for (int i = 0; i < 100000000; ++i) {
    const double k1x = v, k1v = accel(x, v);
    const double k2x = v + 0.5 * dt * k1v, k2v = accel(x + 0.5 * dt * k1x, v + 0.5 * dt * k1v);
    const double k3x = v + 0.5 * dt * k2v, k3v = accel(x + 0.5 * dt * k2x, v + 0.5 * dt * k2v);
    const double k4x = v + dt * k3v, k4v = accel(x + dt * k3x, v + dt * k3v);
    x += dt / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (v < 0 && (x <= 0 || force(x, v) <= 0)) return -v;
  }
  return -v;
}

// The bracket doubles from `hi` until it holds e; e = 0.001, the lowest the validator lets
// through, needs 4 doublings (zeta 15.7, g 35). Beyond ~2^20 the integration's step no longer
// resolves the contact and e stops falling, so the doubling would never end.
constexpr int kMaxDoublings = 20;

double bisect_damping(double e, const std::function<double(double)>& restitution, double hi) {
  if (e >= 1.0) return 0.0;
  double lo = 0.0;
  for (int doublings = 0; restitution(hi) > e; ++doublings, hi *= 2) {
    if (doublings == kMaxDoublings)
      throw std::domain_error("no damping up to " + number_text(hi) +
                              " (dimensionless) delivers restitution " + number_text(e) +
                              "; give a restitution >= 0.001");
  }
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (lo + hi);
    (restitution(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double lsd_restitution(double zeta) {
  return rebound_speed([zeta](double x, double v) { return x + 2 * zeta * v; }, 2e-4);
}

double hertz_restitution(double g) {
  return rebound_speed(
      [g](double x, double v) { return x * std::sqrt(x) + g * std::sqrt(std::sqrt(x)) * v; },
      2e-4);
}

double lsd_damping_for_restitution(double e) { return bisect_damping(e, lsd_restitution, 1.0); }
double hertz_damping_for_restitution(double e) {
  return bisect_damping(e, hertz_restitution, 2.0);
}

double lsd_closed_form_zeta(double e) {
  const double l = std::log(e);
  return -l / std::sqrt(M_PI * M_PI + l * l);
}

double edem_closed_form_g(double e) { return std::sqrt(5.0) * lsd_closed_form_zeta(e); }

}  // namespace pdsim
