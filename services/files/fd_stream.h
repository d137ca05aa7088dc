// An output stream buffer over a file descriptor that keeps the first write error (errno), for
// messages that say why a write failed (std::ofstream only says that it did).
#pragma once

#include <streambuf>
#include <string_view>

namespace pdsim {

// Writes all of `bytes` to `fd` (retrying short writes); returns 0 or the errno of the failure.
int write_fully(int fd, std::string_view bytes);

class FdStreamBuf : public std::streambuf {
 public:
  explicit FdStreamBuf(int fd);
  int error() const { return error_; }  // 0, or the errno of the first failed write

 protected:
  int_type overflow(int_type c) override;
  std::streamsize xsputn(const char* s, std::streamsize n) override;
  int sync() override;

 private:
  bool drain();

  int fd_;
  int error_ = 0;
  char buffer_[1 << 16];
};

}  // namespace pdsim
