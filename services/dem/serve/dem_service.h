// The particle solver as a DDS service: one case of a run, serial or parallel coupling.
#pragma once

#include "cosim/service_base.h"

namespace pdsim {
class BatchHost;
}

namespace pdsim::cosim {

// Runs the assigned case to the orchestrator's STOP; returns the exit code (0 done, 1 failed:
// a peer lost or timed out, 3 a guard stopped the solver). FAILED status says why.
// `host`: the process hosts several cases (--case N,M,...), this one among them; its solver is
// then a member of their batch where the cases advance in step (dem/core/batch_host.h).
int serve_dem(const ServiceArgs& args, BatchHost* host = nullptr);

}  // namespace pdsim::cosim
