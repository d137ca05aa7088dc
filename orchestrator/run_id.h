// A run's id, `<scenario name>-<orchestrator pid>-<8 hex digits>`: the DDS partition of the run
// (two runs on one host never see each other) and, for `pdsim monitor`, where to look whether
// the run's orchestrator still runs on this host.
#pragma once

#include <sys/types.h>

#include <string>

namespace pdsim::orchestrator {

// A fresh id for a run of this scenario, by this process.
std::string make_run_id(const std::string& scenario_name);
// The orchestrator's pid the id names; 0 when `run_id` is not of that form.
pid_t orchestrator_pid_of(const std::string& run_id);
// True while process `pid` exists on this host (another user's counts too).
bool process_running(pid_t pid);

}  // namespace pdsim::orchestrator
