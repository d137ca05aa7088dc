// A run's results directory: one run at a time (a lock held for the run's life), no silent
// replacing of another run's results, and clean-up that removes only what pdsim wrote.
#pragma once

#include <string>
#include <vector>

#include "files/file_errors.h"

namespace pdsim {

// Thrown when the directory cannot be used: in use, or holding results without --force.
class RunDirectoryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// flock() on DIR/.lock (created with DIR), held until destruction; the holder's pid is written
// in it. A second lock on DIR, from any process, is refused at once naming that pid.
class RunDirectoryLock {
 public:
  explicit RunDirectoryLock(const std::string& dir);  // throws RunDirectoryError
  ~RunDirectoryLock();
  RunDirectoryLock(const RunDirectoryLock&) = delete;
  RunDirectoryLock& operator=(const RunDirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

// The entries of `dir` among `results` (file or directory names pdsim writes there).
std::vector<std::string> existing_results(const std::string& dir, const std::vector<std::string>& results);

// Throws RunDirectoryError unless `dir` holds none of `results` or `force` is set; the message
// names what is there and how to go on (`how`: "give another --out, or --force to replace them").
void refuse_previous_results(const std::string& dir, const std::vector<std::string>& results, bool force,
                             const std::string& how);

// Removes the regular files directly in `dir` whose names `ours` accepts (and the aside files of
// such names, NAME.part<pid>), then `dir` itself if that left it empty. Anything else stays.
// Returns how many files went.
template <class Ours>
int remove_own_files(const std::string& dir, const Ours& ours);

}  // namespace pdsim

#include "files/run_directory_impl.h"
