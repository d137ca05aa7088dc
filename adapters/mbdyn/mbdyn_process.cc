#include "adapters/mbdyn/mbdyn_process.h"

#include <chrono>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include "process/spawn.h"

namespace pdsim::mbdyn {
namespace {

namespace fs = std::filesystem;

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
  if (const char* env = std::getenv("MBDYN"); env != nullptr && *env != '\0')
    return process::find_program(std::string(env).find('/') == std::string::npos ? "./" + std::string(env) : env);
  return process::find_program("mbdyn");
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
  const process::UniqueFd out = process::open_output_file(stdout_);
  process::SpawnOptions options;
  options.environment = env;
  options.work_dir = work_dir;
  options.stdin_null = true;
  options.stdout_fd = options.stderr_fd = out.get();
  options.own_process_group = true;  // a Ctrl-C to pdsim reaches MBDyn through us, not twice
  pid_ = process::spawn({exe_, "-f", input, "-o", prefix}, options);
}

MbdynProcess::~MbdynProcess() { stop(); }

bool MbdynProcess::reap() {
  if (exited_ || pid_ < 0) return true;
  if (const std::optional<int> status = process::poll_exit(pid_)) {
    exited_ = true;
    status_ = *status;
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
  if (!reap()) return;
  const std::string why = "MBDyn (" + exe_ + ") " + process::describe_exit(status_);
  throw std::runtime_error(why + "; " + where_to_look());
}

bool MbdynProcess::wait_exit(double timeout_s) {
  if (reap()) return true;
  const auto timeout = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::duration<double>(timeout_s));
  if (const std::optional<int> status = process::wait_exit(pid_, timeout)) {
    exited_ = true;
    status_ = *status;
    return true;
  }
  stop();
  return false;
}

void MbdynProcess::stop() {
  if (pid_ < 0 || reap()) return;
  status_ = process::stop(pid_, std::chrono::seconds(2));
  exited_ = true;
}

}  // namespace pdsim::mbdyn
