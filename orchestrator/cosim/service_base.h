// What every service process does around its work: one participant of the run, its
// ServiceStatus (transient-local, so the orchestrator sees the latest), the wait for its
// CaseAssignment, and the STOP command watch.
#pragma once

#include <exception>
#include <memory>
#include <string>

#include "cosim/service_args.h"
#include "transport/transport.h"

namespace pdsim::cosim {

// The exit code a service's failure means for the run (its own and ServiceStatus.exit_code): 2
// for a file (a checkpoint it cannot use, a write that failed: files/file_errors.h), else 1.
uint32_t failure_code(const std::exception& e);

class ServiceBase {
 public:
  ServiceBase(const ServiceArgs& args, wire::Role role);

  // `exit_code`: with FAILED, what the failure means for the run (wire.proto ServiceStatus).
  void status(wire::ServiceStatus::State state, uint64_t step, const std::string& message, uint32_t exit_code = 0);
  // This service's assignment (its scene_path is the validated scenario file).
  wire::CaseAssignment await_assignment();
  // True once the orchestrator sent STOP for this case.
  bool stop_requested();

  transport::Participant& participant() { return participant_; }
  const ServiceArgs& args() const { return args_; }
  transport::Reader<wire::WindowCommand>& commands() { return commands_; }

 private:
  ServiceArgs args_;
  wire::Role role_;
  transport::Participant participant_;
  transport::Writer<wire::ServiceStatus> status_;
  transport::Reader<wire::CaseAssignment> assignments_;
  transport::Reader<wire::WindowCommand> commands_;
  bool stop_ = false;
};

}  // namespace pdsim::cosim
