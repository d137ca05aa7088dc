#include "files/run_directory.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "files/fd_stream.h"

namespace pdsim {
namespace {

namespace fs = std::filesystem;

std::string read_pid(int fd) {
  char text[32] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  std::string pid = n > 0 ? std::string(text, static_cast<size_t>(n)) : "";
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid.find_first_not_of("0123456789") == std::string::npos ? pid : "";
}

}  // namespace

RunDirectoryLock::RunDirectoryLock(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw RunDirectoryError("cannot create the results directory " + dir + ": " + ec.message());
  const std::string path = (fs::path(dir) / ".lock").string();
  // Close-on-exec: a child (a service, MBDyn, gnuplot) must not keep the run's lock alive.
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd_ < 0) throw RunDirectoryError("cannot lock the results directory: cannot open " + path + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string pid = read_pid(fd_);
    ::close(fd_);
    fd_ = -1;
    if (error == EWOULDBLOCK)
      throw RunDirectoryError(dir + " is in use by another run" + (pid.empty() ? "" : " (pid " + pid + ")") +
                              "; wait for it to end, or give another results directory");
    throw RunDirectoryError("cannot lock " + path + ": " + std::strerror(error));
  }
  // The pid is for the message of a run refused (on a full disk it is not recorded; the lock
  // holds all the same). The file itself stays: removing a lock file would let two runs hold
  // locks on two different files of one name.
  const std::string pid = std::to_string(::getpid()) + "\n";
  (void)(::ftruncate(fd_, 0) == 0 && write_fully(fd_, pid) == 0);
}

RunDirectoryLock::~RunDirectoryLock() {
  if (fd_ >= 0) ::close(fd_);  // releases the flock
}

std::vector<std::string> existing_results(const std::string& dir, const std::vector<std::string>& results) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const std::string& name : results)
    if (fs::exists(fs::symlink_status(fs::path(dir) / name, ec))) found.push_back(name);
  return found;
}

void refuse_previous_results(const std::string& dir, const std::vector<std::string>& results, bool force,
                             const std::string& how) {
  const std::vector<std::string> found = existing_results(dir, results);
  if (found.empty() || force) return;
  std::string list;
  for (const std::string& f : found) list += (list.empty() ? "" : ", ") + f;
  throw RunDirectoryError(dir + " already holds the results of another run (" + list + "); " + how);
}

}  // namespace pdsim
