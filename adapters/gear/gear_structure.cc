#include "adapters/gear/gear_structure.h"

#include <cmath>
#include <istream>
#include <ostream>
#include <stdexcept>

#include "dem/core/motion.h"
#include "structure/binary_io.h"
#include "structure/registry.h"
#include "structure/scene_bodies.h"

namespace pdsim {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;
constexpr char kMagic[] = "pdsim-gear-checkpoint-1";
constexpr double kDefaultMeshDampingRatio = 0.05;
constexpr double kDefaultDoubleToSingle = 1.5;
const V3d kAxis{0, 0, 1};

}  // namespace

double pinion_speed(const GearModel& m) { return m.speed() * kTwoPi / 60; }

double mesh_frequency(const GearModel& m) { return m.pinion().teeth() * pinion_speed(m) / kTwoPi; }

GearPairParameters gear_pair_parameters(const GearModel& m, const PairGeometry& g) {
  GearPairParameters p;
  p.inertia1 = g.pinion.inertia;
  p.inertia2 = g.gear.inertia;
  p.mass1 = g.pinion.mass;
  p.mass2 = g.gear.mass;
  p.base_radius1 = g.pinion.base_radius;
  p.base_radius2 = g.gear.base_radius;
  p.bearing_k1 = m.pinion().bearing_stiffness();
  p.bearing_k2 = m.gear().bearing_stiffness();
  p.bearing_c1 = 2 * m.pinion().bearing_damping_ratio() * std::sqrt(p.bearing_k1 * p.mass1);
  p.bearing_c2 = 2 * m.gear().bearing_damping_ratio() * std::sqrt(p.bearing_k2 * p.mass2);
  p.backlash = m.mesh().backlash();
  p.omega1 = pinion_speed(m);
  p.omega2 = p.omega1 * m.pinion().teeth() / m.gear().teeth();
  p.torque_in = m.input_torque();
  p.torque_out = m.input_torque() * m.gear().teeth() / m.pinion().teeth();
  p.ripple = {m.ripple().amplitude(), m.ripple().order() * p.omega1, m.ripple().phase()};
  const double f_mesh = mesh_frequency(m);
  const GearMesh& mesh = m.mesh();
  p.stiffness = MeshStiffnessWave(
      mesh.stiffness(), g.contact_ratio,
      mesh.double_to_single() > 0 ? mesh.double_to_single() : kDefaultDoubleToSingle, 1 / f_mesh,
      mesh.shape() == GearMesh::CONSTANT);
  for (const MeshHarmonic& h : m.transmission_error())
    p.transmission_error.terms.push_back({h.amplitude(), kTwoPi * h.order() * f_mesh, h.phase()});
  const GearPairDynamics undamped(p);
  const double zeta = mesh.has_damping_ratio() ? mesh.damping_ratio() : kDefaultMeshDampingRatio;
  p.mesh_damping = 2 * zeta * std::sqrt(mesh.stiffness() * undamped.equivalent_mass());
  const unsigned steps =
      m.steps_per_period() > 0 ? m.steps_per_period() : kDefaultGearStepsPerPeriod;
  p.max_step = undamped.shortest_period() / steps;
  return p;
}

GearStructure::GearStructure(const Scenario& s)
    : geometry_(pair_geometry(s.structure().gear())),
      dynamics_(gear_pair_parameters(s.structure().gear(), geometry_)) {
  const GearModel& m = s.structure().gear();
  pinion_body_ = scene_body_index(s.scene(), geometry_.pinion.name);
  gear_body_ = scene_body_index(s.scene(), geometry_.gear.name);
  mesh_frequency_ = mesh_frequency(m);
  if (m.harmonics() > 0) harmonics_ = m.harmonics();
  if (m.exchanges_per_period() > 0) exchanges_per_period_ = m.exchanges_per_period();
  if (m.transmission_error_size() > 0) ste_first_amplitude_ = m.transmission_error(0).amplitude();
  state_ = dynamics_.steady_start();
}

std::vector<StructuralBody> GearStructure::bodies() const {
  return {{geometry_.pinion.name, pinion_body_}, {geometry_.gear.name, gear_body_}};
}

std::vector<MeasuredOutput> GearStructure::outputs() const {
  return {{"dte", "m"},
          {"mesh_force", "N"},
          {"pinion_angular_acceleration", "rad/s^2"},
          {"gear_angular_acceleration", "rad/s^2"}};
}

GearLoads GearStructure::loads(const std::vector<BodyWrench>& w) const {
  const V3d& u = geometry_.line_of_action;
  // The gear turns clockwise: its theta is the rotation about -z.
  return {w.at(0).moment.z, -w.at(1).moment.z, dot(w.at(0).force, u), dot(w.at(1).force, u)};
}

