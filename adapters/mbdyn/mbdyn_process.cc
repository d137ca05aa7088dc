#include "adapters/mbdyn/mbdyn_process.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace pdsim::mbdyn {
namespace {

namespace fs = std::filesystem;

bool executable(const std::string& p) { return ::access(p.c_str(), X_OK) == 0 && !fs::is_directory(p); }

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("was killed by signal ") + strsignal(WTERMSIG(status));
  return "stopped";
}

// The last `n` non-empty lines of a file, joined with " | ".
std::string tail_lines(const std::string& path, size_t n) {
  std::ifstream in(path);
  std::deque<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    lines.push_back(line);
    if (lines.size() > n) lines.pop_front();
  }
  std::string out;
  for (const std::string& l : lines) out += (out.empty() ? "" : " | ") + l;
  return out;
}

}  // namespace

std::string find_mbdyn() {
  if (const char* env = std::getenv("MBDYN"); env != nullptr && *env != '\0') return executable(env) ? env : "";
  const char* path = std::getenv("PATH");
  std::string dirs = path != nullptr ? path : "/usr/bin:/bin";
  for (size_t start = 0; start <= dirs.size();) {
    const size_t end = dirs.find(':', start);
    const std::string dir = dirs.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!dir.empty() && executable(dir + "/mbdyn")) return dir + "/mbdyn";
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

void require_mbdyn() {
  if (!find_mbdyn().empty()) return;
  const char* env = std::getenv("MBDYN");
  throw std::runtime_error(env != nullptr && *env != '\0'
                               ? "MBDYN=" + std::string(env) + " is not an executable; point it at the mbdyn binary"
                               : "MBDyn not found: put `mbdyn` on PATH or set MBDYN=/path/to/mbdyn "
                                 "(installing it from its sources: docs/mbdyn.md)");
}

MbdynProcess::MbdynProcess(const std::string& input, const std::string& prefix, const std::string& work_dir)
    : log_(prefix + ".log"), stdout_(prefix + ".stdout") {
  require_mbdyn();
  exe_ = find_mbdyn();
  fs::create_directories(fs::path(prefix).parent_path());
  // Clean environment: only what a dynamically linked MBDyn may need.
  std::vector<std::string> env = {"PATH=/usr/local/bin:/usr/bin:/bin", "LC_ALL=C"};
  if (const char* ld = std::getenv("LD_LIBRARY_PATH")) env.push_back(std::string("LD_LIBRARY_PATH=") + ld);
  std::vector<std::string> args = {exe_, "-f", input, "-o", prefix};
  const int out = ::open(stdout_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out < 0) throw std::runtime_error("cannot write `" + stdout_ + "`: " + std::strerror(errno));
  pid_ = ::fork();
  if (pid_ < 0) {
    ::close(out);
    throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  }
  if (pid_ == 0) {
    ::setpgid(0, 0);  // a Ctrl-C to pdsim reaches MBDyn through us, not twice
    ::dup2(out, 1);
    ::dup2(out, 2);
    const int devnull = ::open("/dev/null", O_RDONLY);
    if (devnull >= 0) ::dup2(devnull, 0);
    if (::chdir(work_dir.c_str()) != 0) _exit(126);
    std::vector<char*> argv, envp;
    for (std::string& a : args) argv.push_back(a.data());
    for (std::string& e : env) envp.push_back(e.data());
    argv.push_back(nullptr);
    envp.push_back(nullptr);
    ::execve(exe_.c_str(), argv.data(), envp.data());
    _exit(127);
  }
  ::close(out);
}

MbdynProcess::~MbdynProcess() { stop(); }

bool MbdynProcess::reap(bool block) {
  if (exited_ || pid_ < 0) return true;
  int status = 0;
  const pid_t r = ::waitpid(pid_, &status, block ? 0 : WNOHANG);
  if (r == pid_) {
    exited_ = true;
    status_ = status;
  }
  return exited_;
}

std::string MbdynProcess::where_to_look() const {
  std::string s = "see MBDyn's log " + log_ + " and its output " + stdout_;
  const std::string last = tail_lines(stdout_, 4);
  if (!last.empty()) s += "; it printed: " + last;
  return s;
}

void MbdynProcess::check_running() {
  if (!reap(false)) return;
  std::string why = "MBDyn (" + exe_ + ") " + describe_status(status_);
  if (WIFEXITED(status_) && WEXITSTATUS(status_) == 127) why += " (exec failed)";
  throw std::runtime_error(why + "; " + where_to_look());
}

bool MbdynProcess::wait_exit(double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!reap(false)) {
    if (std::chrono::steady_clock::now() > deadline) {
      stop();
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

void MbdynProcess::stop() {
  if (pid_ < 0 || reap(false)) return;
  ::kill(pid_, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (!reap(false) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (!reap(false)) {
    ::kill(pid_, SIGKILL);
    reap(true);
  }
}

}  // namespace pdsim::mbdyn
