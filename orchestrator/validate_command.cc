#include "validate_command.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <stdexcept>
#include <vector>

#include "control/case_list.h"
#include "coupling/coupled_run.h"
#include "coupling/scenario_io.h"
#include "dem/core/format.h"
#include "dem/core/motion.h"
#include "dem/core/solver.h"
#include "dem/scene/scene_io.h"
#include "run_command.h"
#include "structure/registry.h"

namespace pdsim::orchestrator {
namespace {

// Steps timed for the estimate: enough for a rebuilt neighbour list and a steady step time on
// beds of 10^3-10^5 grains, a fraction of a second to a few seconds on 2 cores.
constexpr uint64_t kTimedSteps = 200;

struct StepTime {
  double seconds = 0;  // wall time a DEM step
  std::string backend;
};

// The scene's wall time a step on `backend`: one step (the lists' first build), then kTimedSteps
// timed, the bodies held still (their motion comes from the structure in the run). A bed at rest
// costs less than a shaken one (more contacts made and broken, the lists rebuilt), so the
// estimate is a lower bound.
StepTime time_steps(const std::shared_ptr<const SceneSetup>& setup, Backend backend) {
  SolverOptions options;
  options.backend = backend;
  const std::unique_ptr<ParticleSolver> solver = ParticleSolver::create(setup, options);
  const PrescribedMotion motion(setup->scene);
  solver->advance(solver->dt(), motion);
  const auto start = std::chrono::steady_clock::now();
  solver->advance(static_cast<double>(kTimedSteps) * solver->dt(), motion);
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - start;
  return {took.count() / kTimedSteps, solver->backend_name()};
}

std::string duration_text(double seconds) {
  if (seconds < 120) return strf("%.3g s", seconds);
  if (seconds < 7200) return strf("%.3g min", seconds / 60);
  return strf("%.3g h", seconds / 3600);
}

// One case's plan; returns the particle solver's estimated wall time for the case.
double print_case(const CaseSpec& spec, const Scenario& cs, Backend backend, std::map<std::string, StepTime>* timed) {
  const auto shared = std::make_shared<const SceneSetup>(cs.scene());  // the packing made once
  const SceneSetup& setup = *shared;
  const std::unique_ptr<StructuralModel> model = create_structural_model(cs);
  const TimeStepChoice& dt = setup.time_step;
  const CouplingPlan plan = plan_coupling(cs, *model, dt.dt);
  const bool named = !spec.label.empty() && spec.label != "case " + std::to_string(spec.index);
  std::printf("case %u%s: %zu particles; DEM step %s s (%s)\n", spec.index,
              named ? (" (" + spec.label + ")").c_str() : "", setup.particles.size(),
              six_digits(dt.dt).c_str(), dt.reason.c_str());
  const uint64_t steps_per_window = plan.exchanges_per_window * plan.dem_steps_per_exchange;
  std::printf("  %u DEM steps an exchange (%s); %llu exchanges a window of %s s; %u window(s)%s\n",
              plan.dem_steps_per_exchange, plan.reason.c_str(),
              static_cast<unsigned long long>(plan.exchanges_per_window),
              six_digits(static_cast<double>(plan.exchanges_per_window) * plan.interval).c_str(), plan.windows,
              cs.control().has_amplitude_control()
                  ? strf(", up to %u an operating point under amplitude control",
                         cs.control().amplitude_control().max_windows() > 0
                             ? cs.control().amplitude_control().max_windows()
                             : 200u)
                        .c_str()
                  : "");
  if (setup.particles.empty()) {
    std::printf("  no particles: the structure alone\n");
    return 0;
  }
  const std::string key = cs.scene().SerializeAsString();
  if (!timed->count(key)) (*timed)[key] = time_steps(shared, backend);
  const StepTime& t = timed->at(key);
  const double window = t.seconds * static_cast<double>(steps_per_window);
  std::printf("  particle solver on %s: %s a step (%llu steps timed here) -> %s a window, %s for %u "
              "window(s) (a bed at rest: shaken, it takes more), not counting the exchanges' round trips "
              "(about 0.1-1 ms each: docs/PERFORMANCE.md)\n",
              t.backend.c_str(), duration_text(t.seconds).c_str(), static_cast<unsigned long long>(kTimedSteps),
              duration_text(window).c_str(), duration_text(window * plan.windows).c_str(), plan.windows);
  return window * plan.windows;
}

// A scene (pdsim-dem's input): its particles, step and steps, and the particle solver's time.
int validate_scene(const std::string& path, Backend backend) {
  Scene scene;
  try {
    scene = load_scene_file(path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdsim validate: %s\n", e.what());
    return 2;
  }
  const auto shared = std::make_shared<const SceneSetup>(scene);
  const SceneSetup& setup = *shared;
  const TimeStepChoice& dt = setup.time_step;
  const double steps = std::round(scene.duration() / dt.dt);
  std::printf("%s: a valid scene (pdsim-dem run); %zu particles; step %s s (%s); %.0f steps for %s s\n",
              path.c_str(), setup.particles.size(), six_digits(dt.dt).c_str(), dt.reason.c_str(), steps,
              six_digits(scene.duration()).c_str());
  if (setup.particles.empty()) return 0;
  const StepTime t = time_steps(shared, backend);
  std::printf("particle solver on %s: %s a step (%llu steps timed here) -> about %s (a bed at rest: "
              "shaken, it takes more), settling and output not counted\n",
              t.backend.c_str(), duration_text(t.seconds).c_str(), static_cast<unsigned long long>(kTimedSteps),
              duration_text(t.seconds * steps).c_str());
  return 0;
}

// Whether the file's text is a scene rather than a scenario: it parses as one and not as the other.
bool is_scene_file(const std::string& path) {
  const std::string text = read_input_file(path, "scenario");
  try {
    (void)parse_scenario_text(text, path);
    return false;
  } catch (const std::exception&) {
  }
  try {
    (void)parse_scene_text(text, path);
    return true;
  } catch (const std::exception&) {
    return false;  // neither: the scenario's own message says what is wrong
  }
}

}  // namespace

int validate_scenario(const std::string& path, const std::string& backend_name) {
  Scenario scenario;
  Backend backend;
  try {
    backend = parse_backend(backend_name);
    if (is_scene_file(path)) return validate_scene(path, backend);
    scenario = load_scenario_file(path);
    check_cases_can_start(scenario, path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdsim validate: %s\n", e.what());
    return 2;
  }
  const std::vector<CaseSpec> specs = case_specs(scenario);
  std::printf("%s: a valid scenario (pdsim run); %zu case(s)\n", path.c_str(), specs.size());
  std::map<std::string, StepTime> timed;  // cases that differ in their level share a scene
  double total = 0;
  try {
    for (const CaseSpec& spec : specs) total += print_case(spec, load_case_scenario(path, spec.index), backend, &timed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdsim validate: %s\n", e.what());
    return 2;
  }
  std::printf("particle solvers: about %s of wall time in all, the cases run control.concurrent_cases "
              "at a time (pdsim run's default: one per core or device)\n",
              duration_text(total).c_str());
  return 0;
}

}  // namespace pdsim::orchestrator
