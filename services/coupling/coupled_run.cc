#include "coupling/coupled_run.h"

#include <algorithm>
#include <cmath>

#include "structure/registry.h"
#include "dem/core/ledger_check.h"
#include "dem/core/settling.h"
#include "dem/core/time_step.h"
#include "dem/scene/value_range.h"

namespace pdsim {
namespace {

// 1000 exchanges per period keep the one-interval lag of the wrench a phase error below
// pi/1000 rad at that period; 64 steps (one contact duration at the default dt = t_c/64) is
// enough to amortise an exchange's message latency against the DEM work.
constexpr double kExchangesPerPeriod = 1000;
constexpr uint32_t kMaxAutoSteps = 64;

double window_length(const Scenario& s, const StructuralModel& model) {
  const double f = model.excitation().frequency;
  const uint32_t periods = std::max<uint32_t>(1, s.control().periods_per_window());
  return f > 0 ? periods / f : s.control().window_duration();
}

// The excitation frequency, or the sweep's highest: the exchange interval is fixed for a run.
double highest_frequency(const Scenario& s, const StructuralModel& model) {
  double f = model.excitation().frequency;
  const FrequencySweep& sweep = s.control().sweep();
  if (sweep.has_range()) f = std::max({f, sweep.range().start(), sweep.range().stop()});
  for (double hz : sweep.list().hz()) f = std::max(f, hz);
  return f;
}

}  // namespace

uint32_t auto_dem_steps_per_exchange(double dem_dt, double shortest_period) {
  if (!(shortest_period > 0)) return kMaxAutoSteps;
  const double n = std::floor(shortest_period / (kExchangesPerPeriod * dem_dt));
  return static_cast<uint32_t>(std::clamp(n, 1.0, static_cast<double>(kMaxAutoSteps)));
}

CouplingPlan plan_coupling(const Scenario& s, const StructuralModel& model, double dem_dt) {
  CouplingPlan plan;
  plan.scheme = s.coupling().scheme() == Coupling::PARALLEL ? CouplingSchemeKind::kParallel
                                                             : CouplingSchemeKind::kSerial;
  if (s.coupling().dem_steps_per_exchange() > 0) {
    plan.dem_steps_per_exchange = s.coupling().dem_steps_per_exchange();
    plan.reason = "given (coupling.dem_steps_per_exchange)";
  } else if (model.longest_exchange_interval() > 0) {
    // The model knows the interval its accuracy allows (gear: exchanges per mesh period).
    const double n = std::floor(model.longest_exchange_interval() / dem_dt * (1 + 1e-12));
    plan.dem_steps_per_exchange = static_cast<uint32_t>(std::clamp(n, 1.0, 1e6));
    plan.reason = "automatic: the structure's longest exchange interval";
  } else {
    const double f = highest_frequency(s, model);
    double shortest = model.shortest_period();
    if (f > 0) shortest = shortest > 0 ? std::min(shortest, 1 / f) : 1 / f;
    plan.dem_steps_per_exchange = auto_dem_steps_per_exchange(dem_dt, shortest);
    plan.reason = "automatic: >= 1000 exchanges per shortest period, at most 64 DEM steps";
  }
  plan.interval = plan.dem_steps_per_exchange * dem_dt;
  const double window = window_length(s, model);
  const double exchanges = std::max(1.0, std::round(window / plan.interval));
  const double settling = std::round(settling_time_limit(s.scene()) / dem_dt);
  // One window alone may be absurd (periods_per_window: 4e9), before the count of windows is.
  const std::string per_window = s.control().window_duration() > 0 && model.excitation().frequency <= 0
                                     ? "control.window_duration" : "control.periods_per_window";
  check_step_count(settling + exchanges * plan.dem_steps_per_exchange, dem_dt, s.scene(), per_window,
                   per_window == "control.window_duration" ? number_text(s.control().window_duration())
                                                           : std::to_string(s.control().periods_per_window()),
                   "one window of " + rounded_text(exchanges, 3) + " exchanges of " +
                       std::to_string(plan.dem_steps_per_exchange) + " DEM steps");
  plan.exchanges_per_window = static_cast<uint64_t>(exchanges);
  const double span = exchanges * plan.interval;
  std::string field = "control.windows", value = std::to_string(s.control().windows());
  double windows = s.control().windows();
  if (s.control().length_case() != Control::kWindows) {
    const bool control = s.control().length_case() == Control::kDuration;
    const double duration = control ? s.control().duration() : s.scene().duration();
    field = control ? "control.duration" : "scene.duration";
    value = number_text(duration);
    windows = std::max(1.0, std::ceil(duration / span - 1e-9));
  }
  check_step_count(settling + windows * exchanges * plan.dem_steps_per_exchange, dem_dt, s.scene(), field, value,
                   rounded_text(settling * dem_dt, 3) + " s of settling and " + rounded_text(windows, 3) +
                       " windows of " + rounded_text(exchanges, 3) + " exchanges of " +
                       std::to_string(plan.dem_steps_per_exchange) + " DEM steps");
  plan.windows = static_cast<uint32_t>(windows);
  return plan;
}

CoupledRun::CoupledRun(const Scenario& scenario, const SolverOptions& options)
    : solver_(ParticleSolver::create(scenario.scene(), options)) {
  std::unique_ptr<StructuralModel> model = create_structural_model(scenario);
  plan_ = plan_coupling(scenario, *model, solver_->dt());
  structure_ = std::make_unique<StructureSide>(std::move(model), scenario.scene().body_size(), plan_.interval);
  dem_ = std::make_unique<DemSide>(*solver_, plan_.interval);
  if (scenario.structure().has_prescribed()) dem_->follow_scene_motion(scenario.scene());
  particles_ = std::make_unique<DemHandshake>(*dem_, plan_.scheme, structure_->iterates(), false);
  const std::vector<BodyWrench> settled = dem_->settle(scenario.scene());
  kin_ = structure_->start(settled);
  wrench_.mean = settled;
  wrench_.end = settled;
  particles_->start(kin_, wrench_);
}

double CoupledRun::particle_energy() const { return mechanical_energy(dem_->ledger()); }

void CoupledRun::exchange() {
  WrenchSample w = wrench_;
  KinematicsSample next = structure_exchange(
      *structure_, kin_, &w,
      [&](const KinematicsSample& trial) { return answer_directly(*particles_, kin_, trial); });
  particles_->finish_step();  // the structure accepted its last iterate
  const std::vector<double> measured = structure().measured();
  ledger_->add_exchange(next.time, structure(), w.losses);
  if (observer_) {
    const int body = structure().bodies().at(0).scene_body;
    observer_({next.step, next.time, measured, next.bodies.at(static_cast<size_t>(body)),
               w.mean.at(static_cast<size_t>(body))});
  }
  kin_ = std::move(next);
  wrench_ = std::move(w);
}

WindowSummary CoupledRun::run_window() { return run_window(plan_.exchanges_per_window); }

WindowSummary CoupledRun::run_window(const WindowRequest& request) {
  const Excitation now = structure().excitation();
  if (request.amplitude != now.amplitude || request.frequency != now.frequency)
    structure().set_excitation(request.amplitude, request.frequency);
  return run_window(request.exchanges);
}

WindowSummary CoupledRun::run_window(uint64_t exchanges) {
  ledger_ = std::make_unique<WindowLedger>(structure(), kin_.time);
  ledger_->set_particle_energy_start(particle_energy());
  for (uint64_t i = 0; i < exchanges; ++i) exchange();
  const WindowSummary w = ledger_->finish(window_++, structure(), kin_.time, dem_->ledger());
  ledger_.reset();
  return w;
}

}  // namespace pdsim
