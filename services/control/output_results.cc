#include "control/output_results.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

namespace pdsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The windows a case's results come from: the steady ones, or the last when there are no more.
int first_steady(const ScenarioSummary& s, uint32_t steady_from) {
  if (s.window_size() == 0) return 0;
  return std::min<int>(static_cast<int>(steady_from), s.window_size() - 1);
}

void add_term(std::map<std::string, double>* sums, std::vector<std::string>* order,
              const std::string& name, double v) {
  if (sums->find(name) == sums->end()) order->push_back(name);
  (*sums)[name] += v;
}

const OutputStatistics* output_named(const ScenarioSummary& s, const std::string& name) {
  for (const OutputStatistics& o : s.output())
    if (o.name() == name) return &o;
  return nullptr;
}

double hole_volume(const GearHoles& h, double face_width) {
  return kPi * h.radius() * h.radius() * face_width;
}

// The generated set of the pinion's first hole (scene.particles named "<pinion>.hole0").
uint32_t first_hole_grains(const Scenario& s, const std::string& pinion) {
  for (const ParticleSet& p : s.scene().particles())
    if (p.name() == pinion + ".hole0") return p.count();
  return 0;
}

GearCaseResult gear_result(const Scenario& s, const ScenarioSummary& c) {
  const GearModel& m = s.structure().gear();
  GearCaseResult g;
  const double omega = m.speed() * 2 * kPi / 60;
  const double alpha = m.pressure_angle() > 0 ? m.pressure_angle() : 20 * kPi / 180;
  const double base_radius = 0.5 * m.module() * m.pinion().teeth() * std::cos(alpha);
  g.set_speed(m.speed());
  g.set_mesh_frequency(m.pinion().teeth() * omega / (2 * kPi));
  g.set_static_mesh_force(m.input_torque() / base_radius);
  if (const OutputStatistics* f = output_named(c, "mesh_force");
      f != nullptr && g.static_mesh_force() > 0)
    g.set_dynamic_factor(f->max() / g.static_mesh_force());
  g.set_particles(c.particles());
  if (m.pinion().holes_size() > 0) {
    const GearHoles& h = m.pinion().holes(0);
    g.set_centrifugal_acceleration(omega * omega * h.distance());
    if (const OutputStatistics* a = output_named(c, "pinion_angular_acceleration"))
      g.set_vibration_acceleration(h.distance() * a->rms());
    const std::string pinion = m.pinion().name().empty() ? "pinion" : m.pinion().name();
    const uint32_t grains = m.empty_holes() ? 0 : first_hole_grains(s, pinion);
    g.set_grains_per_hole(grains);
    if (h.fill().amount_case() == HoleFill::kBulkFraction && grains > 0) {
      const double r = h.fill().particle_radius();
      g.set_bulk_fraction(h.fill().bulk_fraction());
      g.set_solid_fraction(grains * 4.0 / 3.0 * kPi * r * r * r /
                           (h.fill().bulk_fraction() * hole_volume(h, m.face_width())));
    }
  }
  return g;
}

OutputReduction reduction(const OutputStatistics& with, const OutputStatistics& without) {
  OutputReduction r;
  r.set_name(with.name());
  r.set_baseline_rms(without.rms());
  r.set_rms(with.rms());
  r.set_percent(without.rms() > 0 ? 100 * (1 - with.rms() / without.rms()) : 0);
  for (int k = 0; k < with.harmonic_size() && k < without.harmonic_size(); ++k)
    r.add_harmonic_percent(
        without.harmonic(k) > 0 ? 100 * (1 - with.harmonic(k) / without.harmonic(k)) : 0);
  return r;
}

}  // namespace

