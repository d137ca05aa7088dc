#include "adapters/modal/modal_structure.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "dem/core/motion.h"
#include "structure/binary_io.h"
#include "structure/gauss_legendre.h"
#include "structure/registry.h"

namespace pdsim {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;
constexpr char kMagic[] = "pdsim-modal-checkpoint-1";

int body_index(const Scene& scene, const std::string& name) {
  for (int b = 0; b < scene.body_size(); ++b)
    if (scene.body(b).name() == name) return b;
  return -1;
}

// k and c as SdofStructure computes them, so that one mode reproduces it bit for bit.
DampedOscillator oscillator_of(const ModeData& m) {
  const double k = m.mass * m.omega * m.omega;
  return DampedOscillator(m.mass, k, 2 * m.zeta * std::sqrt(k * m.mass));
}

Mat3d rotation_of(const V3d& phi) {
  const double angle = norm(phi);
  return angle > 0 ? axis_angle(phi * (1 / angle), angle) : Mat3d{};
}

}  // namespace

ModalStructure::ModalStructure(const Scenario& s) : modes_(modal_basis(s.structure().modal())) {
  const ModalModel& m = s.structure().modal();
  for (const ModeData& d : modes_) osc_.push_back(oscillator_of(d));
  for (const std::string& name : m.body()) bodies_.push_back({name, body_index(s.scene(), name)});
  drive_ = {m.force().amplitude(), m.force().frequency(), m.force().phase()};
  measure_displacement_ = m.output() == ModalModel::DISPLACEMENT;
  start_unloaded_ = m.start_unloaded();
  state_.assign(modes_.size(), {});
  p_.assign(modes_.size(), 0);
}

std::vector<MeasuredOutput> ModalStructure::outputs() const {
  if (measure_displacement_) return {{"displacement", "m"}};
  return {{"acceleration", "m/s^2"}};
}

std::vector<double> ModalStructure::generalised(const std::vector<BodyWrench>& w) const {
  std::vector<double> p(modes_.size(), 0);
  for (size_t n = 0; n < modes_.size(); ++n)
    for (size_t b = 0; b < bodies_.size(); ++b) {
      const ShapeAtBody& s = modes_[n].at_body[b];
      p[n] += dot(w.at(b).force, s.translation) + dot(w.at(b).moment, s.rotation);
    }
  return p;
}

HarmonicLoad ModalStructure::load(size_t n, double p) const {
  return {p, drive_.amplitude * modes_[n].drive, kTwoPi * drive_.frequency, drive_.phase};
}

double ModalStructure::modal_acceleration(size_t n) const {
  return osc_[n].acceleration(state_[n], load(n, p_[n]), t_);
}

void ModalStructure::preload(const std::vector<BodyWrench>& wrenches) {
  p_ = generalised(wrenches);
  if (start_unloaded_) return;
  for (size_t n = 0; n < modes_.size(); ++n) state_[n] = {p_[n] / osc_[n].stiffness(), 0};
  energy_ = {};
  energy_.stored = energy().stored;
}

// The exact path of one mode over [t, t + dt]; the energies by Gauss on that path, as
// SdofStructure's EXACT integrator books them.
void ModalStructure::advance_mode(size_t n, double dt, double p) {
  const DampedOscillator& osc = osc_[n];
  const HarmonicLoad f = load(n, p);
  const OscillatorState s0 = state_[n];
  double damping[5], input[5];
  for (int i = 0; i < 5; ++i) {
    const double tau = GaussLegendre5::point(i, dt);
    const double v = osc.propagate(s0, f, t_, tau).v;
    damping[i] = osc.damping() * v * v;
    input[i] = (f.at(t_ + tau) - p) * v;
  }
  energy_.damping += GaussLegendre5::integral(damping, dt);
  energy_.input += GaussLegendre5::integral(input, dt);
  state_[n] = osc.propagate(s0, f, t_, dt);
  // A constant generalised force does work p times the modal displacement, exactly.
  energy_.damper_work += p * (state_[n].q - s0.q);
}

