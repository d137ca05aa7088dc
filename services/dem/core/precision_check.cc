#include "dem/core/precision_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "dem/core/format.h"

namespace pdsim {
namespace {

constexpr double kG = 9.81;  // m/s^2, only to state the field in g

// Spacing of floats at |x|: what a float coordinate of that size resolves.
double float_ulp(double x) {
  const float f = static_cast<float>(std::fabs(x));
  return static_cast<double>(std::nextafter(f, std::numeric_limits<float>::infinity()) - f);
}

// The cavity's largest |coordinate| and its farthest distance from the body's spin axis: its
// bounding box, or for a half-space (unbounded) the grains in it.
void cavity_extent(const SceneSetup& s, int c, const V3d& axis, double* coordinate, double* rho) {
  const CavityModel& cav = s.cavities.cavities[c];
  auto take = [&](const V3d& p) {
    *coordinate = std::max({*coordinate, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
    *rho = std::max(*rho, norm(p - axis * dot(p, axis)));
  };
  if (cav.bounded) {
    for (int k = 0; k < 8; ++k)
      take(V3d{k & 1 ? cav.hi.x : cav.lo.x, k & 2 ? cav.hi.y : cav.lo.y, k & 4 ? cav.hi.z : cav.lo.z});
  } else {
    for (const ParticleInit& p : s.particles)
      if (p.cavity == c) take(p.position);
  }
}

struct Overlap {
  double delta = std::numeric_limits<double>::infinity();
  std::string kind;
  void consider(double d, const std::string& what) {
    if (d > 0 && d < delta) {
      delta = d;
      kind = what;
    }
  }
};

// A grain of mass m pressed by the field a (force m a) and an elastic impact at v, on the pair
// (a, b) of effective radius r_eff and mass m_eff.
void pair_overlaps(const SceneSetup& s, int a, int b, double m, double r_eff, double m_eff,
                   double field, Overlap* out) {
  const PairLaw<double>& law = s.table.law(a, b);
  const double v = s.time_step.characteristic_speed;
  const std::string pair = s.table.name(a) + (s.table.is_rigid(b) ? " on the wall" : " on " + s.table.name(b));
  const bool hertz = s.table.config().normal == NormalLaw::kHertz;
  if (field > 0) {
    const double rest = hertz ? std::pow(3 * m * field / (4 * law.e_star * std::sqrt(r_eff)), 2.0 / 3)
                              : m * field / law.kn;
    out->consider(rest, strf("%s resting under %.3g g", pair.c_str(), field / kG));
  }
  const double impact = hertz ? std::pow(15 * m_eff * v * v / (16 * law.e_star * std::sqrt(r_eff)), 0.4)
                              : v * std::sqrt(m_eff / law.kn);
  out->consider(impact, strf("%s, impact at %.3g m/s", pair.c_str(), v));
}

}  // namespace

PrecisionCheck check_float_resolution(const SceneSetup& s) {
  // The smallest grain of each material in each cavity has the smallest overlaps.
  std::map<std::pair<int, int>, double> smallest;  // (cavity, material) -> radius
  for (const ParticleInit& p : s.particles) {
    auto it = smallest.find({p.cavity, p.material});
    if (it == smallest.end() || p.radius < it->second) smallest[{p.cavity, p.material}] = p.radius;
  }
  PrecisionCheck worst;
  for (const auto& [key, r] : smallest) {
    const auto [c, material] = key;
    const CavityModel& cav = s.cavities.cavities[c];
    const Motion& motion = s.scene.body(cav.body).motion();
    const V3d axis = motion.spin_size() > 0 ? unit(to_v3(motion.spin(0).axis())) : V3d{0, 0, 1};
    const double rate = motion.spin_size() > 0 ? motion.spin(0).rate() : 0;
    double coordinate = 0, rho = 0;
    cavity_extent(s, c, axis, &coordinate, &rho);
    const double field = norm(s.gravity) + rate * rate * rho;
    const double m = s.table.material(material).density() * 4.0 / 3.0 * M_PI * r * r * r;
    Overlap o;
    pair_overlaps(s, material, cav.wall_material, m, r, m, field, &o);
    pair_overlaps(s, material, material, m, r / 2, m / 2, field, &o);
    const double resolution = float_ulp(coordinate);
    if (std::isfinite(o.delta) && resolution / o.delta > worst.ratio) {
      const V3d half = cav.bounded ? (cav.hi - cav.lo) * 0.5 : V3d{};
      worst = {resolution, o.delta, o.kind, cav.name, coordinate, resolution / o.delta,
               std::max({half.x, half.y, half.z}), rate != 0};
    }
  }
  return worst;
}

std::string float_resolution_warning(const PrecisionCheck& c) {
  if (!(c.ratio > kFloatResolutionLimit)) return "";
  // A float at |x| <= 2^k resolves at most 2^(k-23): the ratio is within the limit while the
  // cavity stays within `within` of the origin, if it fits there at all.
  const double within = kFloatResolutionLimit * c.overlap * std::pow(2.0, 23);
  const std::string move =
      c.spins ? " (the body spins about an axis through its origin: the cavity cannot move)"
      : within > c.half_size
          ? strf(", or place the cavity within %.3g m of the body origin",
                 within)
          : strf(" (no placement helps: the cavity's half size %.3g m is past the %.3g m where "
                 "float would resolve it)",
                 c.half_size, within);
  return strf(
      "precision FLOAT: cavity `%s` reaches %.3g m from its body's origin, where a float position "
      "resolves %.3g m, %.3g times the smallest overlap that matters there (%.3g m, %s; the limit "
      "is %g). Float then cannot split the tangential loss between damping and sliding (measured "
      "7.8%% off at 0.76 times, 33%% at 3.4)%s. Fix: run in double (`precision: DOUBLE`)%s",
      c.cavity.c_str(), c.coordinate, c.resolution, c.ratio, c.overlap, c.overlap_kind.c_str(),
      kFloatResolutionLimit,
      c.ratio > kFloatResolutionFailLimit
          ? strf(", and past %g times not the normal damping and the ledger either (12%% off at "
                 "14.5, 87%% at 46)",
                 kFloatResolutionFailLimit)
                .c_str()
          : "",
      move.c_str());
}

std::string precision_warning(const ParticleSolver& solver) {
  if (solver.precision_name() != "float") return "";
  return float_resolution_warning(check_float_resolution(solver.setup()));
}

}  // namespace pdsim
