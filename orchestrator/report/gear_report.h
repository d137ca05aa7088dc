// A gear pair's part of report.md and its plots (runs whose cases report per-output results):
// per case the steady DTE, dynamic mesh force (RMS and dynamic factor) and angular accelerations,
// their reduction against the case without particles, Omega^2 R at the holes against the
// vibration's acceleration there, and the energy split; data for gear_reduction.png (reduction
// against the study value), gear_energy.png (power by mechanism) and gear_spectra.png (the DTE
// at the mesh harmonics, with and without particles).
#pragma once

#include <ostream>
#include <string>

#include "scenario.pb.h"

namespace pdsim::orchestrator {

bool has_gear_results(const CasesSummary& run);
// DIR/plots/gear_*.dat, each written whole; throws FileWriteError when one cannot be.
void write_gear_data(const CasesSummary& run, const std::string& dir);
// The gnuplot commands of the three plots (appended to the report's script, which gnuplot
// runs in the results directory).
std::string gear_plot_script(const CasesSummary& run);
// The report's section: tables and, when `plots`, the images.
void gear_section(const CasesSummary& run, bool plots, std::ostream& md);

}  // namespace pdsim::orchestrator
