// What every service process does around its work: one participant of the run, its
// ServiceStatus (transient-local, so the orchestrator sees the latest), the wait for its
// CaseAssignment, and the STOP command watch.
#pragma once

#include <sys/types.h>

#include <exception>
#include <functional>
#include <memory>
#include <string>

#include "cosim/service_args.h"
#include "transport/transport.h"

namespace pdsim::cosim {

// The exit code a service's failure means for the run (its own and ServiceStatus.exit_code): 2
// for a file (a checkpoint it cannot use, a write that failed: files/file_errors.h), else 1.
uint32_t failure_code(const std::exception& e);

// A reader that takes only this case's messages (its user data names the case).
transport::ReaderOptions for_case(uint32_t case_id);

class ServiceBase {
 public:
  ServiceBase(const ServiceArgs& args, wire::Role role);

  // `exit_code`: with FAILED, what the failure means for the run (wire.proto ServiceStatus).
  void status(wire::ServiceStatus::State state, uint64_t step, const std::string& message, uint32_t exit_code = 0);
  // This service's assignment (its scene_path is the validated scenario file).
  wire::CaseAssignment await_assignment();
  // True once the orchestrator sent STOP for this case.
  bool stop_requested();
  // Throws transport::PeerLostError once the orchestrator is gone: the process that started
  // this service ended (it was re-parented: at once) or, for one started by hand, its
  // WindowCommand writer lost liveliness. Every wait and the settling check it, so no service
  // runs on as an orphan.
  void throw_if_orchestrator_gone();
  // The same as a wait's stop callback: it throws rather than asking the wait to stop.
  std::function<bool()> orchestrator_watch();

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
  pid_t orchestrator_pid_ = 0;  // the parent that started this service (0: started by hand)
};

}  // namespace pdsim::cosim
