// The service processes the orchestrator launches: fork/exec of a binary next to its own
// executable, a non-blocking check for their exit, and a clean stop (wait, then SIGTERM,
// then SIGKILL) so that no service outlives its run.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pdsim::orchestrator {

struct Child {
  std::string service;  // "dem-0", "adapter-sdof"
  pid_t pid = -1;
  bool exited = false;
  int status = 0;       // waitpid's
};

// True while a child started for `service` (in any case of this run) has not been reaped: its
// writers' lapsed lease is then load, not death (a death is seen by waitpid in reap()).
bool child_running(const std::string& service);

class Children {
 public:
  ~Children();  // stops whatever still runs
  // The directory of the running executable (where the service binaries are built/installed).
  static std::string executable_dir();
  // Starts `program` (a path) with `args` and this process's environment, `env` (NAME, value)
  // set on top (device placement: CUDA_VISIBLE_DEVICES); `pass_fds` are inherited (the run's
  // secret), no other descriptor above 2 is. Throws std::runtime_error if it cannot be started.
  const Child& start(const std::string& service, const std::string& program, const std::vector<std::string>& args,
                     const std::vector<std::pair<std::string, std::string>>& env = {},
                     const std::vector<int>& pass_fds = {});
  // The first child that exited since the last call (without blocking), if any.
  std::optional<Child> reap();
  // Waits up to `grace` for every child to exit by itself, then SIGTERM (+SIGCONT for a
  // stopped one), then SIGKILL after another second. Returns the services that had to be
  // signalled.
  std::vector<std::string> stop(std::chrono::milliseconds grace);

 private:
  std::vector<Child> children_;
};

}  // namespace pdsim::orchestrator