std::vector<BodyKinematics> ModalStructure::advance(double dt,
                                                    const std::vector<BodyWrench>& wrenches) {
  const std::vector<double> p = generalised(wrenches);
  for (size_t n = 0; n < modes_.size(); ++n) advance_mode(n, dt, p[n]);
  t_ += dt;
  p_ = p;
  energy_.stored = energy().stored;
  return kinematics();
}

std::vector<BodyKinematics> ModalStructure::kinematics() const {
  std::vector<BodyKinematics> list(bodies_.size());
  V3d turn;
  for (size_t b = 0; b < bodies_.size(); ++b) {
    BodyKinematics& k = list[b];
    turn = {};
    for (size_t n = 0; n < modes_.size(); ++n) {
      const ShapeAtBody& s = modes_[n].at_body[b];
      const double q = state_[n].q, v = state_[n].v, a = modal_acceleration(n);
      k.position += s.translation * q;
      k.velocity += s.translation * v;
      k.acceleration += s.translation * a;
      turn += s.rotation * q;
      k.omega += s.rotation * v;
      k.alpha += s.rotation * a;
    }
    k.rotation = rotation_of(turn);
  }
  return list;
}

std::vector<double> ModalStructure::measured() const {
  double y = 0;
  for (size_t n = 0; n < modes_.size(); ++n)
    y += modes_[n].measurement * (measure_displacement_ ? state_[n].q : modal_acceleration(n));
  return {y};
}

void ModalStructure::set_excitation(double amplitude, double frequency) {
  drive_.retune(amplitude, frequency, t_);
}

StructureEnergy ModalStructure::energy() const {
  StructureEnergy e = energy_;
  e.stored = 0;
  for (size_t n = 0; n < modes_.size(); ++n) {
    const OscillatorState& s = state_[n];
    e.stored += 0.5 * osc_[n].mass() * s.v * s.v + 0.5 * osc_[n].stiffness() * s.q * s.q;
  }
  return e;
}

double ModalStructure::strain_energy() const {
  double e = 0;
  for (size_t n = 0; n < modes_.size(); ++n)
    e += 0.5 * osc_[n].stiffness() * state_[n].q * state_[n].q;
  return e;
}

double ModalStructure::shortest_period() const {
  double highest = 0;
  for (const ModeData& m : modes_) highest = std::max(highest, m.omega);
  return kTwoPi / highest;
}

void ModalStructure::checkpoint(std::ostream& out) const {
  write_checkpoint_header(out, kMagic);
  put(out, static_cast<uint64_t>(modes_.size()));
  for (double v : {t_, drive_.amplitude, drive_.frequency, drive_.phase, energy_.input,
                   energy_.damping, energy_.damper_work, energy_.stored})
    put(out, v);
  for (size_t n = 0; n < modes_.size(); ++n)
    for (double v : {state_[n].q, state_[n].v, p_[n]}) put(out, v);
}

void ModalStructure::restore(std::istream& in) {
  read_checkpoint_header(in, kMagic, "modal");
  uint64_t count = 0;
  get(in, &count);
  if (in && count != modes_.size())
    throw std::runtime_error("modal restore: the checkpoint has " + std::to_string(count) +
                             " modes, this scenario " + std::to_string(modes_.size()) +
                             "; restore it with the scenario that wrote it");
  if (!in) throw std::runtime_error("modal restore: the checkpoint is truncated");
  const auto v = get_finite_values<8>(in, "modal", {"time", "amplitude", "frequency", "phase", "energy input",
                                                   "damping energy", "damper work", "stored energy"});
  check_time_and_frequency("modal", v[0], v[2]);
  std::vector<std::array<double, 3>> modes(modes_.size());
  for (auto& m : modes) m = get_finite_values<3>(in, "modal", {"modal coordinate", "modal velocity", "modal force"});
  t_ = v[0];
  drive_ = {v[1], v[2], v[3]};
  energy_ = {v[4], v[5], v[6], v[7]};
  for (size_t n = 0; n < modes_.size(); ++n) {
    state_[n].q = modes[n][0];
    state_[n].v = modes[n][1];
    p_[n] = modes[n][2];
  }
}

PDSIM_REGISTER_STRUCTURAL_MODEL("modal", ModalStructure)

}  // namespace pdsim
