#include "coupling/window_ledger.h"

#include "coupling/damper_losses.h"
#include "coupling/window_stats.h"

#include <algorithm>
#include <string>

#include "dem/core/ledger_check.h"

namespace pdsim {

WindowLedger::WindowLedger(const StructuralModel& structure, double t_start)
    : start_(structure.energy()), excitation_(structure.excitation()), t_start_(t_start) {}

void WindowLedger::add_exchange(double time, const StructuralModel& structure, const EnergyLedger& interval) {
  add_losses(&losses_, interval);
  times_.push_back(time);
  values_.push_back(structure.measured().at(0));
  peak_strain_ = std::max(peak_strain_, structure.strain_energy());
}

WindowRecord WindowLedger::finish(uint32_t index, const StructuralModel& structure, double t_end,
                                  const EnergyLedger& particles) const {
  const StructureEnergy s1 = structure.energy();
  const HarmonicFit fit = fit_harmonic(times_, values_, excitation_.frequency);
  WindowRecord w;
  w.set_index(index);
  w.set_t_start(t_start_);
  w.set_t_end(t_end);
  w.set_frequency(excitation_.frequency);
  w.set_excitation_amplitude(excitation_.amplitude);
  w.set_excitation_unit(excitation_.unit);
  w.set_response_rms(fit.rms);
  w.set_response_amplitude(fit.amplitude);
  w.set_response_phase(fit.phase);
  w.set_response_mean(fit.mean);
  w.set_energy_in(s1.input - start_.input);
  w.set_structural_damping(s1.damping - start_.damping);
  *w.mutable_damper() = dissipation(losses_);
  w.set_damper_work(s1.damper_work - start_.damper_work);
  w.set_wall_work(losses_.wall_work());
  w.set_structure_energy_change(s1.stored - start_.stored);
  w.set_particle_energy_change(mechanical_energy(particles) - particle_start_);
  w.set_peak_strain_energy(peak_strain_);
  w.set_excitation_phase(excitation_.phase);
  w.set_periods(excitation_.frequency * (t_end - t_start_));
  w.set_balance_residual(w.energy_in() - w.structural_damping() - w.damper().total() -
                         w.structure_energy_change() - w.particle_energy_change());
  // The particle solver's own balance over the window (its ledger's residual, window by window).
  w.set_particle_residual(w.particle_energy_change() + w.damper().total() - w.wall_work());
  w.set_ledger_warning(ledger_residual_warning("window " + std::to_string(index) + "'s particle ledger",
                                               w.particle_residual(), w.damper().total(),
                                               energy_in_play(particles, w.particle_energy_change())));
  return w;
}

}  // namespace pdsim
