#include "children.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <thread>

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

const Child& Children::start(const std::string& service, const std::string& program,
                             const std::vector<std::string>& args,
                             const std::vector<std::pair<std::string, std::string>>& env) {
  if (access(program.c_str(), X_OK) != 0)
    throw std::runtime_error("cannot start " + service + ": `" + program +
                             "` is not an executable (build it, or install it next to pdsim)");
  std::vector<std::string> argv_storage{program};
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  const std::vector<char*> argv = pointers(argv_storage);
  std::vector<std::string> env_storage = child_environment(env);
  const std::vector<char*> envp = pointers(env_storage);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start " + service + ": fork: " + std::strerror(errno));
  if (pid == 0) {
    execve(program.c_str(), argv.data(), envp.data());
    _exit(127);  // exec failed; the parent reports the exit status
  }
  children_.push_back({service, pid, false, 0});
  return children_.back();
}

std::optional<Child> Children::reap() {
  for (Child& c : children_) {
    if (c.exited) continue;
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
      c.exited = true;
      c.status = status;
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
