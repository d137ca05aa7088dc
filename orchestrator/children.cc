#include "children.h"

#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "cosim/service_args.h"
#include "process/spawn.h"

namespace pdsim::orchestrator {

Children::~Children() { stop(std::chrono::milliseconds(0)); }

std::string Children::executable_dir() {
  return std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
}

namespace {

// The services of every started child not yet reaped, over all cases of the run.
std::mutex g_running_mutex;
std::multiset<std::string> g_running;

void mark_running(const std::string& service) {
  std::lock_guard<std::mutex> lock(g_running_mutex);
  g_running.insert(service);
}

void mark_ended(const std::string& service) {
  std::lock_guard<std::mutex> lock(g_running_mutex);
  const auto it = g_running.find(service);
  if (it != g_running.end()) g_running.erase(it);
}

// This process's environment with `env` set on top, as execve takes it.
std::vector<std::string> child_environment(const std::vector<std::pair<std::string, std::string>>& env) {
  std::vector<std::string> out;
  for (char** e = environ; *e; ++e) {
    const std::string entry = *e;
    bool replaced = false;
    for (const auto& [name, value] : env) replaced |= entry.rfind(name + "=", 0) == 0;
    if (!replaced) out.push_back(entry);
  }
  for (const auto& [name, value] : env) out.push_back(name + "=" + value);
  return out;
}

}  // namespace

bool child_running(const std::string& service) {
  std::lock_guard<std::mutex> lock(g_running_mutex);
  return g_running.count(service) > 0;
}

const Child& Children::start(const std::string& service, const std::string& program,
                             const std::vector<std::string>& args,
                             const std::vector<std::pair<std::string, std::string>>& env,
                             const std::vector<int>& pass_fds) {
  if (access(program.c_str(), X_OK) != 0)
    throw std::runtime_error("cannot start " + service + ": `" + program +
                             "` is not an executable (build it, or install it next to pdsim)");
  std::vector<std::string> argv{program};
  argv.insert(argv.end(), args.begin(), args.end());
  // The child trusts a lapsed lease of a peer only once this process is gone (peer_check.h).
  auto with_parent = env;
  with_parent.emplace_back(cosim::kOrchestratorPidVariable, std::to_string(getpid()));
  process::SpawnOptions options;
  options.environment = child_environment(with_parent);
  options.pass_fds = pass_fds;
  pid_t pid = -1;
  try {
    pid = process::spawn(argv, options);
  } catch (const std::exception& e) {
    throw std::runtime_error(service + ": " + e.what());
  }
  children_.push_back({service, pid, false, 0});
  mark_running(service);
  return children_.back();
}

std::optional<Child> Children::reap() {
  for (Child& c : children_) {
    if (c.exited) continue;
    if (const std::optional<int> status = process::poll_exit(c.pid)) {
      c.exited = true;
      c.status = *status;
      mark_ended(c.service);
      return c;
    }
  }
  return std::nullopt;
}

std::vector<std::string> Children::stop(std::chrono::milliseconds grace) {
  auto all_exited = [this](std::chrono::milliseconds within) {
    const auto deadline = std::chrono::steady_clock::now() + within;
    for (;;) {
      while (reap()) {}
      bool running = false;
      for (const Child& c : children_) running |= !c.exited;
      if (!running) return true;
      if (std::chrono::steady_clock::now() >= deadline) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  };
  std::vector<std::string> signalled;
  if (all_exited(grace)) return signalled;
  for (const Child& c : children_)
    if (!c.exited) {
      kill(c.pid, SIGTERM);
      kill(c.pid, SIGCONT);  // a SIGSTOPped service must run to see SIGTERM
      signalled.push_back(c.service);
    }
  if (all_exited(std::chrono::milliseconds(1000))) return signalled;
  for (const Child& c : children_)
    if (!c.exited) kill(c.pid, SIGKILL);
  all_exited(std::chrono::milliseconds(1000));
  return signalled;
}

}  // namespace pdsim::orchestrator
