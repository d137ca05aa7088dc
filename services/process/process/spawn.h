// Child processes from argument vectors: a string from a scenario or a command line is passed
// as one argument, never parsed by a shell. The child gets descriptors 0, 1, 2 and the ones
// named in SpawnOptions::pass_fds only, so a process holding DDS sockets does not hand them to
// gnuplot or MBDyn.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace pdsim::process {

// An owned file descriptor, closed on destruction.
class UniqueFd {
 public:
  UniqueFd() = default;
  explicit UniqueFd(int fd) : fd_(fd) {}
  ~UniqueFd() { reset(); }
  UniqueFd(UniqueFd&& other) noexcept : fd_(other.release()) {}
  UniqueFd& operator=(UniqueFd&& other) noexcept;
  UniqueFd(const UniqueFd&) = delete;
  UniqueFd& operator=(const UniqueFd&) = delete;

  int get() const { return fd_; }
  int release();
  void reset();

 private:
  int fd_ = -1;
};

// Opens `path` for writing (created 0644, truncated, close-on-exec); throws with errno's text.
UniqueFd open_output_file(const std::string& path);

struct SpawnOptions {
  // NAME=value entries; unset: this process's environment.
  std::optional<std::vector<std::string>> environment;
  std::string work_dir;  // "": this process's
  // Descriptors that become the child's 0, 1 and 2; -1: inherited. stdin_null: /dev/null.
  int stdin_fd = -1, stdout_fd = -1, stderr_fd = -1;
  bool stdin_null = false;
  // setpgid(0, 0): a Ctrl-C at the terminal reaches the child only through its parent.
  bool own_process_group = false;
  // Inherited at the same numbers (each > 2); every other descriptor above 2 is closed.
  std::vector<int> pass_fds;
};

// Starts argv[0] (a path: no PATH search) with `argv`. Throws std::runtime_error naming the
// program and the reason when it cannot be started (fork, chdir or exec failed).
pid_t spawn(const std::vector<std::string>& argv, const SpawnOptions& options = {});

// The wait status once `pid` has exited (reaped), nullopt while it runs.
std::optional<int> poll_exit(pid_t pid);
// As poll_exit, waiting up to `timeout`.
std::optional<int> wait_exit(pid_t pid, std::chrono::milliseconds timeout);
// SIGTERM (with SIGCONT: a stopped child must run to see it), SIGKILL after `grace` (at once
// for a grace of 0); reaps it and returns its wait status. `group`: signal the child's process
// group (own_process_group).
int stop(pid_t pid, std::chrono::milliseconds grace, bool group = false);

// Runs argv to its end and returns the wait status; a child still running after `timeout` is
// stopped (stop(), 1 s grace) and std::runtime_error thrown.
int run_to_end(const std::vector<std::string>& argv, const SpawnOptions& options,
               std::chrono::milliseconds timeout);

// "exited with status 1", "was killed by signal 9 (Killed)".
std::string describe_exit(int status);
// True for a normal exit with status 0.
bool succeeded(int status);

// The first executable file `name` in the directories of `search_path` (PATH's syntax);
// "" when there is none.
std::string find_program(const std::string& name, const std::string& search_path);
// find_program in $PATH (/usr/bin:/bin when PATH is unset).
std::string find_program(const std::string& name);

}  // namespace pdsim::process
