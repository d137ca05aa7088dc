#include "cosim/service_base.h"

#include "cosim/await.h"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>

#include "files/file_errors.h"

namespace pdsim::cosim {

transport::ReaderOptions for_case(uint32_t case_id) {
  transport::ReaderOptions o;
  o.case_id = case_id;
  return o;
}

namespace {
// The orchestrator that started this service: its pid, when it is this process's parent (0
// for a service started by hand, which the lease alone judges).
pid_t parent_orchestrator() {
  const char* pid = std::getenv(kOrchestratorPidVariable);
  if (!pid) return 0;
  const pid_t orchestrator = static_cast<pid_t>(std::atol(pid));
  return orchestrator == getppid() ? orchestrator : 0;
}

// Started by `pdsim run`: a peer counts as running while the orchestrator does, since the
// orchestrator sees a real death through waitpid and ends the case (its parent changes the
// moment it dies, even before anyone reaps it).
void trust_orchestrator_for_peers() {
  const pid_t orchestrator = parent_orchestrator();
  if (orchestrator == 0) return;
  transport::set_peer_running_check([orchestrator](const std::string&) { return getppid() == orchestrator; });
}

// DDS must be configured before the participant exists: the member initialiser's first step.
std::string configured_run_id(const ServiceArgs& args) {
  transport::configure_dds(args.dds_config);
  trust_orchestrator_for_peers();
  return args.run_id;
}
}  // namespace

uint32_t failure_code(const std::exception& e) {
  return dynamic_cast<const BadFileError*>(&e) != nullptr || dynamic_cast<const FileWriteError*>(&e) != nullptr ? 2 : 1;
}

ServiceBase::ServiceBase(const ServiceArgs& args, wire::Role role)
    : args_(args),
      role_(role),
      participant_(configured_run_id(args), args.service, args.secret),
      status_(participant_),
      assignments_(participant_, for_case(args.case_id)),
      commands_(participant_, for_case(args.case_id)),
      orchestrator_pid_(parent_orchestrator()) {}

void ServiceBase::status(wire::ServiceStatus::State state, uint64_t step, const std::string& message,
                         uint32_t exit_code) {
  wire::ServiceStatus s;
  *s.mutable_header() = participant_.header(args_.case_id, step);
  s.set_role(role_);
  s.set_state(state);
  s.set_message(message);
  s.set_exit_code(exit_code);
  status_.write(s);
}

wire::CaseAssignment ServiceBase::await_assignment() {
  const auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(args_.assignment_timeout));
  return *await_message<wire::CaseAssignment>(
      assignments_, args_.run_id, kOrchestratorService, args_.case_id, 0, "CaseAssignment for " + args_.service,
      [&](const wire::CaseAssignment& a) { return a.service() == args_.service; }, timeout, orchestrator_watch());
}

void ServiceBase::throw_if_orchestrator_gone() {
  if (orchestrator_pid_ != 0 && getppid() != orchestrator_pid_)
    throw transport::PeerLostError("the orchestrator (pid " + std::to_string(orchestrator_pid_) +
                                   ") is gone: this service was re-parented");
  if (commands_.peer_gone())
    throw transport::PeerLostError("the orchestrator is gone (its WindowCommand writer lost liveliness)");
}

std::function<bool()> ServiceBase::orchestrator_watch() {
  return [this] {
    throw_if_orchestrator_gone();
    return false;
  };
}

bool ServiceBase::stop_requested() {
  if (!stop_)
    for (const wire::WindowCommand& c : commands_.take())
      if (c.action() == wire::WindowCommand::STOP) stop_ = true;
  return stop_;
}

}  // namespace pdsim::cosim
