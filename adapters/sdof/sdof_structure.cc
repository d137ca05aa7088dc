#include "adapters/sdof/sdof_structure.h"

#include <cmath>
#include <istream>
#include <ostream>

#include "dem/core/cavity_model.h"
#include "structure/binary_io.h"
#include "structure/gauss_legendre.h"
#include "structure/problems.h"
#include "structure/registry.h"

namespace pdsim {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;
constexpr char kMagic[] = "pdsim-sdof-checkpoint-1";
constexpr Range kBaseDisplacement = Range::closed(0, 10);  // m
constexpr Range kBaseAcceleration = Range::closed(0, 1e6);  // m/s^2

double stiffness_of(const SdofModel& m) {
  if (m.spring_case() == SdofModel::kStiffness) return m.stiffness();
  const double w = kTwoPi * m.natural_frequency();
  return m.mass() * w * w;
}

V3d gravity_of(const Scenario& s) { return to_v3(s.scene().gravity()); }

// VERTICAL: against gravity (z without gravity); HORIZONTAL: x unless given.
V3d axis_of(const Scenario& s) {
  const SdofModel& m = s.structure().sdof();
  if (m.has_axis()) return unit(to_v3(m.axis()));
  if (m.direction() == SdofModel::HORIZONTAL) return {1, 0, 0};
  const V3d g = gravity_of(s);
  return norm(g) > 0 ? unit(-g) : V3d{0, 0, 1};
}

int body_index(const Scene& scene, const std::string& name) {
  for (int b = 0; b < scene.body_size(); ++b)
    if (scene.body(b).name() == name) return b;
  return -1;
}

// ---- Validation ----------------------------------------------------------------------------

void check_body(const Scenario& s, ProblemList* p) {
  const SdofModel& m = s.structure().sdof();
  const int b = body_index(s.scene(), m.body());
  if (b < 0) {
    std::string names;
    for (const Body& body : s.scene().body()) names += (names.empty() ? "`" : ", `") + body.name() + "`";
    p->add("structure.sdof.body", "\"" + m.body() + "\"",
           "no scene body is named `" + m.body() + "`; name the body the mass moves (scene "
           "bodies: " + (names.empty() ? "none" : names) + ")");
    return;
  }
  const Motion& motion = s.scene().body(b).motion();
  if (motion.translation_size() + motion.spin_size() + motion.rotation_size() > 0)
    p->add("scene.body[" + std::to_string(b) + "].motion", "{ ... }",
           "body `" + m.body() + "` is moved by structure.sdof, so its scene motion would be "
           "ignored; write motion { at_rest: true }");
  for (int other = 0; other < s.scene().body_size(); ++other)
    if (other != b)
      p->add("scene.body[" + std::to_string(other) + "]", "\"" + s.scene().body(other).name() + "\"",
             "structure.sdof moves one body (`" + m.body() + "`); put every cavity on that body "
             "or remove this one");
}

void check_spring(const SdofModel& m, ProblemList* p) {
  p->within("structure.sdof.mass", m.mass(), kStructureMass,
            "give the primary mass in kg, e.g. mass: 2");
  switch (m.spring_case()) {
    case SdofModel::kStiffness:
      p->within("structure.sdof.stiffness", m.stiffness(), kStructureStiffness,
                "give k in N/m, e.g. stiffness: 3e4");
      break;
    case SdofModel::kNaturalFrequency:
      p->within("structure.sdof.natural_frequency", m.natural_frequency(), kFrequencyRange,
                "give f_n in Hz, e.g. natural_frequency: 20");
      break;
    case SdofModel::SPRING_NOT_SET:
      p->add("structure.sdof.stiffness", "(unset)",
             "the spring is missing; give stiffness: 3e4 (N/m) or natural_frequency: 20 (Hz)");
  }
  p->within("structure.sdof.damping_ratio", m.damping_ratio(), kDampingRatio,
              "give the structure's own damping ratio zeta, e.g. damping_ratio: 0.01");
}

void check_excitation(const SdofModel& m, ProblemList* p) {
  if (m.has_force()) {
    p->within("structure.sdof.force.amplitude", m.force().amplitude(), kForceAmplitude,
              "give the force amplitude in N, e.g. amplitude: 1");
    p->within("structure.sdof.force.frequency", m.force().frequency(), kFrequencyRange,
              "give the excitation frequency in Hz, e.g. frequency: 20");
    p->within("structure.sdof.force.phase", m.force().phase(), kPhaseRange,
              "give the phase in rad");
  } else if (m.has_base()) {
    const BaseExcitation& b = m.base();
    if (b.amplitude_case() == BaseExcitation::kDisplacement)
      p->within("structure.sdof.base.displacement", b.displacement(), kBaseDisplacement,
                "give the base displacement amplitude in m, e.g. displacement: 1e-4");
    else if (b.amplitude_case() == BaseExcitation::kAcceleration)
      p->within("structure.sdof.base.acceleration", b.acceleration(), kBaseAcceleration,
                "give the base acceleration amplitude in m/s^2, e.g. acceleration: 5");
    else
      p->add("structure.sdof.base.acceleration", "(unset)",
             "the base motion needs an amplitude; give acceleration: 5 (m/s^2) or "
             "displacement: 1e-4 (m)");
    p->within("structure.sdof.base.frequency", b.frequency(), kFrequencyRange,
              "give the excitation frequency in Hz, e.g. frequency: 20");
    p->within("structure.sdof.base.phase", b.phase(), kPhaseRange, "give the phase in rad");
  } else {
    p->add("structure.sdof.force", "(unset)",
           "the excitation is missing; give force { amplitude: 1 frequency: 20 } or base { "
           "acceleration: 5 frequency: 20 }");
  }
}

void check_enums(const SdofModel& m, ProblemList* p) {
  if (!SdofModel::Integrator_IsValid(m.integrator()))
    p->add("structure.sdof.integrator", std::to_string(m.integrator()),
           "unknown integrator; use EXACT or NEWMARK");
  if (!SdofModel::Direction_IsValid(m.direction()))
    p->add("structure.sdof.direction", std::to_string(m.direction()),
           "unknown direction; use VERTICAL or HORIZONTAL");
  if (!SdofModel::Output_IsValid(m.output()))
    p->add("structure.sdof.output", std::to_string(m.output()),
           "unknown output; use ACCELERATION or DISPLACEMENT");
}

// An axis given with a direction must agree with gravity (parallel / perpendicular).
void check_axis(const Scenario& s, ProblemList* p) {
  const SdofModel& m = s.structure().sdof();
  if (!m.has_axis()) return;
  const V3d a = to_v3(m.axis());
  if (!p->direction("structure.sdof.axis", m.axis(), "give e.g. axis { z: 1 }")) return;
  const V3d g = gravity_of(s);
  if (norm(g) == 0) return;
  const double c = dot(unit(a), unit(g));
  if (m.direction() == SdofModel::HORIZONTAL && std::fabs(c) > 1e-6)
    p->add("structure.sdof.axis", vector_text(m.axis()),
           "a HORIZONTAL axis must be perpendicular to gravity " + vector_text(s.scene().gravity()) +
               "; give a horizontal axis or direction: VERTICAL");
  if (m.direction() != SdofModel::HORIZONTAL && std::fabs(std::fabs(c) - 1) > 1e-6)
    p->add("structure.sdof.axis", vector_text(m.axis()),
           "a VERTICAL axis must be parallel to gravity " + vector_text(s.scene().gravity()) +
               "; leave axis out (default: against gravity) or write direction: HORIZONTAL");
}

}  // namespace

