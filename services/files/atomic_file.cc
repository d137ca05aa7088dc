#include "files/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <streambuf>

#include "files/fd_stream.h"

namespace pdsim {
namespace {

// The directory entry of a rename is durable only once the directory itself is synced.
int sync_directory(const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int error = ::fsync(fd) == 0 || errno == EINVAL ? 0 : errno;  // EINVAL: a file system without dir sync
  ::close(fd);
  return error;
}

// Closes and removes the aside file unless the write got as far as the rename.
class Aside {
 public:
  explicit Aside(const std::string& path) : path_(aside_path(path)) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  }
  ~Aside() {
    if (fd_ >= 0) ::close(fd_);
    if (!renamed_) ::unlink(path_.c_str());
  }
  Aside(const Aside&) = delete;
  Aside& operator=(const Aside&) = delete;
  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  int close() {
    const int r = ::close(fd_);
    fd_ = -1;
    return r == 0 ? 0 : errno;
  }
  void renamed() { renamed_ = true; }

 private:
  std::string path_;
  int fd_ = -1;
  bool renamed_ = false;
};

}  // namespace

std::string aside_path(const std::string& path) { return path + ".part" + std::to_string(::getpid()); }

bool is_aside_name(const std::string& name) {
  const size_t at = name.rfind(".part");
  if (at == std::string::npos || at + 5 == name.size()) return false;
  return name.find_first_not_of("0123456789", at + 5) == std::string::npos;
}

void write_file_atomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
  Aside aside(path);
  if (aside.fd() < 0) throw FileWriteError(path, errno);
  FdStreamBuf buffer(aside.fd());
  std::ostream out(&buffer);
  write(out);
  out.flush();
  if (buffer.error() != 0) throw FileWriteError(path, buffer.error());
  if (!out) throw FileWriteError(path, "the stream failed");
  if (::fsync(aside.fd()) != 0) throw FileWriteError(path, errno);  // a delayed allocation fails here
  if (const int error = aside.close()) throw FileWriteError(path, error);
  if (::rename(aside.path().c_str(), path.c_str()) != 0) throw FileWriteError(path, errno);
  aside.renamed();
  if (const int error = sync_directory(path)) throw FileWriteError(path, error);
}

void write_file_atomically(const std::string& path, std::string_view bytes) {
  write_file_atomically(path, [bytes](std::ostream& out) { out.write(bytes.data(), static_cast<std::streamsize>(bytes.size())); });
}

FileWriteError::FileWriteError(const std::string& path, int error)
    : std::runtime_error("cannot write " + path + ": " + std::strerror(error)) {}

}  // namespace pdsim
