// A case's results per measured output, for models that report harmonics (gear): the windows
// after the start's transient combined (mean, RMS of the alternating part, extremes, harmonic
// amplitudes, energies by term); and, across a run, the gear pair's figures of each case and
// the reduction each case with particles achieves against its case without.
#pragma once

#include "control/case_list.h"
#include "scenario.pb.h"

namespace pdsim {

// summary->output and ->energy from its windows from spec.steady_from_window (or its last
// window, when it has no more); nothing for windows without per-output statistics.
void record_output_results(const CaseSpec& spec, ScenarioSummary* summary);

// For a gear pair: every case's GearCaseResult and, for each case with particles, its baseline
// case (the one without particles at the same speed) and the reductions against it.
void record_gear_results(const Scenario& scenario, CasesSummary* run);

// "DTE RMS 1.41e-06 m (-3.2% against case 4), mesh force RMS 271 N (-2.9%) ...": the console line.
std::string reduction_line(const ScenarioSummary& summary);

}  // namespace pdsim