std::vector<SceneProblem> SdofStructure::validate(const Scenario& s) {
  ProblemList p;
  const SdofModel& m = s.structure().sdof();
  check_body(s, &p);
  check_spring(m, &p);
  check_excitation(m, &p);
  check_enums(m, &p);
  check_axis(s, &p);
  return p.take();
}

// ---- The model -----------------------------------------------------------------------------

SdofStructure::SdofStructure(const Scenario& s)
    : osc_(s.structure().sdof().mass(), stiffness_of(s.structure().sdof()),
           2 * s.structure().sdof().damping_ratio() *
               std::sqrt(stiffness_of(s.structure().sdof()) * s.structure().sdof().mass())) {
  const SdofModel& m = s.structure().sdof();
  body_name_ = m.body();
  scene_body_ = body_index(s.scene(), m.body());
  axis_ = axis_of(s);
  base_ = m.has_base();
  if (base_) {
    amplitude_is_accel_ = m.base().amplitude_case() == BaseExcitation::kAcceleration;
    sine_ = {amplitude_is_accel_ ? m.base().acceleration() : m.base().displacement(),
             m.base().frequency(), m.base().phase()};
  } else {
    sine_ = {m.force().amplitude(), m.force().frequency(), m.force().phase()};
  }
  newmark_ = m.integrator() == SdofModel::NEWMARK;
  measure_displacement_ = m.output() == SdofModel::DISPLACEMENT;
  start_unloaded_ = m.start_unloaded();
}

