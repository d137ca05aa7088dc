#include "report/gear_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "files/atomic_file.h"
#include "report/gnuplot_quoted.h"

namespace pdsim::orchestrator {
namespace {

// Powers shown in the energy split, W: the structure's dissipation and the particles' by
// mechanism, over each case's steady windows.
const char* const kLosses[] = {"mesh_damping",
                               "bearing_damping",
                               "particle_normal_damping",
                               "particle_tangential_damping",
                               "particle_sliding_friction",
                               "particle_rolling"};

std::string num(double v, const char* format = "%.4g") {
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

// A data file's text, written whole by write_file_atomically (a failed write throws).
std::ostringstream text() {
  std::ostringstream out;
  out.precision(10);
  return out;
}

const OutputStatistics* output(const ScenarioSummary& c, const std::string& name) {
  for (const OutputStatistics& o : c.output())
    if (o.name() == name) return &o;
  return nullptr;
}

const OutputReduction* reduction(const ScenarioSummary& c, const std::string& name) {
  for (const OutputReduction& r : c.reduction())
    if (r.name() == name) return &r;
  return nullptr;
}

double energy(const ScenarioSummary& c, const std::string& name) {
  for (const EnergyTerm& e : c.energy())
    if (e.name() == name) return e.value();
  return 0;
}

double power(const ScenarioSummary& c, const std::string& name) {
  return c.steady_time() > 0 ? energy(c, name) / c.steady_time() : 0;
}

// The case's study value: the speed for a speed study, else the number after the parameter's
// name in its label ("friction 0.3"); the case index without a study.
double study_value(const CasesSummary& run, const ScenarioSummary& c) {
  if (run.study_parameter() == "speed") return c.gear().speed();
  const std::string key = run.study_parameter() + " ";
  const size_t at = run.study_parameter().empty() ? std::string::npos : c.case_label().find(key);
  if (at == std::string::npos) return c.case_index();
  return std::strtod(c.case_label().c_str() + at + key.size(), nullptr);
}

std::string percent(const ScenarioSummary& c, const std::string& name) {
  const OutputReduction* r = reduction(c, name);
  return r == nullptr ? "—" : num(r->percent(), "%.1f") + "%";
}

// A label inside a data file's double quotes (gnuplot's xtic column): no quote of its own.
std::string data_label(std::string label) {
  for (char& ch : label) ch = ch == '\'' || ch == '"' ? ' ' : ch;
  return label;
}

}  // namespace

bool has_gear_results(const CasesSummary& run) {
  for (const ScenarioSummary& c : run.cases())
    if (c.output_size() > 0 && c.gear().mesh_frequency() > 0) return true;
  return false;
}

void write_gear_data(const CasesSummary& run, const std::string& dir) {
  std::ostringstream red = text();
  red << "# study_value dte% mesh_force% pinion_alpha% gear_alpha% centrifugal/vibration  (cases "
         "with particles)\n";
  for (const ScenarioSummary& c : run.cases()) {
    if (c.reduction_size() == 0) continue;
    const double ratio =
        c.gear().vibration_acceleration() > 0
            ? c.gear().centrifugal_acceleration() / c.gear().vibration_acceleration()
            : 0;
    red << study_value(run, c);
    for (const char* name :
         {"dte", "mesh_force", "pinion_angular_acceleration", "gear_angular_acceleration"}) {
      const OutputReduction* r = reduction(c, name);
      red << ' ' << (r ? r->percent() : 0.0);
    }
    red << ' ' << ratio << "\n";
  }
  write_file_atomically(dir + "/plots/gear_reduction.dat", red.str());
  std::ostringstream en = text();
  en << "# label";
  for (const char* name : kLosses) en << ' ' << name;
  en << "  (W, over the steady windows)\n";
  for (const ScenarioSummary& c : run.cases()) {
    en << '"' << data_label(c.case_label()) << '"';
    for (const char* name : kLosses) en << ' ' << power(c, name);
    en << "\n";
  }
  write_file_atomically(dir + "/plots/gear_energy.dat", en.str());
  std::ostringstream sp = text();
  for (const ScenarioSummary& c : run.cases()) {
    sp << "# " << c.case_label() << ": harmonic, DTE amplitude (m), mesh force amplitude (N)\n";
    const OutputStatistics* dte = output(c, "dte");
    const OutputStatistics* force = output(c, "mesh_force");
    for (int k = 0; dte != nullptr && k < dte->harmonic_size(); ++k)
      sp << k + 1 << ' ' << dte->harmonic(k) << ' '
         << (force && k < force->harmonic_size() ? force->harmonic(k) : 0) << "\n";
    sp << "\n\n";
  }
  write_file_atomically(dir + "/plots/gear_spectra.dat", sp.str());
}

// Relative names only: gnuplot runs in the results directory (run_report.cc, plot_script).
std::string gear_plot_script(const CasesSummary& run) {
  if (!has_gear_results(run)) return "";
  const std::string xlabel = run.study_parameter().empty() ? "case" : run.study_parameter();
  std::string g =
      "set output 'gear_reduction.png'\n"
      "set title 'reduction by the particles (against the case without)'\n"
      "set xlabel " +
      gnuplot_quoted(xlabel) +
      "\nset ylabel 'reduction of the RMS (%)'\nset style data linespoints\nunset style\n"
      "set xtics norotate\n"
      "plot 'plots/gear_reduction.dat' using 1:2 with linespoints title 'DTE', '' using 1:3 with "
      "linespoints title 'mesh force', '' using 1:4 with linespoints title 'pinion angular "
      "acceleration'\n";
  g += "set output 'gear_energy.png'\nset title 'power dissipated, by mechanism (steady windows)'\n"
       "set xlabel ''\nset ylabel 'W'\nset style data histograms\nset style histogram rowstacked\n"
       "set style fill solid 0.8\nset xtics rotate by -30\n"
       "plot 'plots/gear_energy.dat' using 2:xtic(1) title 'mesh damping'";
  const char* titles[] = {"bearing damping", "particles: normal damping",
                          "particles: tangential damping", "particles: sliding friction",
                          "particles: rolling"};
  for (int i = 0; i < 5; ++i)
    g += ", '' using " + std::to_string(i + 3) + " title " + gnuplot_quoted(titles[i]);
  g += "\nunset style\nset style data linespoints\nset xtics norotate\n";
  g += "set output 'gear_spectra.png'\nset title 'DTE at the mesh harmonics'\n"
       "set xlabel 'harmonic of the mesh frequency'\nset ylabel 'amplitude (m)'\n"
       "set logscale y\nset format y '%.0e'\n";
  std::string clauses;
  for (int i = 0; i < run.cases_size(); ++i)
    clauses += std::string(i ? ", ''" : "plot 'plots/gear_spectra.dat'") + " index " +
               std::to_string(i) + " using 1:2 with linespoints title " +
               gnuplot_quoted(run.cases(i).case_label());
  return g + clauses + "\nunset logscale y\nset format y\n";
}

void gear_section(const CasesSummary& run, bool plots, std::ostream& md) {
  md << "\n## Gear pair: response with and without particles\n\n"
     << "Steady windows only (from `steadyFromWindow`); RMS of the alternating part; reductions "
        "against the "
        "case without particles at the same speed (`baselineCase`). Ω²R: centrifugal acceleration "
        "at the "
        "pinion's holes; a_vib: the RMS tangential acceleration there (R α₁); the damper works "
        "while Ω²R is "
        "not far above a_vib.\n\n"
     << "| case | grains | DTE RMS (m) | DTE | mesh force RMS (N) | mesh force | dynamic factor | "
        "α₁ RMS (rad/s²) | α₁ | "
        "α₂ | Ω²R (m/s²) | Ω²R / a_vib |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ScenarioSummary& c : run.cases()) {
    if (c.output_size() == 0) continue;
    const OutputStatistics* dte = output(c, "dte");
    const OutputStatistics* force = output(c, "mesh_force");
    const OutputStatistics* a1 = output(c, "pinion_angular_acceleration");
    const GearCaseResult& g = c.gear();
    md << "| " << c.case_label() << " | " << c.particles() << " | " << (dte ? num(dte->rms()) : "—")
       << " | " << percent(c, "dte") << " | " << (force ? num(force->rms()) : "—") << " | "
       << percent(c, "mesh_force") << " | " << num(g.dynamic_factor(), "%.3f") << " | "
       << (a1 ? num(a1->rms()) : "—") << " | " << percent(c, "pinion_angular_acceleration") << " | "
       << percent(c, "gear_angular_acceleration") << " | " << num(g.centrifugal_acceleration())
       << " | "
       << (g.vibration_acceleration() > 0
               ? num(g.centrifugal_acceleration() / g.vibration_acceleration(), "%.3g")
               : "—")
       << " |\n";
  }
  md << "\nA negative reduction is an increase. Energy over the steady windows, as power (W): "
        "input and output "
        "work, the structure's dissipation and the particles' by mechanism, and the balance "
        "residual.\n\n"
     << "| case | input (W) | output (W) | mesh damping | bearings | normal damping | tangential "
        "damping | "
        "sliding friction | rolling | residual |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ScenarioSummary& c : run.cases()) {
    if (c.output_size() == 0) continue;
    md << "| " << c.case_label() << " | " << num(power(c, "input_work"), "%.6g") << " | "
       << num(power(c, "output_work"), "%.6g");
    for (const char* name : kLosses) md << " | " << num(power(c, name), "%.3g");
    md << " | " << num(power(c, "balance_residual"), "%.2g") << " |\n";
  }
  md << "\nDTE amplitude at the mesh harmonics (m):\n\n| case |";
  int harmonics = 0;
  for (const ScenarioSummary& c : run.cases())
    if (const OutputStatistics* d = output(c, "dte"))
      harmonics = std::max(harmonics, d->harmonic_size());
  for (int k = 1; k <= harmonics; ++k) md << " " << k << " f_m |";
  md << "\n|---|";
  for (int k = 0; k < harmonics; ++k) md << "---|";
  md << "\n";
  for (const ScenarioSummary& c : run.cases()) {
    const OutputStatistics* d = output(c, "dte");
    if (d == nullptr) continue;
    md << "| " << c.case_label() << " |";
    for (int k = 0; k < d->harmonic_size(); ++k) md << " " << num(d->harmonic(k), "%.3g") << " |";
    md << "\n";
  }
  if (plots)
    md << "\n![reduction against the study value](gear_reduction.png)\n\n![power by "
          "mechanism](gear_energy.png)\n\n"
       << "![DTE at the mesh harmonics](gear_spectra.png)\n";
}

}  // namespace pdsim::orchestrator
