#include "files/fd_stream.h"

#include <unistd.h>

#include <cerrno>

namespace pdsim {

int write_fully(int fd, std::string_view bytes) {
  const char* p = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return ENOSPC;  // a regular file that takes nothing more is full
    p += n;
    left -= static_cast<size_t>(n);
  }
  return 0;
}

FdStreamBuf::FdStreamBuf(int fd) : fd_(fd) { setp(buffer_, buffer_ + sizeof buffer_); }

bool FdStreamBuf::drain() {
  const std::string_view pending(pbase(), static_cast<size_t>(pptr() - pbase()));
  setp(buffer_, buffer_ + sizeof buffer_);
  if (error_ == 0 && !pending.empty()) error_ = write_fully(fd_, pending);
  return error_ == 0;
}

FdStreamBuf::int_type FdStreamBuf::overflow(int_type c) {
  if (!drain()) return traits_type::eof();
  if (!traits_type::eq_int_type(c, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(c);
    pbump(1);
  }
  return traits_type::not_eof(c);
}

std::streamsize FdStreamBuf::xsputn(const char* s, std::streamsize n) {
  if (n < epptr() - pptr()) return std::streambuf::xsputn(s, n);
  // Large blocks (a checkpoint's arrays) go straight to the file, not through the buffer.
  if (!drain()) return 0;
  error_ = write_fully(fd_, std::string_view(s, static_cast<size_t>(n)));
  return error_ == 0 ? n : 0;
}

int FdStreamBuf::sync() { return drain() ? 0 : -1; }

}  // namespace pdsim
