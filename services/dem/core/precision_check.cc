#include "dem/core/precision_check.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <vector>

#include "dem/core/format.h"
#include "dem/core/law_setup.h"

namespace pdsim {
namespace {

constexpr double kG = 9.81;  // m/s^2, only to state the field in g

// Spacing of floats at |x|: what a float coordinate of that size resolves.
double float_ulp(double x) {
  const float f = static_cast<float>(std::fabs(x));
  return static_cast<double>(std::nextafter(f, std::numeric_limits<float>::infinity()) - f);
}

// The cavity's corners (its bounding box), or for a half-space (unbounded) its grains: where a
// grain's offset from a wall's origin is largest.
std::vector<V3d> cavity_points(const SceneSetup& s, int c) {
  const CavityModel& cav = s.cavities.cavities[c];
  std::vector<V3d> points;
  if (cav.bounded) {
    for (int k = 0; k < 8; ++k)
      points.push_back(V3d{k & 1 ? cav.hi.x : cav.lo.x, k & 2 ? cav.hi.y : cav.lo.y, k & 4 ? cav.hi.z : cav.lo.z});
  } else {
    for (const ParticleInit& p : s.particles)
      if (p.cavity == c) points.push_back(p.position);
  }
  return points;
}

// The largest offset from one of the cavity's walls' origins that enters a grain's distance to
// the wall (walls.h): a plane's components off its normal's axis (an axis-aligned plane has none:
// its offset along the normal is the grain's own size, `reach`), a cylinder's across its axis, a
// sphere's all. A float offset of that size resolves the distance to its spacing.
double wall_offset(const SceneSetup& s, int c, double reach) {
  const CavityModel& cav = s.cavities.cavities[c];
  double offset = reach;
  for (const V3d& p : cavity_points(s, c))
    for (int w = cav.first_surface; w < cav.first_surface + cav.surface_count; ++w) {
      const WallSurface<double>& wall = s.cavities.surfaces[w];
      const V3d d = p - wall.origin;
      const double part[3] = {d.x, d.y, d.z}, dir[3] = {wall.direction.x, wall.direction.y, wall.direction.z};
      for (int k = 0; k < 3; ++k) {
        const bool enters = wall.kind == SurfaceKind::kPlane            ? dir[k] != 0 && std::fabs(dir[k]) < 1
                            : wall.kind == SurfaceKind::kCylinderInside ? std::fabs(dir[k]) < 1
                                                                        : true;
        if (enters) offset = std::max(offset, std::fabs(part[k]));
      }
    }
  return offset;
}

// The cavity's farthest distance from the spin axis.
double axis_distance(const SceneSetup& s, int c, const V3d& axis) {
  double rho = 0;
  for (const V3d& p : cavity_points(s, c)) rho = std::max(rho, norm(p - axis * dot(p, axis)));
  return rho;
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
  const NormalLaw normal = s.table.config().normal;
  if (field > 0) {
    const double rest = resting_overlap(normal, law, r_eff, m, field);
    out->consider(rest, strf("%s resting under %.3g g", pair.c_str(), field / kG));
  }
  const double impact = impact_overlap(normal, law, r_eff, m_eff, v);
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
    const double field = norm(s.gravity) + rate * rate * axis_distance(s, c, axis);
    const double m = s.table.material(material).density() * 4.0 / 3.0 * M_PI * r * r * r;
    Overlap o;
    pair_overlaps(s, material, cav.wall_material, m, r, m, field, &o);
    pair_overlaps(s, material, material, m, r / 2, m / 2, field, &o);
    const double span = wall_offset(s, c, 2 * r), resolution = float_ulp(span);
    if (std::isfinite(o.delta) && resolution / o.delta > worst.ratio)
      worst = {resolution, o.delta, o.kind, cav.name, span, resolution / o.delta};
  }
  return worst;
}

std::string float_resolution_warning(const PrecisionCheck& c) {
  if (!(c.ratio > kFloatResolutionLimit)) return "";
  return strf(
      "precision FLOAT: in cavity `%s` a grain's distance to its walls is taken from offsets of up "
      "to %.3g m, where float resolves %.3g m, %.3g times the smallest overlap that matters there (%.3g m, "
      "%s; the limit is %g). Float then cannot split the tangential loss between damping and "
      "sliding (measured 6-10%% off at 0.36)%s. Fix: run in double (`precision: DOUBLE`)",
      c.cavity.c_str(), c.span, c.resolution, c.ratio, c.overlap, c.overlap_kind.c_str(),
      kFloatResolutionLimit,
      c.ratio > kFloatResolutionFailLimit
          ? strf(", and past %g times not the normal damping and the ledger either",
                 kFloatResolutionFailLimit)
                .c_str()
          : "");
}

std::string precision_warning(const ParticleSolver& solver) {
  if (solver.precision_name() != "float") return "";
  return float_resolution_warning(check_float_resolution(solver.setup()));
}

}  // namespace pdsim
