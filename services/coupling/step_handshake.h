// The step handshake between the structure and the particle solver, written once for every
// transport (docs/cosim.md, Handshakes): the in-process CoupledRun links the two halves by
// direct calls, the DDS services (pdsim-adapter, pdsim-dem-serve) by Kinematics and Wrench
// messages. Each half says what it waits for next (Awaited) and takes the message that came;
// the order of the StructureSide/DemSide calls, and so the numbers, are the same either way.
//   SERIAL:   kin(k+1) = structure.step(k, W(k));  W(k+1) = dem.step(k, kin(k), &kin(k+1))
//   PARALLEL: kin(k+1) = structure.step(k, W(k));  W(k+1) = dem.step(k, kin(k), nullptr)
// A structure that iterates with the particles (SERIAL only) sends every iterate of kin(k+1);
// the particles run the interval again for each, and kin(k+2) accepts the last one.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "coupling/dem_side.h"
#include "coupling/exchange.h"
#include "coupling/structure_side.h"

namespace pdsim {

// One message a side waits for: `message` of `step` (of `iteration`, or any), or else, while
// the structure iterates, the next step's first message, which accepts the last iterate.
struct Awaited {
  std::string message;  // "Kinematics", "Wrench" (wire.proto)
  uint64_t step = 0;
  std::optional<uint32_t> iteration;  // nullopt: any iteration of the step
  bool or_next_step = false;          // or iteration 0 of step + 1
  bool matches(uint64_t message_step, uint32_t message_iteration) const;
  // As a timeout names it: "Kinematics step 12 iteration 2 or step 13".
  std::string text() const;
};

// What the structure waits for after sending `trial`: the particles' Wrench answering exactly
// that step and iteration.
Awaited wrench_answering(const KinematicsSample& trial);

// The structure's half of one exchange k -> k+1, from its Kinematics(k) and Wrench(k) (which it
// overwrites with the Wrench(k+1) to book). `particles` takes each Kinematics(k+1) the
// structure produces (every iterate, iteration counting from 0) to the particle solver and
// returns the Wrench(k+1) answering it. Returns the accepted Kinematics(k+1).
KinematicsSample structure_exchange(StructureSide& structure, const KinematicsSample& kin,
                                    WrenchSample* wrench, const StructureSide::Probe& particles);

// The particle solver's half, one step at a time: which Kinematics step k needs, the interval
// run on it, the iterates run again, the step's acceptance.
class DemHandshake {
 public:
  // `repeats`: the structure iterates with the particles (SERIAL only; DemSide::keep_step_start
  // is set here). `energies`: each Wrench's ledger carries the particles' energies (state fields
  // at t_k+1, initial_total at t_k: wire.proto), which a structure in another process needs for
  // its window balance; in process the structure reads the solver's ledger itself.
  DemHandshake(DemSide& dem, CouplingSchemeKind scheme, bool repeats, bool energies);

  // The coupling starts at step s with the structure's Kinematics(s) and the Wrench(s) the
  // structure advances with (the settled preload or the restored one): DemSide::start primes
  // the solver; resume continues a restored one whose particles had `energy` at t_s.
  void start(const KinematicsSample& kin_s, const WrenchSample& wrench_s);
  void resume(const KinematicsSample& kin_s, const WrenchSample& wrench_s, double energy);

  // k: the next interval is [t_k, t_k+1].
  uint64_t step() const { return k_; }
  // What the particle solver needs from the structure before it can answer: SERIAL the
  // Kinematics(k+1), PARALLEL the Kinematics(k), while iterating the next iterate or the
  // Kinematics(k+2). nullopt: nothing, run() answers at once (PARALLEL's first step, or a step
  // whose Kinematics(k+1) came as the acceptance of the step before).
  std::optional<Awaited> awaited() const;
  // Runs step k when awaited() is nullopt -> Wrench(k+1).
  WrenchSample run();
  // The message awaited() named -> the Wrench it answers, or nullopt for a Kinematics(k+2),
  // which accepts the last iterate and is kept for the next step. A message of another step
  // is refused by DemSide (std::logic_error naming both steps).
  std::optional<WrenchSample> take(const KinematicsSample& kin);
  // Ends step k if it is still open (the structure iterates): its last iterate is accepted.
  void finish_step();
  bool iterating() const { return iterate_ > 0; }

  // The last Wrench answered (at a window start: what a checkpoint there repeats on restore)
  // and the particles' energy at the current step.
  const WrenchSample& last_wrench() const { return last_; }
  double energy() const { return energy_; }

 private:
  void begin(const KinematicsSample& kin_s, const WrenchSample& wrench_s, double energy);
  WrenchSample answer(WrenchSample w);
  WrenchSample run_step(KinematicsSample kin_k, std::optional<KinematicsSample> kin_k1);
  void close_step();

  DemSide& dem_;
  bool serial_;
  bool repeats_;
  bool energies_;
  uint64_t first_ = 0;  // the step the coupling started at
  uint64_t k_ = 0;
  KinematicsSample kin_;                  // Kinematics(k) (PARALLEL: once it came)
  std::optional<KinematicsSample> next_;  // Kinematics(k+1) in hand (SERIAL)
  uint32_t iterate_ = 0;                  // > 0: step k open, awaiting this iterate
  double energy_ = 0;                     // the particles' energy at t_k (or t_k+1 once run)
  double energy_k_ = 0;                   // at t_k, for every iterate of the step
  WrenchSample last_;
};

// The two halves in one process: the particles answer the structure's `trial` Kinematics(k+1)
// at once; `kin_k` is the structure's Kinematics(k), which PARALLEL runs on.
WrenchSample answer_directly(DemHandshake& particles, const KinematicsSample& kin_k,
                             const KinematicsSample& trial);

}  // namespace pdsim
