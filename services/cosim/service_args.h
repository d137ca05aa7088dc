// The command line every service process takes from the orchestrator (or a user starting one
// by hand): --run-id R --case N (--secret-fd N | --secret-file FILE) [--service NAME]
// [--dds-config FILE] [--backend B] [--restore PREFIX].
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "scenario.pb.h"
#include "transport/run_secret.h"

namespace pdsim::cosim {

// Set by the orchestrator in every service it starts: its own pid. While that process runs,
// a service does not take a peer's lapsed liveliness lease for its death (transport/peer_check.h).
inline constexpr const char* kOrchestratorPidVariable = "PDSIM_ORCHESTRATOR_PID";

struct ServiceArgs {
  std::string run_id;
  uint32_t case_id = 0;
  // --case N,M,...: the cases one particle solver process hosts (pdsim run --batch), each in a
  // thread of its own, their scenes batched where they advance in step; case_id is the first.
  std::vector<uint32_t> cases{0};
  std::string service;     // default: the role's name ("dem-0", "adapter")
  std::string dds_config;  // empty: transport default (loopback)
  std::string backend = "auto";
  double assignment_timeout = 60;  // s to wait for the CaseAssignment
  // Start from the checkpoint <restore>.<service>.ckpt (a window's first step) instead of step 0
  // (`pdsim run --resume`, docs/cosim.md).
  std::string restore;
  // The run's secret, read at start-up from the pipe of --secret-fd (`pdsim run` passes one to
  // each service it starts) or from --secret-file (a service started by hand).
  transport::RunSecret secret{};
};

// Throws std::invalid_argument naming the bad flag (or saying why the secret is unusable).
ServiceArgs parse_service_args(int argc, char** argv, const std::string& default_service);

// The service's status line on the state topic; role/state are wire::ServiceStatus values.
inline constexpr const char* kDemService = "dem-0";
inline constexpr const char* kOrchestratorService = "orchestrator";
// The structural adapter's service name: "adapter-<model>" ("adapter-sdof").
std::string structure_service_name(const Scenario& scenario);
// How long a service waits for its peer's step: coupling.step_timeout (0: 30 s).
std::chrono::nanoseconds step_timeout(const Scenario& scenario);

}  // namespace pdsim::cosim
