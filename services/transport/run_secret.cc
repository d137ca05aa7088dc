#include "transport/run_secret.h"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "transport/errors.h"

namespace pdsim::transport {
namespace {

std::string error_text() { return std::strerror(errno); }

// Reads the whole source, at most one byte past the secret (to see that it ends there).
size_t read_up_to(int fd, uint8_t* buffer, size_t size) {
  size_t got = 0;
  while (got < size) {
    const ssize_t n = ::read(fd, buffer + got, size - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw TransportError("cannot read the run's secret: " + error_text());
    if (n == 0) break;
    got += static_cast<size_t>(n);
  }
  return got;
}

RunSecret read_exactly(int fd, const std::string& source) {
  uint8_t buffer[kRunSecretSize + 1];
  size_t got = 0;
  try {
    got = read_up_to(fd, buffer, sizeof buffer);
  } catch (const TransportError& e) {
    throw TransportError(source + ": " + e.what());
  }
  if (got != kRunSecretSize)
    throw TransportError(
        source + ": the run's secret is " + std::to_string(kRunSecretSize) + " bytes, " +
        (got > kRunSecretSize ? "this holds more" : "this holds " + std::to_string(got)));
  RunSecret secret;
  std::memcpy(secret.data(), buffer, kRunSecretSize);
  return secret;
}

// read_exactly, the descriptor closed whatever happens.
RunSecret read_and_close(int fd, const std::string& source) {
  try {
    const RunSecret secret = read_exactly(fd, source);
    ::close(fd);
    return secret;
  } catch (...) {
    ::close(fd);
    throw;
  }
}

void write_all(int fd, const RunSecret& secret, const std::string& target) {
  size_t done = 0;
  while (done < secret.size()) {
    const ssize_t n = ::write(fd, secret.data() + done, secret.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0)
      throw TransportError("cannot write the run's secret to " + target + ": " + error_text());
    done += static_cast<size_t>(n);
  }
}

}  // namespace

RunSecret generate_run_secret() {
  RunSecret secret;
  size_t got = 0;
  while (got < secret.size()) {
    const ssize_t n = ::getrandom(secret.data() + got, secret.size() - got, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw TransportError("cannot make the run's secret: getrandom: " + error_text());
    got += static_cast<size_t>(n);
  }
  return secret;
}

RunSecret read_run_secret_fd(int fd) {
  const std::string source = "--secret-fd " + std::to_string(fd);
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    throw TransportError(
        source + ": " + error_text() +
        " (the descriptor is not open: `pdsim run` passes it to the services it starts; a "
        "service started by hand takes --secret-file FILE)");
  return read_and_close(fd, source);
}

RunSecret read_run_secret_file(const std::string& path) {
  const std::string source = "--secret-file " + path;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0)
    throw TransportError(
        source + ": " +
        (errno == ELOOP ? std::string("is a symbolic link; give the file itself") : error_text()));
  struct stat st {};
  std::string wrong;
  if (::fstat(fd, &st) != 0) {
    wrong = error_text();
  } else if (!S_ISREG(st.st_mode)) {
    wrong = "is not a regular file";
  } else if (st.st_uid != ::geteuid()) {
    wrong = "belongs to uid " + std::to_string(st.st_uid) + ", not to this user (uid " +
            std::to_string(::geteuid()) + "); use a secret file of your own";
  } else if ((st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    wrong =
        std::string("has mode ") + mode + ": other users can read or change it; chmod 600 " + path;
  }
  if (!wrong.empty()) {
    ::close(fd);
    throw TransportError(source + ": " + wrong);
  }
  return read_and_close(fd, source);
}

void write_run_secret_file(const std::string& path, const RunSecret& secret) {
  // A new file with mode 0600 from the start: never a moment where another user could open it.
  if (::unlink(path.c_str()) != 0 && errno != ENOENT)
    throw TransportError("cannot replace `" + path + "`: " + error_text());
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0600);
  if (fd < 0)
    throw TransportError("cannot write the run's secret to `" + path + "`: " + error_text());
  try {
    write_all(fd, secret, "`" + path + "`");
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0)
    throw TransportError("cannot write the run's secret to `" + path + "`: " + error_text());
}

int secret_pipe(const RunSecret& secret) {
  int ends[2];
  if (::pipe2(ends, O_CLOEXEC) != 0)
    throw TransportError("cannot make the secret's pipe: " + error_text());
  try {
    write_all(ends[1], secret, "its pipe");  // 32 bytes: far below a pipe's capacity, never blocks
  } catch (...) {
    ::close(ends[0]);
    ::close(ends[1]);
    throw;
  }
  ::close(ends[1]);
  int read_end = ends[0];
  if (read_end <= 2) {  // the standard streams are the child's own
    read_end = ::fcntl(ends[0], F_DUPFD_CLOEXEC, 3);
    ::close(ends[0]);
    if (read_end < 0) throw TransportError("cannot make the secret's pipe: " + error_text());
  }
  return read_end;
}

}  // namespace pdsim::transport
