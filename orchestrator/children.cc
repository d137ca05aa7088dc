#include "children.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>

#include "cosim/service_args.h"

namespace pdsim::orchestrator {

std::string describe_exit(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" + strsignal(WTERMSIG(status)) + ")";
  return "stopped (status " + std::to_string(status) + ")";
}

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

// This process's environment with `env` set on top, as execve takes it. Built before fork: a
// child of a threaded process may call only async-signal-safe functions (no setenv) before exec.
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

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (std::string& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

}  // namespace

bool child_running(const std::string& service) {
  std::lock_guard<std::mutex> lock(g_running_mutex);
  return g_running.count(service) > 0;
}

const Child& Children::start(const std::string& service, const std::string& program,
                             const std::vector<std::string>& args,
                             const std::vector<std::pair<std::string, std::string>>& env) {
  if (access(program.c_str(), X_OK) != 0)
    throw std::runtime_error("cannot start " + service + ": `" + program +
                             "` is not an executable (build it, or install it next to pdsim)");
  std::vector<std::string> argv_storage{program};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  const std::vector<char*> argv = pointers(argv_storage);
  // The child trusts a lapsed lease of a peer only once this process is gone (peer_check.h).
  auto with_parent = env;
  with_parent.emplace_back(cosim::kOrchestratorPidVariable, std::to_string(getpid()));
  std::vector<std::string> env_storage = child_environment(with_parent);
  const std::vector<char*> envp = pointers(env_storage);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start " + service + ": fork: " + std::strerror(errno));
  if (pid == 0) {
    execve(program.c_str(), argv.data(), envp.data());
    _exit(127);  // exec failed; the parent reports the exit status
  }
  children_.push_back({service, pid, false, 0});
  mark_running(service);
  return children_.back();
}

std::optional<Child> Children::reap() {
  for (Child& c : children_) {
    if (c.exited) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
      c.exited = true;
      c.status = status;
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
