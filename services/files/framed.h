// The frame of pdsim's checkpoint files: a head (an 8-byte magic, the format version, the
// CRC-32C and the length of the body), then the body. The head is written first and checked
// before a byte of the body is trusted: a flipped bit, a truncated file or one of another format
// is refused with what is wrong instead of being read as a state.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <streambuf>
#include <string>
#include <string_view>

#include "files/file_errors.h"

namespace pdsim {

constexpr size_t kFrameHeadBytes = 24;  // magic 8, version 4, crc 4, length 8

void write_framed(std::ostream& out, std::string_view magic, uint32_t version, std::string_view body);
// The body of the frame at `in`'s position, checked; throws BadFileError("checkpoint", what is
// wrong). `kind` names the file in the magic's message ("a pdsim checkpoint"). Reads only the
// bytes that are there: a corrupt length allocates nothing absurd.
std::string read_framed(std::istream& in, std::string_view magic, uint32_t version, const std::string& kind);

// A stream buffer appending to a string (a frame's body is built in memory: its checksum goes
// in front of it).
class StringSink : public std::streambuf {
 public:
  explicit StringSink(std::string* out) : out_(out) {}

 protected:
  int_type overflow(int_type c) override;
  std::streamsize xsputn(const char* s, std::streamsize n) override;

 private:
  std::string* out_;
};

// A stream buffer reading a string in place; in_avail() is what is left, so a reader can check
// a count against the bytes that follow before it allocates for it.
class MemorySource : public std::streambuf {
 public:
  explicit MemorySource(std::string_view bytes);

 protected:
  pos_type seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode which) override;
  pos_type seekpos(pos_type pos, std::ios_base::openmode which) override;
};

// The bytes left to read in a stream over a MemorySource or a string stream.
uint64_t bytes_left(std::istream& in);

}  // namespace pdsim
