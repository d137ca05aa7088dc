#include "control/case_results.h"

#include <cstdio>

#include "control/identification.h"
#include "control/output_results.h"

namespace pdsim {

void record_case_results(const CaseDriver& driver, const CaseSpec& spec, const std::string& excitation_unit,
                         const std::string& output_unit, ScenarioSummary* s) {
  s->clear_point();
  s->clear_control();
  for (const OperatingPoint& p : driver.points()) *s->add_point() = p;
  for (const ControlStep& c : driver.history()) *s->add_control() = c;
  *s->mutable_identification() =
      identify(std::vector<OperatingPoint>(driver.points().begin(), driver.points().end()), excitation_unit, output_unit);
  s->set_case_label(spec.label);
  s->set_case_index(spec.index);
  s->set_output_unit(output_unit);
  if (!driver.points().empty()) s->set_target_rms(driver.points().front().target_rms());
  if (!driver.failure().empty()) s->set_stopped_because("amplitude control: " + driver.failure());
  record_output_results(spec, s);
  s->set_ledger_warning(ledger_warnings(*s));
}

std::string ledger_warnings(const ScenarioSummary& summary) {
  int count = 0;
  const WindowRecord* first = nullptr;
  for (const WindowRecord& w : summary.window())
    if (!w.ledger_warning().empty()) {
      if (!first) first = &w;
      ++count;
    }
  if (!first) return "";
  return std::to_string(count) + " of " + std::to_string(summary.window_size()) +
         " windows missed their particle energy balance; the first, " + first->ledger_warning();
}

std::string point_line(const OperatingPoint& p, size_t index) {
  char line[256];
  std::snprintf(line, sizeof line, "point %zu: %.4g Hz, amplitude %.4g %s, rms %.5g%s, |H| %.4g, zeta_energy %.4g%s",
                index, p.frequency(), p.excitation_amplitude(), p.excitation_unit().c_str(), p.response_rms(),
                p.target_rms() > 0 ? (" (target " + std::to_string(p.target_rms()) + ")").c_str() : "",
                p.frf_magnitude(), p.damping_ratio_energy(), p.converged() ? "" : "  NOT CONVERGED");
  return line;
}

}  // namespace pdsim
