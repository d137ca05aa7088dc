// Files that are whole or absent: written into `PATH.part<pid>` in the same directory, flushed
// to the disk (fsync) and renamed over PATH, so a reader, a crash or a full disk never leaves
// half a file, and the last good version stays until the new one is complete. Every write is
// checked: a failure removes the aside file and throws FileWriteError naming PATH and errno.
#pragma once

#include <functional>
#include <ostream>
#include <string>
#include <string_view>

#include "files/file_errors.h"

namespace pdsim {

void write_file_atomically(const std::string& path, std::string_view bytes);
// `write` fills the file through a stream; whatever it throws also removes the aside file.
void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write);

// The aside file's name for PATH in this process (pdsim's own, for clean-up).
std::string aside_path(const std::string& path);
bool is_aside_name(const std::string& name);  // NAME.part<digits>

}  // namespace pdsim
