// A file that grows by whole records (a CSV row, a window's row): each write goes to the disk
// at once and is checked, and a write that fails part way is cut back off, so the file ends
// at its last whole record and nothing written before is lost.
#pragma once

#include <string>
#include <string_view>

#include "files/file_errors.h"

namespace pdsim {

class AppendFile {
 public:
  // Creates or empties `path`; throws FileWriteError.
  explicit AppendFile(const std::string& path);
  ~AppendFile();
  AppendFile(AppendFile&& other) noexcept;
  AppendFile& operator=(AppendFile&& other) noexcept;
  AppendFile(const AppendFile&) = delete;
  AppendFile& operator=(const AppendFile&) = delete;

  // All of `record` or none of it; throws FileWriteError naming the file and errno.
  void write(std::string_view record);
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  long long size_ = 0;  // bytes of whole records
};

}  // namespace pdsim
