#include "process/spawn.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace pdsim::process {
namespace {

// What failed in the child before exec, reported to the parent through a close-on-exec pipe.
enum ChildStep : int { kSetpgid = 1, kRedirect, kPassFd, kChdir, kExec };

const char* step_name(int step) {
  switch (step) {
    case kSetpgid:
      return "setpgid";
    case kRedirect:
      return "redirecting its standard streams";
    case kPassFd:
      return "passing a descriptor";
    case kChdir:
      return "chdir";
    default:
      return "exec";
  }
}

struct ChildFailure {
  int step;
  int error;
};

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> out;
  for (std::string& s : strings) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

// Everything the child does between fork and exec, prepared before fork: a child of a threaded
// process may call only async-signal-safe functions (no allocation, no locks).
struct ChildPlan {
  const char* program;
  char* const* argv;
  char* const* envp;
  const char* work_dir;  // nullptr: stay
  int streams[3];        // the sources of 0, 1, 2; -1: inherited
  bool own_group;
  const int* keep;  // sorted: the passed descriptors and the report pipe
  size_t keep_count;
  const int* pass;
  size_t pass_count;
  int report;  // write end of the report pipe (close-on-exec)
  int max_fd;  // for the close() loop where close_range is missing
};

[[noreturn]] void child_fail(const ChildPlan& p, int step) {
  const ChildFailure failure{step, errno};
  ssize_t ignored = ::write(p.report, &failure, sizeof failure);
  (void)ignored;
  _exit(127);
}

void close_between(int low, int high, int max_fd) {
  if (low > high) return;
  if (::close_range(static_cast<unsigned>(low), static_cast<unsigned>(high), 0) == 0) return;
  for (int fd = low; fd <= std::min(high, max_fd); ++fd) ::close(fd);
}

// Every descriptor above 2 but the kept ones.
void close_the_rest(const ChildPlan& p) {
  int low = 3;
  for (size_t i = 0; i < p.keep_count; ++i) {
    close_between(low, p.keep[i] - 1, p.max_fd);
    low = p.keep[i] + 1;
  }
  close_between(low, INT_MAX, p.max_fd);
}

[[noreturn]] void run_child(const ChildPlan& p) {
  if (p.own_group && ::setpgid(0, 0) != 0) child_fail(p, kSetpgid);
  for (int target = 0; target < 3; ++target) {
    const int source = p.streams[target];
    if (source < 0) continue;
    // dup2 onto itself keeps close-on-exec: clear the flag instead.
    const int r = source == target ? ::fcntl(target, F_SETFD, 0) : ::dup2(source, target);
    if (r < 0) child_fail(p, kRedirect);
  }
  for (size_t i = 0; i < p.pass_count; ++i)
    if (::fcntl(p.pass[i], F_SETFD, 0) != 0) child_fail(p, kPassFd);
  close_the_rest(p);
  if (p.work_dir != nullptr && ::chdir(p.work_dir) != 0) child_fail(p, kChdir);
  ::execve(p.program, p.argv, p.envp);
  child_fail(p, kExec);
}

bool is_executable_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
}

}  // namespace

UniqueFd& UniqueFd::operator=(UniqueFd&& other) noexcept {
  if (this != &other) {
    reset();
    fd_ = other.release();
  }
  return *this;
}

int UniqueFd::release() {
  const int fd = fd_;
  fd_ = -1;
  return fd;
}

void UniqueFd::reset() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

UniqueFd open_output_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write `" + path + "`: " + std::strerror(errno));
  return UniqueFd(fd);
}

