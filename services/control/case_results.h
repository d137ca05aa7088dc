// A case's results in its summary: the operating points, the controller's history and the
// identified damping (the in-process run and the DDS orchestrator fill summary.json the same).
#pragma once

#include <string>

#include "control/case_driver.h"
#include "control/case_list.h"
#include "scenario.pb.h"

namespace pdsim {

void record_case_results(const CaseDriver& driver, const CaseSpec& spec, const std::string& excitation_unit,
                         const std::string& output_unit, ScenarioSummary* summary);

// The windows whose particle ledger did not close (WindowRecord.ledger_warning): how many, and the
// first one's warning; empty when every window closed.
std::string ledger_warnings(const ScenarioSummary& summary);

// One line for the console: "point 3: 20 Hz, amplitude 2.1 N, rms 9.81 (target 9.81), zeta 0.0102".
std::string point_line(const OperatingPoint& p, size_t index);

}  // namespace pdsim
