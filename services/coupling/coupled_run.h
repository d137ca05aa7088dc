// The in-process co-simulation: a structural model, a particle solver and a coupling scheme in
// one process, window by window. It drives the step handshake (coupling/step_handshake.h) with
// its two halves linked by direct calls, as the two DDS processes drive it over messages.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "control/case_driver.h"
#include "coupling/dem_side.h"
#include "coupling/step_handshake.h"
#include "coupling/structure_side.h"
#include "coupling/window_ledger.h"
#include "scenario.pb.h"

namespace pdsim {

using WindowSummary = WindowRecord;  // scenario.proto: one row of windows.csv

// One exchange, for time series and tests.
struct ExchangeRecord {
  uint64_t step = 0;       // k+1
  double time = 0;         // t_k+1
  std::vector<double> measured;
  BodyKinematics body;     // the first structural body's kinematics at t_k+1
  BodyWrench wrench;       // the interval-mean wrench on that body over [t_k, t_k+1]
};

// The coupling's numbers derived from a scenario (exchange interval, window length).
struct CouplingPlan {
  CouplingSchemeKind scheme = CouplingSchemeKind::kSerial;
  uint32_t dem_steps_per_exchange = 1;
  double interval = 0;             // s
  uint64_t exchanges_per_window = 1;
  uint32_t windows = 1;
  std::string reason;              // how dem_steps_per_exchange was chosen
};

// Automatic n: the largest n <= 64 with at least 1000 exchanges per shortest structural or
// excitation period (0 periods: unknown, then n = 64).
uint32_t auto_dem_steps_per_exchange(double dem_dt, double shortest_period);
CouplingPlan plan_coupling(const Scenario& scenario, const StructuralModel& model, double dem_dt);

class CoupledRun {
 public:
  // The scenario must validate (load_scenario_file does). Settles the packing, preloads the
  // structure with the settled wrench and primes the solver at the structure's step 0.
  explicit CoupledRun(const Scenario& scenario, const SolverOptions& options = {});

  // Runs the next window with the current excitation (the plan's length); returns its summary.
  WindowSummary run_window();
  // Runs the next window with this excitation and length (the case driver's request).
  WindowSummary run_window(const WindowRequest& request);
  bool finished() const { return window_ >= plan_.windows; }

  // Called after every exchange (time series, tests).
  void on_exchange(std::function<void(const ExchangeRecord&)> observer) { observer_ = std::move(observer); }

  const CouplingPlan& plan() const { return plan_; }
  StructuralModel& structure() { return structure_->model(); }
  ParticleSolver& particles() { return *solver_; }
  uint64_t exchanges() const { return structure_->next_step(); }

 private:
  WindowSummary run_window(uint64_t exchanges);
  void exchange();  // one coupling step, k -> k+1
  double particle_energy() const;

  std::unique_ptr<ParticleSolver> solver_;
  std::unique_ptr<StructureSide> structure_;
  std::unique_ptr<DemSide> dem_;
  std::unique_ptr<DemHandshake> particles_;  // the particle solver's half of the handshake
  CouplingPlan plan_;
  KinematicsSample kin_;   // step k
  WrenchSample wrench_;    // step k (the interval ending at t_k)
  uint32_t window_ = 0;
  // Accumulated over the current window:
  std::unique_ptr<WindowLedger> ledger_;  // the window being run
  std::function<void(const ExchangeRecord&)> observer_;
};

}  // namespace pdsim
