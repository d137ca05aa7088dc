#include "coupling/step_handshake.h"

#include <stdexcept>
#include <utility>

#include "dem/core/ledger_check.h"

namespace pdsim {

bool Awaited::matches(uint64_t message_step, uint32_t message_iteration) const {
  if (or_next_step && message_step == step + 1 && message_iteration == 0) return true;
  return message_step == step && (!iteration || message_iteration == *iteration);
}

std::string Awaited::text() const {
  std::string t = message + " step " + std::to_string(step);
  if (iteration && *iteration > 0) t += " iteration " + std::to_string(*iteration);
  if (or_next_step) t += " or step " + std::to_string(step + 1);
  return t;
}

Awaited wrench_answering(const KinematicsSample& trial) {
  return Awaited{"Wrench", trial.step, trial.iteration, false};
}

KinematicsSample structure_exchange(StructureSide& structure, const KinematicsSample& kin,
                                    WrenchSample* wrench, const StructureSide::Probe& particles) {
  // Iterating, every iterate goes to the particles, which run the interval again from t_k; the
  // last one is accepted (its wrench is booked).
  if (structure.iterates()) return structure.step_iterated(kin.step, particles, wrench);
  KinematicsSample next = structure.step(kin.step, wrench->mean);
  *wrench = particles(next);
  return next;
}

DemHandshake::DemHandshake(DemSide& dem, CouplingSchemeKind scheme, bool repeats, bool energies)
    : dem_(dem),
      serial_(scheme == CouplingSchemeKind::kSerial),
      repeats_(repeats),
      energies_(energies) {
  if (repeats_ && !serial_)
    throw std::invalid_argument(
        "particle solver: a structure that iterates with the particles needs SERIAL coupling");
  dem_.keep_step_start(repeats_);
}

void DemHandshake::start(const KinematicsSample& kin_s, const WrenchSample& wrench_s) {
  dem_.start(kin_s);
  begin(kin_s, wrench_s, energies_ ? mechanical_energy(dem_.ledger()) : 0);
}

void DemHandshake::resume(const KinematicsSample& kin_s, const WrenchSample& wrench_s,
                          double energy) {
  dem_.resume(kin_s);
  begin(kin_s, wrench_s, energy);
}

void DemHandshake::begin(const KinematicsSample& kin_s, const WrenchSample& wrench_s,
                         double energy) {
  first_ = k_ = kin_s.step;
  kin_ = kin_s;
  next_.reset();
  iterate_ = 0;
  last_ = wrench_s;
  energy_ = energy;
}

std::optional<Awaited> DemHandshake::awaited() const {
  if (iterate_ > 0) return Awaited{"Kinematics", k_ + 1, iterate_, true};
  if (serial_)
    return next_ ? std::nullopt
                 : std::optional<Awaited>(Awaited{"Kinematics", k_ + 1, std::nullopt, false});
  if (k_ == first_) return std::nullopt;
  return Awaited{"Kinematics", k_, std::nullopt, false};
}

WrenchSample DemHandshake::run() {
  if (awaited())
    throw std::logic_error("particle solver: step " + std::to_string(k_) + " needs " +
                           awaited()->text());
  return serial_ ? run_step(kin_, next_) : run_step(kin_, std::nullopt);
}

// A message DemSide refuses leaves the handshake as it was.
std::optional<WrenchSample> DemHandshake::take(const KinematicsSample& kin) {
  if (iterate_ > 0) {
    if (kin.step == k_ + 2 && kin.iteration == 0) {  // accepts the last iterate of step k+1
      close_step();
      next_ = kin;
      return std::nullopt;
    }
    WrenchSample w = answer(dem_.repeat(k_, kin_, kin));
    next_ = kin;  // the iterate the next step starts from, if it is accepted
    ++iterate_;
    return w;
  }
  return serial_ ? run_step(kin_, kin) : run_step(kin, std::nullopt);
}

WrenchSample DemHandshake::run_step(KinematicsSample kin_k,
                                    std::optional<KinematicsSample> kin_k1) {
  // SERIAL: W(k+1) from Kinematics(k) and (k+1), interpolated. PARALLEL: W(k+1) from
  // Kinematics(k) alone, extrapolated, while the structure computes Kinematics(k+1).
  energy_k_ = energy_;  // the same for every iterate of the step
  WrenchSample w = answer(dem_.step(k_, kin_k, kin_k1 ? &*kin_k1 : nullptr));
  kin_ = std::move(kin_k);
  next_ = std::move(kin_k1);
  if (repeats_)
    iterate_ = 1;  // open until the structure accepts an iterate
  else
    close_step();
  return w;
}

void DemHandshake::finish_step() {
  if (iterate_ > 0) close_step();
}

void DemHandshake::close_step() {
  if (serial_) kin_ = std::move(*next_);
  next_.reset();
  iterate_ = 0;
  ++k_;
}

// Wrench(k+1) of the interval just run: with `energies`, its ledger carries the particles'
// energies at t_k+1 and (initial_total) at t_k.
WrenchSample DemHandshake::answer(WrenchSample w) {
  if (energies_) {
    const EnergyLedger now = dem_.ledger();
    w.losses.set_kinetic_translation(now.kinetic_translation());
    w.losses.set_kinetic_rotation(now.kinetic_rotation());
    w.losses.set_kinetic_relative(now.kinetic_relative());
    w.losses.set_potential_gravity(now.potential_gravity());
    w.losses.set_elastic(now.elastic());
    w.losses.set_initial_total(energy_k_);
    energy_ = mechanical_energy(now);
  }
  last_ = w;
  return w;
}

WrenchSample answer_directly(DemHandshake& particles, const KinematicsSample& kin_k,
                             const KinematicsSample& trial) {
  const std::optional<Awaited> awaited = particles.awaited();
  if (!awaited) return particles.run();
  return *particles.take(awaited->step == trial.step ? trial : kin_k);
}

}  // namespace pdsim
