// The two ways a file stops a pdsim program with exit code 2 (bad input or environment): a
// file it cannot write, and a file it wrote earlier that it cannot trust.
#pragma once

#include <stdexcept>
#include <string>

namespace pdsim {

// A write that failed (a full disk, no permission): "cannot write PATH: No space left on device".
class FileWriteError : public std::runtime_error {
 public:
  FileWriteError(const std::string& path, int error);  // error: an errno value
  FileWriteError(const std::string& path, const std::string& why) : std::runtime_error("cannot write " + path + ": " + why) {}
};

// A file that is corrupt, truncated or another run's: "PATH: checksum mismatch: ...". Code that
// reads a stream without knowing its path names it "checkpoint"; the caller that knows the path
// renames it with in().
class BadFileError : public std::runtime_error {
 public:
  BadFileError(const std::string& file, const std::string& detail)
      : std::runtime_error(file + ": " + detail), file_(file), detail_(detail) {}
  const std::string& file() const { return file_; }
  const std::string& detail() const { return detail_; }
  BadFileError in(const std::string& path) const { return BadFileError(path, detail_); }

 private:
  std::string file_, detail_;
};

}  // namespace pdsim
