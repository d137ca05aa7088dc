#include "dem/core/time_step.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

#include "dem/core/format.h"
#include "dem/core/law_setup.h"
#include "dem/physics/contact.h"
#include "dem/scene/scene_io.h"
#include "dem/scene/value_range.h"

namespace pdsim {

double contact_duration(const ContactTable& table, int a, int b, double r_eff, double m_eff,
                        double v) {
  return contact_duration(table.config().normal, table.law(a, b), r_eff, m_eff, v);
}

double damping_time(const ContactTable& table, int a, int b, double r_eff, double m_eff, double v,
                    std::string* which) {
  const PairLaw<double>& law = table.law(a, b);
  const ContactConfig& cfg = table.config();
  // Damping may grow with the overlap (Hertz: as delta^1/4): taken at the deepest overlap of an
  // elastic impact at v.
  const double delta = impact_overlap(cfg.normal, law, r_eff, m_eff, v);
  const double c_n = normal_damping_coefficient(cfg.normal, law, delta, m_eff, r_eff);
  double t = c_n > 0 ? m_eff / c_n : std::numeric_limits<double>::infinity();
  *which = "normal";
  // A law with a spring has its damping c_t beside the normal one.
  if (keeps_history(cfg.tangential) && law.mu > 0) {
    double kt = 0, ct = 0;
    tangential_coefficients(cfg.normal, law, delta, m_eff, r_eff, &kt, &ct);
    // Sliding at the contact point moves and spins both grains: 1/m_t = 7/2 (1/m_i + 1/m_j).
    if (ct > 0 && 2.0 / 7.0 * m_eff / ct < t) {
      t = 2.0 / 7.0 * m_eff / ct;
      *which = "tangential";
    }
  }
  return t;
}

namespace {

struct Grain {
  double radius;
  double mass;
};

double rayleigh_time(const Material& m, double radius, double young_scale) {
  const double g = young_scale * m.youngs_modulus() / (2 * (1 + m.poisson_ratio()));
  return M_PI * radius * std::sqrt(m.density() / g) / (0.1631 * m.poisson_ratio() + 0.8766);
}

double characteristic_speed(const Scene& scene, const CavitySet& cavities,
                            const std::vector<ParticleInit>& particles, const PrescribedMotion& motion) {
  if (scene.time_step().characteristic_speed() > 0) return scene.time_step().characteristic_speed();
  double v = 1e-3;
  const double g = norm(to_v3(scene.gravity()));
  for (const ParticleInit& p : particles) v = std::max(v, norm(p.velocity));
  for (size_t c = 0; c < cavities.cavities.size(); ++c) {
    const CavityModel& cav = cavities.cavities[c];
    double extent = cav.bounded ? norm(cav.hi - cav.lo) : 0.0;
    if (!cav.bounded)
      for (const ParticleInit& p : particles)
        if (p.cavity == static_cast<int>(c)) extent = std::max(extent, cavities.clearance(static_cast<int>(c), p.position));
    // A free grain meets a wall moving against it: up to twice the wall's speed, plus a fall.
    v = std::max(v, 2 * motion.peak_speed(cav.body, extent) + std::sqrt(2 * g * extent));
  }
  return v;
}

}  // namespace

TimeStepChoice choose_time_step(const Scene& scene, const ContactTable& table,
                                const CavitySet& cavities, const std::vector<ParticleInit>& particles,
                                const PrescribedMotion& motion) {
  TimeStepChoice c;
  c.characteristic_speed = characteristic_speed(scene, cavities, particles, motion);
  // Smallest grain of each material in each cavity gives the shortest contacts.
  std::map<std::pair<int, int>, Grain> smallest;  // (cavity, material) -> grain
  for (const ParticleInit& p : particles) {
    const double m = table.material(p.material).density() * 4.0 / 3.0 * M_PI * std::pow(p.radius, 3);
    auto key = std::make_pair(p.cavity, p.material);
    auto it = smallest.find(key);
    if (it == smallest.end() || p.radius < it->second.radius) smallest[key] = {p.radius, m};
  }
  c.contact_duration = std::numeric_limits<double>::infinity();
  double damped = std::numeric_limits<double>::infinity();
  auto consider = [&](int a, int b, double r_eff, double m_eff) {
    const double tc = contact_duration(table, a, b, r_eff, m_eff, c.characteristic_speed);
    if (tc < c.contact_duration) {
      c.contact_duration = tc;
      c.shortest_pair = table.name(a) + "-" + table.name(b);
    }
    std::string which;
    const double td = damping_time(table, a, b, r_eff, m_eff, c.characteristic_speed, &which);
    if (td < damped) {
      damped = td;
      c.damped_pair = which + " damping of " + table.name(a) + "-" + table.name(b);
    }
  };
  for (const auto& [ka, ga] : smallest) {
    const int wall = cavities.cavities[ka.first].wall_material;
    consider(ka.second, wall, ga.radius, ga.mass);
    for (const auto& [kb, gb] : smallest)
      if (kb.first == ka.first)
        consider(ka.second, kb.second, ga.radius * gb.radius / (ga.radius + gb.radius),
                 ga.mass * gb.mass / (ga.mass + gb.mass));
    if (elastic_law(table.config().normal)) {
      const double tr = rayleigh_time(table.material(ka.second), ga.radius, table.young_scale());
      c.rayleigh_time = c.rayleigh_time > 0 ? std::min(c.rayleigh_time, tr) : tr;
    }
  }
  const TimeStep& ts = scene.time_step();
  if (ts.choice_case() == TimeStep::kAbsolute) {
    c.dt = ts.absolute();
    c.reason = strf("given: time_step.absolute = %g s", c.dt);
  } else {
    const double f = ts.choice_case() == TimeStep::kFractionOfContact ? ts.fraction_of_contact()
                                                                       : kDefaultFractionOfContact;
    c.dt = f * c.contact_duration;
    c.reason = strf("%s %g of the shortest contact duration %.4g s (%s at %.3g m/s)",
                  ts.choice_case() == TimeStep::kFractionOfContact ? "given fraction" : "default fraction",
                  f, c.contact_duration, c.shortest_pair.c_str(), c.characteristic_speed);
    if (c.dt > kDampingStepFraction * damped) {
      c.dt = kDampingStepFraction * damped;
      c.reason += strf(", shortened to %g of the damping time m/c = %.4g s (%s): a strongly "
                       "damped contact needs it to stay stable",
                       kDampingStepFraction, damped, c.damped_pair.c_str());
    }
  }
  if (std::isfinite(damped)) c.damping_time = damped;
  c.steps_per_contact = c.contact_duration / c.dt;
  const double min_steps = ts.min_steps_per_contact() > 0 ? ts.min_steps_per_contact()
                                                          : kDefaultMinStepsPerContact;
  if (c.steps_per_contact < min_steps && !ts.allow_unsafe()) {
    throw SceneError(strf(
                  "field `time_step`: dt = %g s gives only %.3g steps per contact (shortest contact "
                  "duration %.4g s, %s at %.3g m/s); the guard needs at least %g. Use a step of at "
                  "most %.4g s (e.g. time_step { fraction_of_contact: %g }), or set "
                  "time_step.allow_unsafe: true to run it anyway",
                  c.dt, c.steps_per_contact, c.contact_duration, c.shortest_pair.c_str(),
                  c.characteristic_speed, min_steps, c.contact_duration / min_steps,
                  kDefaultFractionOfContact));
  }
  if (c.damping_time > 0 && c.dt > c.damping_time && !ts.allow_unsafe()) {
    throw SceneError(strf(
                  "field `time_step`: dt = %g s is longer than the damping time m/c = %.4g s (%s, "
                  "at %.3g m/s): damping evaluated at the predicted velocity is unstable past "
                  "c dt/m = 1 (here %.3g). Use a step of at most %.4g s (without "
                  "time_step.absolute pdsim takes %g m/c), raise the restitution, or set "
                  "time_step.allow_unsafe: true to run it anyway",
                  c.dt, c.damping_time, c.damped_pair.c_str(), c.characteristic_speed,
                  c.dt / c.damping_time, c.damping_time, kDampingStepFraction));
  }
  return c;
}

void check_step_count(double steps, double dt, const Scene& scene, const std::string& field,
                      const std::string& value, const std::string& made_of) {
  const uint64_t given = scene.time_step().max_steps();
  const double limit = given > 0 ? static_cast<double>(given) : kDefaultMaxSteps;
  const std::string head = "field `" + field + "` = " + value + ": the run would take ";
  const std::string step = " of dt = " + rounded_text(dt, 4) + " s (" + made_of + ")";
  if (steps < 1) throw SceneError(head + "no step" + step + "; make it at least one step long");
  if (steps <= limit) return;
  throw SceneError(head + rounded_text(steps, 3) + " steps" + step + ", more than the limit of " +
                   rounded_text(limit, 3) +
                   " steps; shorten the run, or raise time_step.max_steps (0: 1e9) if it is meant "
                   "to be that long");
}

}  // namespace pdsim