void record_output_results(const CaseSpec& spec, ScenarioSummary* s) {
  s->clear_output();
  s->clear_energy();
  s->set_baseline(spec.baseline);
  if (s->window_size() == 0 || s->window(0).output_size() == 0) return;
  const int first = first_steady(*s, spec.steady_from_window);
  s->set_steady_from_window(static_cast<uint32_t>(first));
  double span = 0;
  std::map<std::string, double> sums;
  std::vector<std::string> order;
  const int outputs = s->window(first).output_size();
  std::vector<OutputStatistics> combined(static_cast<size_t>(outputs));
  std::vector<double> mean(outputs, 0), square(outputs, 0);
  for (int w = first; w < s->window_size(); ++w) {
    const WindowRecord& r = s->window(w);
    const double t = r.t_end() - r.t_start();
    span += t;
    for (int o = 0; o < outputs && o < r.output_size(); ++o) {
      const OutputStatistics& x = r.output(o);
      OutputStatistics& c = combined[static_cast<size_t>(o)];
      if (w == first) {
        c.set_name(x.name());
        c.set_unit(x.unit());
        c.set_min(x.min());
        c.set_max(x.max());
        for (int k = 0; k < x.harmonic_size(); ++k) c.add_harmonic(0);
      }
      c.set_min(std::min(c.min(), x.min()));
      c.set_max(std::max(c.max(), x.max()));
      mean[o] += t * x.mean();
      square[o] += t * x.rms() * x.rms();
      for (int k = 0; k < x.harmonic_size() && k < c.harmonic_size(); ++k)
        c.set_harmonic(k, c.harmonic(k) + t * x.harmonic(k) * x.harmonic(k));
    }
    for (const EnergyTerm& e : r.structure_energy()) add_term(&sums, &order, e.name(), e.value());
    add_term(&sums, &order, "particle_normal_damping", r.damper().normal_damping());
    add_term(&sums, &order, "particle_tangential_damping", r.damper().tangential_damping());
    add_term(&sums, &order, "particle_sliding_friction", r.damper().sliding_friction());
    add_term(&sums, &order, "particle_rolling", r.damper().rolling());
    add_term(&sums, &order, "balance_residual", r.balance_residual());
  }
  s->set_steady_time(span);
  for (int o = 0; o < outputs; ++o) {
    OutputStatistics& c = combined[static_cast<size_t>(o)];
    c.set_mean(mean[o] / span);
    c.set_rms(std::sqrt(square[o] / span));
    for (int k = 0; k < c.harmonic_size(); ++k) c.set_harmonic(k, std::sqrt(c.harmonic(k) / span));
    *s->add_output() = c;
  }
  for (const std::string& name : order) {
    EnergyTerm* e = s->add_energy();
    e->set_name(name);
    e->set_value(sums[name]);
  }
}

void record_gear_results(const Scenario& scenario, CasesSummary* run) {
  if (!scenario.structure().has_gear()) return;
  const std::vector<CaseSpec> specs = case_specs(scenario);
  for (int i = 0; i < run->cases_size() && i < static_cast<int>(specs.size()); ++i)
    *run->mutable_cases(i)->mutable_gear() =
        gear_result(case_scenario(scenario, static_cast<uint32_t>(i)), run->cases(i));
  for (int i = 0; i < run->cases_size(); ++i) {
    ScenarioSummary* c = run->mutable_cases(i);
    c->clear_reduction();
    c->clear_baseline_case();
    if (c->baseline() || c->output_size() == 0) continue;
    for (int b = 0; b < run->cases_size(); ++b) {
      const ScenarioSummary& base = run->cases(b);
      if (!base.baseline() || base.gear().speed() != c->gear().speed() ||
          base.output_size() != c->output_size())
        continue;
      c->set_baseline_case(static_cast<uint32_t>(b));
      for (int o = 0; o < c->output_size(); ++o)
        *c->add_reduction() = reduction(c->output(o), base.output(o));
      break;
    }
  }
}

std::string reduction_line(const ScenarioSummary& c) {
  std::string line;
  for (int o = 0; o < c.output_size(); ++o) {
    char part[160];
    const OutputStatistics& x = c.output(o);
    std::snprintf(part, sizeof part, "%s%s RMS %.4g %s", line.empty() ? "" : ", ", x.name().c_str(),
                  x.rms(), x.unit().c_str());
    line += part;
    if (o < c.reduction_size()) {
      std::snprintf(part, sizeof part, " (%+.1f%%)", -c.reduction(o).percent());
      line += part;
    }
  }
  if (c.has_baseline_case()) line += " against case " + std::to_string(c.baseline_case());
  return line;
}

}  // namespace pdsim
