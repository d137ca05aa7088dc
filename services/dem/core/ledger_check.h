// The energy ledger's own check: how far its balance misses, against what it books. A run whose
// residual passes kLedgerResidualLimit of the dissipation cannot be trusted to split its losses
// by mechanism to that order, and says so (pdsim-dem's summary and log, each coupled window).
#pragma once

#include <string>

#include "results.pb.h"

namespace pdsim {

// At the default step a sound run leaves 1-4e-4 of its dissipation (a shaken, damped, frictional
// box 2.2e-4; a nearly plastic ball, e = 0.01-0.5, 1.5-3.7e-4: the elastic energy's second-order
// error, docs/physics.md), so a residual past 1e-3 is a step too coarse for the contacts or an
// error of the booking (the precision, say) rather than the integrator's usual share.
constexpr double kLedgerResidualLimit = 1e-3;

// Everything the particles lost, by every mechanism the ledger books.
double total_dissipation(const EnergyLedger& l);
// The particles' kinetic + potential + elastic energy, in the order every run sums them (a run
// over DDS must equal the in-process one bit for bit).
double mechanical_energy(const EnergyLedger& l);

// |residual| over the larger of the dissipation and `in_play` (energy_in_play): a run that loses
// next to nothing (an elastic one, a bed riding a structure) is judged against the energy its
// grains move, store and gain instead. NaN when the residual is not finite.
double ledger_residual_share(double residual, double dissipated, double in_play);
// The particles' kinetic energy relative to their bodies and their elastic energy (the state
// fields of `state`), plus |energy_change|, the change of their mechanical energy (kinetic +
// potential + elastic, world frame) over the span judged.
double energy_in_play(const EnergyLedger& state, double energy_change);

// Empty while the share is within kLedgerResidualLimit, else a warning that gives the numbers and
// what to try; `what` names the ledger ("the run's energy ledger", "window 3").
std::string ledger_residual_warning(const std::string& what, double residual, double dissipated,
                                    double in_play);

}  // namespace pdsim
