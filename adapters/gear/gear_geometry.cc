#include "adapters/gear/gear_geometry.h"

#include <cmath>

namespace pdsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

WheelGeometry wheel(const GearModel& m, const SpurGear& g, bool pinion, double alpha,
                    double density) {
  WheelGeometry w;
  w.name = wheel_name(g, pinion);
  w.teeth = g.teeth();
  w.pitch_radius = 0.5 * m.module() * g.teeth();
  w.base_radius = w.pitch_radius * std::cos(alpha);
  w.tip_radius = w.pitch_radius + m.module();
  w.root_radius = w.pitch_radius - 1.25 * m.module();
  for (int k = 0; k < g.holes_size(); ++k)
    for (const HoleSite& h : hole_sites(g.holes(k), k)) w.holes.push_back(h);
  // A disk of pitch radius: the teeth add about what the tooth spaces take away.
  const double b = m.face_width(), r = w.pitch_radius;
  double mass = density * kPi * r * r * b, inertia = 0.5 * mass * r * r;
  for (const HoleSite& h : w.holes) {
    const double mh = density * kPi * h.radius * h.radius * b;
    mass -= mh;
    inertia -= mh * (0.5 * h.radius * h.radius + h.center.x * h.center.x + h.center.y * h.center.y);
  }
  w.mass = g.mass() > 0 ? g.mass() : mass;
  w.inertia = g.inertia() > 0 ? g.inertia() : inertia;
  return w;
}

}  // namespace

std::string wheel_name(const SpurGear& wheel, bool pinion) {
  if (!wheel.name().empty()) return wheel.name();
  return pinion ? "pinion" : "gear";
}

std::vector<HoleSite> hole_sites(const GearHoles& holes, int group) {
  std::vector<double> angles(holes.angles().begin(), holes.angles().end());
  if (angles.empty())
    for (unsigned k = 0; k < holes.count(); ++k)
      angles.push_back(holes.first_angle() + 2 * kPi * k / holes.count());
  std::vector<HoleSite> sites;
  for (double a : angles)
    sites.push_back({{holes.distance() * std::cos(a), holes.distance() * std::sin(a), 0},
                     holes.radius(),
                     group});
  return sites;
}

double full_depth_contact_ratio(double module, double alpha, unsigned z1, unsigned z2) {
  const double r1 = 0.5 * module * z1, r2 = 0.5 * module * z2;
  const double rb1 = r1 * std::cos(alpha), rb2 = r2 * std::cos(alpha);
  const double ra1 = r1 + module, ra2 = r2 + module;
  // Length of the path of contact over the base pitch.
  const double path = std::sqrt(ra1 * ra1 - rb1 * rb1) + std::sqrt(ra2 * ra2 - rb2 * rb2) -
                      (r1 + r2) * std::sin(alpha);
  return path / (kPi * module * std::cos(alpha));
}

PairGeometry pair_geometry(const GearModel& m) {
  PairGeometry p;
  p.module = m.module();
  p.pressure_angle = m.pressure_angle() > 0 ? m.pressure_angle() : kDefaultPressureAngle;
  p.face_width = m.face_width();
  p.density = m.density() > 0 ? m.density() : kDefaultGearDensity;
  p.pinion = wheel(m, m.pinion(), true, p.pressure_angle, p.density);
  p.gear = wheel(m, m.gear(), false, p.pressure_angle, p.density);
  p.centre_distance = p.pinion.pitch_radius + p.gear.pitch_radius;
  p.contact_ratio = m.mesh().contact_ratio() > 0
                        ? m.mesh().contact_ratio()
                        : full_depth_contact_ratio(m.module(), p.pressure_angle, m.pinion().teeth(),
                                                   m.gear().teeth());
  // The pinion turns counter-clockwise: its base-circle tangent point moves along this line.
  p.line_of_action = {std::sin(p.pressure_angle), std::cos(p.pressure_angle), 0};
  p.gear_centre = {p.centre_distance, 0, 0};
  return p;
}

}  // namespace pdsim