double SdofStructure::base_amplitude() const {
  if (!base_) return 0;
  if (!amplitude_is_accel_) return sine_.amplitude;
  const double w = kTwoPi * sine_.frequency;
  return sine_.amplitude / (w * w);
}

double SdofStructure::base_position(double t) const {
  return base_amplitude() * std::sin(kTwoPi * sine_.frequency * t + sine_.phase);
}
double SdofStructure::base_velocity(double t) const {
  const double w = kTwoPi * sine_.frequency;
  return base_amplitude() * w * std::cos(w * t + sine_.phase);
}
double SdofStructure::base_acceleration(double t) const {
  const double w = kTwoPi * sine_.frequency;
  return -base_amplitude() * w * w * std::sin(w * t + sine_.phase);
}

HarmonicLoad SdofStructure::load(double p) const {
  const double w = kTwoPi * sine_.frequency;
  // -m x_b'' = m w^2 X sin(w t + phi): the base motion seen from the moving mass.
  const double s = base_ ? osc_.mass() * w * w * base_amplitude() : sine_.amplitude;
  return {p, s, w, sine_.phase};
}

std::vector<StructuralBody> SdofStructure::bodies() const { return {{body_name_, scene_body_}}; }

std::vector<MeasuredOutput> SdofStructure::outputs() const {
  if (measure_displacement_) return {{"displacement", "m"}};
  return {{"acceleration", "m/s^2"}};
}

void SdofStructure::preload(const std::vector<BodyWrench>& wrenches) {
  p_ = dot(wrenches.at(0).force, axis_);
  if (start_unloaded_) return;
  state_ = {p_ / osc_.stiffness(), 0};
  energy_ = {};
  energy_.stored = energy().stored;
}

std::vector<BodyKinematics> SdofStructure::advance(double dt, const std::vector<BodyWrench>& wrenches) {
  const double p = dot(wrenches.at(0).force, axis_);
  const double x0 = state_.q + base_position(t_);
  if (newmark_)
    advance_newmark(dt, p);
  else
    advance_exact(dt, p);
  t_ += dt;
  p_ = p;
  // A constant force does work p times the displacement, exactly.
  energy_.damper_work += p * (state_.q + base_position(t_) - x0);
  energy_.stored = energy().stored;
  return kinematics();
}

void SdofStructure::advance_exact(double dt, double p) {
  const HarmonicLoad f = load(p);
  const OscillatorState s0 = state_;
  const double t0 = t_, c = osc_.damping(), k = osc_.stiffness();
  auto at = [&](double tau) { return osc_.propagate(s0, f, t0, tau); };
  energy_.damping += GaussLegendre5::integrate(dt, [&](double tau) { const double v = at(tau).v; return c * v * v; });
  if (base_)
    energy_.input += GaussLegendre5::integrate(dt, [&](double tau) {
      const OscillatorState s = at(tau);
      return -(k * s.q + c * s.v) * base_velocity(t0 + tau);
    });
  else
    energy_.input += GaussLegendre5::integrate(dt, [&](double tau) { return (f.at(t0 + tau) - p) * at(tau).v; });
  state_ = at(dt);
}

