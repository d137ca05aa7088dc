// remove_own_files (run_directory.h): a template over the name test.
#pragma once

#include <filesystem>
#include <string>

#include "files/atomic_file.h"

namespace pdsim {

template <class Ours>
int remove_own_files(const std::string& dir, const Ours& ours) {
  namespace fs = std::filesystem;
  std::error_code ec;
  int removed = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    std::string name = e.path().filename().string();
    if (is_aside_name(name)) name = name.substr(0, name.rfind(".part"));
    // symlink_status: a link named like a checkpoint is not a file pdsim wrote.
    if (!ours(name) || !fs::is_regular_file(e.symlink_status(ec))) continue;
    if (fs::remove(e.path(), ec)) ++removed;
  }
  if (fs::is_empty(dir, ec) && !ec) fs::remove(dir, ec);
  return removed;
}

}  // namespace pdsim