std::vector<BodyKinematics> GearStructure::advance(double dt,
                                                   const std::vector<BodyWrench>& wrenches) {
  loads_ = loads(wrenches);
  dynamics_.advance(&state_, dt, loads_);
  return kinematics();
}

double GearStructure::pinion_angle() const {
  return dynamics_.parameters().omega1 * state_.t + state_.q[0];
}
double GearStructure::gear_angle() const {
  return dynamics_.parameters().omega2 * state_.t + state_.q[1];
}

std::vector<BodyKinematics> GearStructure::kinematics() const {
  const GearResponse r = dynamics_.response(state_, loads_);
  const GearPairParameters& p = dynamics_.parameters();
  const V3d& u = geometry_.line_of_action;
  BodyKinematics pinion, gear;
  pinion.position = u * state_.q[2];
  pinion.velocity = u * state_.v[2];
  pinion.acceleration = u * r.acceleration[2];
  pinion.rotation = axis_angle(kAxis, pinion_angle());
  pinion.omega = kAxis * (p.omega1 + state_.v[0]);
  pinion.alpha = kAxis * r.acceleration[0];
  gear.position = geometry_.gear_centre + u * state_.q[3];
  gear.velocity = u * state_.v[3];
  gear.acceleration = u * r.acceleration[3];
  gear.rotation = axis_angle(kAxis, -gear_angle());
  gear.omega = kAxis * -(p.omega2 + state_.v[1]);
  gear.alpha = kAxis * -r.acceleration[1];
  return {pinion, gear};
}

std::vector<double> GearStructure::measured() const {
  const GearResponse r = dynamics_.response(state_, loads_);
  return {r.dte, r.mesh_force, r.acceleration[0], r.acceleration[1]};
}

Excitation GearStructure::excitation() const {
  return {ste_first_amplitude_ * dynamics_.parameters().transmission_error.scale, mesh_frequency_,
          "m", 0};
}

void GearStructure::set_excitation(double amplitude, double frequency) {
  if (std::fabs(frequency - excitation().frequency) > 1e-9 * excitation().frequency)
    throw std::logic_error(
        "gear: the mesh frequency follows the operating speed, which a run does not change; "
        "study speeds with control.study { parameter: OPERATING_SPEED }");
  if (amplitude == excitation().amplitude) return;
  if (!(ste_first_amplitude_ > 0))
    throw std::logic_error("gear: no transmission error harmonic to scale");
  GearPairParameters p = dynamics_.parameters();
  p.transmission_error.scale = amplitude / ste_first_amplitude_;
  dynamics_ = GearPairDynamics(p);
}

StructureEnergy GearStructure::energy() const {
  const GearEnergies& e = state_.energy;
  StructureEnergy s;
  s.input = e.input - e.output + e.transmission_error + e.stiffness_change;
  s.damping = e.mesh_damping + e.bearing_damping;
  s.damper_work = e.particles;
  s.stored = dynamics_.stored_energy(state_);
  return s;
}

std::vector<NamedEnergy> GearStructure::energy_terms() const {
  const GearEnergies& e = state_.energy;
  return {{"input_work", e.input},
          {"output_work", e.output},
          {"transmission_error_work", e.transmission_error},
          {"mesh_stiffness_work", e.stiffness_change},
          {"mesh_damping", e.mesh_damping},
          {"bearing_damping", e.bearing_damping},
          {"particle_work", e.particles}};
}

double GearStructure::longest_exchange_interval() const {
  // The serial scheme hands the wrench over one interval late: on the particles' inertia that
  // acts as a damping ratio of about (particle inertia / gear inertia) omega dt / 2 on the mesh
  // mode, so the interval is a fraction of that mode's period (docs/gear.md, Exchange interval).
  return dynamics_.shortest_period() / exchanges_per_period_;
}

void GearStructure::checkpoint(std::ostream& out) const {
  write_checkpoint_header(out, kMagic);
  put(out, state_);
  put(out, loads_);
  put(out, dynamics_.parameters().transmission_error.scale);
}

void GearStructure::restore(std::istream& in) {
  read_checkpoint_header(in, kMagic, "gear");
  double scale = 1;
  get(in, &state_);
  get(in, &loads_);
  get(in, &scale);
  if (!in) throw std::runtime_error("gear restore: the checkpoint is truncated");
  GearPairParameters p = dynamics_.parameters();
  p.transmission_error.scale = scale;
  dynamics_ = GearPairDynamics(p);
}

PDSIM_REGISTER_STRUCTURAL_MODEL_WITH_SCENE("gear", GearStructure)

}  // namespace pdsim
