// pdsim-coupled SCENARIO.pbtxt [--out DIR]: one coupled run in one process (no DDS).
// Exit codes as pdsim-dem: 0 finished, 1 a case failed (amplitude control), 2 bad input, 3 a
// guard stopped the run.
#include <cstdio>
#include <string>

#include "control/case_list.h"
#include "control/case_results.h"
#include "control/output_results.h"
#include "coupling/window_files.h"
#include "coupling/run_coupled.h"
#include "coupling/scenario_io.h"
#include "dem/scene/scene_io.h"

int main(int argc, char** argv) {
  if (argc < 2 || (argc != 2 && (argc != 4 || std::string(argv[2]) != "--out"))) {
    std::fprintf(stderr, "usage: pdsim-coupled SCENARIO.pbtxt [--out DIR]\n");
    return 2;
  }
  try {
    const pdsim::Scenario s = pdsim::load_scenario_file(argv[1]);
    const std::string out = argc == 4 ? argv[3]
                            : !s.outputs().directory().empty() ? s.outputs().directory()
                                                               : "runs/" + s.name();
    // Several cases (levels x study values) run one after the other, each in out/cases/NNN.
    const std::vector<pdsim::CaseSpec> cases = pdsim::case_specs(s);
    pdsim::CasesSummary all;  // several cases: out/summary.json, as `pdsim run` writes it
    all.set_scenario(s.name());
    all.set_study_parameter(pdsim::study_parameter_name(s.control().study().parameter()));
    int failed = 0;
    for (const pdsim::CaseSpec& spec : cases) {
      const std::string dir = cases.size() == 1 ? out : pdsim::case_directory(out, spec.index);
      // The case's own outputs (MBDyn's files) in its directory, as under `pdsim run`.
      const pdsim::Scenario c = pdsim::in_results_dir(pdsim::case_scenario(s, spec.index), dir);
      const pdsim::ScenarioSummary sum = pdsim::run_coupled(c, dir, {}, spec);
      *all.add_cases() = sum;
      std::printf("%s\n", spec.label.c_str());
      for (const pdsim::WindowRecord& w : sum.window())
        std::printf("window %2u  t %.4f-%.4f s  f %.4g Hz  excitation %.4g  rms %.5g  in %.4g J  damper %.4g J  residual %.2g J\n",
                    w.index(), w.t_start(), w.t_end(), w.frequency(), w.excitation_amplitude(), w.response_rms(),
                    w.energy_in(), w.damper().total(), w.balance_residual());
      for (int i = 0; i < sum.point_size(); ++i) std::printf("%s\n", pdsim::point_line(sum.point(i), static_cast<size_t>(i)).c_str());
      if (!sum.ledger_warning().empty()) std::printf("warning: %s\n", sum.ledger_warning().c_str());
      if (!sum.completed()) std::printf("case failed: %s\n", sum.stopped_because().c_str()), ++failed;
      std::printf("%llu exchanges of %u DEM steps (%.4g s), %llu particles, %.3g s wall; results in %s\n",
                  static_cast<unsigned long long>(sum.exchanges()), sum.dem_steps_per_exchange(),
                  sum.exchange_interval(), static_cast<unsigned long long>(sum.particles()), sum.wall_time(),
                  dir.c_str());
    }
    if (cases.size() > 1) {
      all.set_completed(true);
      pdsim::record_gear_results(s, &all);
      pdsim::write_cases_summary_json(out + "/summary.json", all);
      for (const pdsim::ScenarioSummary& c : all.cases())
        if (c.output_size() > 0) std::printf("%s: %s\n", c.case_label().c_str(), pdsim::reduction_line(c).c_str());
    }
    if (failed > 0) return 1;
    return 0;
  } catch (const pdsim::SceneError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  } catch (const pdsim::GuardError& e) {
    std::fprintf(stderr, "guard: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
