// DIR/report.md and its PNG plots (gnuplot, from data files written next to them): FRFs, damping
// ratio against level, energy dissipated per cycle by mechanism, and the controller's
// convergence history. Every number shown comes from the summary (summary.json holds them all).
#pragma once

#include <cstdio>
#include <string>

#include "scenario.pb.h"

namespace pdsim::orchestrator {

// Writes DIR/report.md, DIR/plots/*.dat|.gp and, when gnuplot is on PATH, DIR/*.png (the
// report says when it is not). Throws std::runtime_error when DIR cannot be written.
void write_run_report(const CasesSummary& run, const std::string& dir, bool several_cases);
// The damping-ratio table: one row per case (level, study value, zeta by each method).
void print_damping_table(const CasesSummary& run, std::FILE* out);
std::string damping_table_markdown(const CasesSummary& run);

}  // namespace pdsim::orchestrator
