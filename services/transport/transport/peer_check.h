// A lapsed liveliness lease is not always a dead peer: on a loaded host (2 cores, builds and
// several runs at once) the lease of a live process can expire before its DDS threads run.
// A process that can tell whether its peers still run installs a check; a reader then calls
// its peer gone only when the lease lapsed *and* the check says the process has ended.
//   the orchestrator: its own children (waitpid tells it of a real death at once);
//   a service it started: the orchestrator's process (it ends the case if a sibling dies).
// Without a check (tools, tests, services started by hand) the lease alone decides.
#pragma once

#include <functional>
#include <string>

namespace pdsim::transport {

// True while the process behind the writer of `service` still runs.
using PeerRunningCheck = std::function<bool(const std::string& service)>;

// Process-wide; set once at start-up, before any reader waits.
void set_peer_running_check(PeerRunningCheck check);
// The check's answer for `service`; false when no check is installed.
bool peer_still_running(const std::string& service);

}  // namespace pdsim::transport
