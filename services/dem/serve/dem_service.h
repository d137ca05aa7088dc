// The particle solver as a DDS service: one case of a run, serial or parallel coupling.
#pragma once

#include "cosim/service_base.h"

namespace pdsim::cosim {

// Runs the assigned case to the orchestrator's STOP; returns the exit code (0 done, 1 failed:
// a peer lost or timed out, 3 a guard stopped the solver). FAILED status says why.
int serve_dem(const ServiceArgs& args);

}  // namespace pdsim::cosim
