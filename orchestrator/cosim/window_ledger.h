// One window's statistics on the structure side of a DDS run: what CoupledRun::run_window
// computes in one process, fed exchange by exchange with the Wrench messages' ledgers, with
// the same arithmetic in the same order (the DDS run equals the in-process one bit for bit).
#pragma once

#include <vector>

#include "adapters/sdk/structural_model.h"
#include "cosim.pb.h"
#include "results.pb.h"
#include "scenario.pb.h"
#include "wire.pb.h"

namespace pdsim::cosim {

class WindowLedger {
 public:
  // At the window's start: the structure's energy and excitation now, t_start.
  WindowLedger(const StructuralModel& structure, double t_start);

  void set_particle_energy_start(double energy) { particle_start_ = energy; }
  // One exchange: t_k+1, the first measured output at t_k+1, the Wrench(k+1) ledger.
  void add_exchange(double time, double measured, const EnergyLedger& interval);
  WindowRecord finish(uint32_t index, const StructuralModel& structure, double t_end,
                      double particle_energy_end) const;

 private:
  StructureEnergy start_;
  Excitation excitation_;
  double t_start_;
  double particle_start_ = 0;
  EnergyLedger losses_;
  std::vector<double> times_, values_;
};

// The protocol's WindowReport (wire.proto) of a window's record.
wire::WindowReport window_report(const WindowResult& result);

}  // namespace pdsim::cosim
