// An MBDyn child process: found on PATH or through $MBDYN, started with a clean environment
// (MBDyn copies its whole environment into its .log) on one input file, its terminal output in
// <prefix>.stdout and its own files at <prefix>.{log,out,mov,...}.
#pragma once

#include <sys/types.h>

#include <string>

namespace pdsim::mbdyn {

// $MBDYN if set (must be executable), else `mbdyn` on PATH; "" when neither.
std::string find_mbdyn();
// Throws std::runtime_error saying how to provide MBDyn when find_mbdyn() finds none.
void require_mbdyn();

class MbdynProcess {
 public:
  // Throws std::runtime_error when MBDyn is not found or cannot be started.
  MbdynProcess(const std::string& input_file, const std::string& output_prefix, const std::string& work_dir);
  ~MbdynProcess();  // stop(): a child never outlives its adapter
  MbdynProcess(const MbdynProcess&) = delete;
  MbdynProcess& operator=(const MbdynProcess&) = delete;

  // Throws std::runtime_error when MBDyn has exited (status, its log, the last lines it printed).
  void check_running();
  // Waits up to `timeout_s` for a clean exit; returns false (and kills it) when it does not.
  bool wait_exit(double timeout_s);
  void stop();  // SIGTERM, then SIGKILL after 2 s

  const std::string& log_path() const { return log_; }
  const std::string& stdout_path() const { return stdout_; }
  const std::string& executable() const { return exe_; }
  int exit_status() const { return status_; }
  // "see LOG and STDOUT; it printed: ..." for error messages.
  std::string where_to_look() const;

 private:
  bool reap();  // true once exited (status_ set)

  std::string exe_, log_, stdout_;
  pid_t pid_ = -1;
  int status_ = 0;
  bool exited_ = false;
};

}  // namespace pdsim::mbdyn