pid_t spawn(const std::vector<std::string>& argv, const SpawnOptions& options) {
  if (argv.empty()) throw std::invalid_argument("spawn: an empty argument vector");
  for (int fd : options.pass_fds)
    if (fd <= 2)
      throw std::invalid_argument("spawn: descriptor " + std::to_string(fd) +
                                  " is a standard stream, not one to pass");
  std::vector<std::string> arguments = argv;
  std::vector<std::string> environment;
  if (options.environment) {
    environment = *options.environment;
  } else {
    for (char** e = environ; *e != nullptr; ++e) environment.emplace_back(*e);
  }
  const std::vector<char*> argv_pointers = pointers(arguments);
  const std::vector<char*> envp_pointers = pointers(environment);
  UniqueFd null_input;
  if (options.stdin_null) {
    null_input = UniqueFd(::open("/dev/null", O_RDONLY | O_CLOEXEC));
    if (null_input.get() < 0)
      throw std::runtime_error(std::string("cannot open /dev/null: ") + std::strerror(errno));
  }
  int report_pipe[2];
  if (::pipe2(report_pipe, O_CLOEXEC) != 0)
    throw std::runtime_error("cannot start " + argv[0] + ": pipe: " + std::strerror(errno));
  UniqueFd report_read(report_pipe[0]), report_write(report_pipe[1]);
  // Above the standard streams, which the child's redirections overwrite.
  if (report_write.get() <= 2)
    report_write = UniqueFd(::fcntl(report_write.get(), F_DUPFD_CLOEXEC, 3));
  std::vector<int> keep = options.pass_fds;
  keep.push_back(report_write.get());
  std::sort(keep.begin(), keep.end());
  keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
  const long open_max = ::sysconf(_SC_OPEN_MAX);
  const ChildPlan plan{argv[0].c_str(),
                       argv_pointers.data(),
                       envp_pointers.data(),
                       options.work_dir.empty() ? nullptr : options.work_dir.c_str(),
                       {options.stdin_null ? null_input.get() : options.stdin_fd, options.stdout_fd,
                        options.stderr_fd},
                       options.own_process_group,
                       keep.data(),
                       keep.size(),
                       options.pass_fds.data(),
                       options.pass_fds.size(),
                       report_write.get(),
                       open_max > 0 && open_max < INT_MAX ? static_cast<int>(open_max) : 65536};
  const pid_t pid = ::fork();
  if (pid < 0)
    throw std::runtime_error("cannot start " + argv[0] + ": fork: " + std::strerror(errno));
  if (pid == 0) run_child(plan);
  report_write.reset();
  ChildFailure failure{};
  ssize_t got;
  do {
    got = ::read(report_read.get(), &failure, sizeof failure);
  } while (got < 0 && errno == EINTR);
  if (got <= 0) return pid;  // end of file: exec closed the pipe, the program runs
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  std::string where = step_name(failure.step);
  if (failure.step == kChdir) where += " " + options.work_dir;
  throw std::runtime_error("cannot start " + argv[0] + ": " + where + ": " +
                           std::strerror(failure.error));
}

std::optional<int> poll_exit(pid_t pid) {
  int status = 0;
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return status;
    if (r == 0) return std::nullopt;
    if (errno != EINTR)
      throw std::runtime_error("waitpid " + std::to_string(pid) + ": " + std::strerror(errno));
  }
}

std::optional<int> wait_exit(pid_t pid, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (const std::optional<int> status = poll_exit(pid)) return status;
    if (std::chrono::steady_clock::now() >= deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

int stop(pid_t pid, std::chrono::milliseconds grace, bool group) {
  if (const std::optional<int> status = poll_exit(pid)) return *status;
  const pid_t target = group ? -pid : pid;
  if (grace.count() > 0) {
    ::kill(target, SIGTERM);
    ::kill(target, SIGCONT);
    if (const std::optional<int> status = wait_exit(pid, grace)) return *status;
  }
  ::kill(target, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

int run_to_end(const std::vector<std::string>& argv, const SpawnOptions& options,
               std::chrono::milliseconds timeout) {
  const pid_t pid = spawn(argv, options);
  if (const std::optional<int> status = wait_exit(pid, timeout)) return *status;
  stop(pid, std::chrono::milliseconds(1000), options.own_process_group);
  char limit[32];
  std::snprintf(limit, sizeof limit, "%.3g s", std::chrono::duration<double>(timeout).count());
  throw std::runtime_error(argv[0] + " did not finish within " + limit + "; stopped");
}

std::string describe_exit(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status))
    return "was killed by signal " + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  return "stopped (status " + std::to_string(status) + ")";
}

bool succeeded(int status) { return WIFEXITED(status) && WEXITSTATUS(status) == 0; }

std::string find_program(const std::string& name, const std::string& search_path) {
  if (name.empty()) return "";
  if (name.find('/') != std::string::npos) return is_executable_file(name) ? name : "";
  for (size_t start = 0; start <= search_path.size();) {
    const size_t end = search_path.find(':', start);
    const std::string dir =
        search_path.substr(start, end == std::string::npos ? std::string::npos : end - start);
    // An empty entry would mean the working directory: never searched.
    if (!dir.empty() && is_executable_file(dir + "/" + name)) return dir + "/" + name;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

std::string find_program(const std::string& name) {
  const char* path = std::getenv("PATH");
  return find_program(name, path != nullptr ? path : "/usr/bin:/bin");
}

}  // namespace pdsim::process