void SdofStructure::advance_newmark(double dt, double p) {
  constexpr double beta = 0.25, gamma = 0.5;
  const HarmonicLoad f = load(p);
  const double m = osc_.mass(), c = osc_.damping(), k = osc_.stiffness();
  const OscillatorState s0 = state_;
  // The load is piecewise constant: the acceleration at the start follows the new wrench.
  const double a0 = osc_.acceleration(s0, f, t_);
  const double q_pred = s0.q + dt * s0.v + (0.5 - beta) * dt * dt * a0;
  const double v_pred = s0.v + (1 - gamma) * dt * a0;
  const double a1 = (f.at(t_ + dt) - c * v_pred - k * q_pred) / (m + gamma * dt * c + beta * dt * dt * k);
  state_ = {q_pred + beta * dt * dt * a1, v_pred + gamma * dt * a1};
  // Average acceleration conserves the discrete energy exactly with these midpoint terms.
  const double dq = state_.q - s0.q, v_mid = 0.5 * (s0.v + state_.v), q_mid = 0.5 * (s0.q + state_.q);
  energy_.damping += c * v_mid * dq;
  if (base_)
    energy_.input += -(k * q_mid + c * v_mid) * (base_position(t_ + dt) - base_position(t_));
  else
    energy_.input += 0.5 * (f.at(t_) + f.at(t_ + dt) - 2 * p) * dq;
}

std::vector<BodyKinematics> SdofStructure::kinematics() const {
  const double a = osc_.acceleration(state_, load(p_), t_);
  BodyKinematics k;
  k.position = axis_ * (state_.q + base_position(t_));
  k.velocity = axis_ * (state_.v + base_velocity(t_));
  k.acceleration = axis_ * (a + base_acceleration(t_));
  return {k};
}

std::vector<double> SdofStructure::measured() const {
  if (measure_displacement_) return {state_.q};
  return {osc_.acceleration(state_, load(p_), t_) + base_acceleration(t_)};
}

Excitation SdofStructure::excitation() const {
  return sine_.described(base_ ? (amplitude_is_accel_ ? "m/s^2" : "m") : "N");
}

double SdofStructure::strain_energy() const { return 0.5 * osc_.stiffness() * state_.q * state_.q; }

void SdofStructure::set_excitation(double amplitude, double frequency) {
  sine_.retune(amplitude, frequency, t_);
}

StructureEnergy SdofStructure::energy() const {
  StructureEnergy e = energy_;
  const double v = state_.v + base_velocity(t_);
  e.stored = 0.5 * osc_.mass() * v * v + 0.5 * osc_.stiffness() * state_.q * state_.q;
  return e;
}

double SdofStructure::shortest_period() const {
  return kTwoPi / std::sqrt(osc_.stiffness() / osc_.mass());
}

void SdofStructure::checkpoint(std::ostream& out) const {
  write_checkpoint_header(out, kMagic);
  for (double v : {t_, state_.q, state_.v, p_, sine_.amplitude, sine_.frequency, sine_.phase,
                   energy_.input, energy_.damping, energy_.damper_work, energy_.stored})
    put(out, v);
}

void SdofStructure::restore(std::istream& in) {
  read_checkpoint_header(in, kMagic, "sdof", "an");
  const auto v = get_finite_values<11>(in, "sdof", {"time", "displacement", "velocity", "force", "amplitude",
                                                   "frequency", "phase", "energy input", "damping energy",
                                                   "damper work", "stored energy"});
  check_time_and_frequency("sdof", v[0], v[5]);
  t_ = v[0];
  state_ = {v[1], v[2]};
  p_ = v[3];
  sine_ = {v[4], v[5], v[6]};
  energy_ = {v[7], v[8], v[9], v[10]};
}

PDSIM_REGISTER_STRUCTURAL_MODEL("sdof", SdofStructure)

}  // namespace pdsim
