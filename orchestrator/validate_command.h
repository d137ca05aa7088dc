// `pdsim validate FILE [--backend auto|cpu|cuda]`: a scenario checked as `pdsim run` checks it
// (or a scene as `pdsim-dem run` does), then its plan, starting nothing: per case the particles,
// the time step and why, the DEM steps an exchange and why, the exchanges a window and the
// windows, and the particle solver's wall time on this machine and backend, from a few of its
// steps timed here.
#pragma once

#include <string>

namespace pdsim::orchestrator {

// Exit codes: 0 valid (the plan printed), 2 bad input (the messages name the field, the value
// and the fix, as `pdsim run` would have printed them).
int validate_scenario(const std::string& path, const std::string& backend);  // or a scene

}  // namespace pdsim::orchestrator
