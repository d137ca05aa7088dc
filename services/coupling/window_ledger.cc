#include "coupling/window_ledger.h"

#include "coupling/damper_losses.h"
#include "coupling/window_stats.h"

#include <algorithm>
#include <string>

#include "dem/core/ledger_check.h"

namespace pdsim {

WindowLedger::WindowLedger(const StructuralModel& structure, double t_start)
    : start_(structure.energy()), excitation_(structure.excitation()), t_start_(t_start),
      harmonics_(structure.output_harmonics()) {
  if (harmonics_ == 0) return;
  outputs_ = structure.outputs();
  all_values_.resize(outputs_.size());
  terms_start_ = structure.energy_terms();
}

void WindowLedger::add_exchange(double time, const StructuralModel& structure, const EnergyLedger& interval) {
  add_losses(&losses_, interval);
  times_.push_back(time);
  const std::vector<double> measured = structure.measured();
  values_.push_back(measured.at(0));
  for (size_t o = 0; o < all_values_.size(); ++o) all_values_[o].push_back(measured.at(o));
  peak_strain_ = std::max(peak_strain_, structure.strain_energy());
}

namespace {

OutputStatistics output_statistics(const MeasuredOutput& output, const std::vector<double>& t,
                                   const std::vector<double>& y, double frequency, unsigned harmonics) {
  const HarmonicsFit fit = fit_harmonics(t, y, frequency, harmonics);
  OutputStatistics s;
  s.set_name(output.name);
  s.set_unit(output.unit);
  s.set_mean(fit.mean);
  s.set_rms(fit.rms);
  if (!y.empty()) {
    s.set_min(*std::min_element(y.begin(), y.end()));
    s.set_max(*std::max_element(y.begin(), y.end()));
  }
  for (double a : fit.amplitude) s.add_harmonic(a);
  return s;
}

}  // namespace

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
  for (size_t o = 0; o < outputs_.size(); ++o)
    *w.add_output() = output_statistics(outputs_[o], times_, all_values_[o], excitation_.frequency, harmonics_);
  const std::vector<NamedEnergy> terms = harmonics_ > 0 ? structure.energy_terms() : std::vector<NamedEnergy>{};
  for (size_t i = 0; i < terms.size() && i < terms_start_.size(); ++i) {
    EnergyTerm* e = w.add_structure_energy();
    e->set_name(terms[i].name);
    e->set_value(terms[i].value - terms_start_[i].value);
  }
  return w;
}

}  // namespace pdsim
