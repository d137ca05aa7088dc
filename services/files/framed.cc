#include "files/framed.h"

#include <algorithm>
#include <cstring>

#include "files/checksum.h"

namespace pdsim {
namespace {

template <class T>
T load(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <class T>
void store(char* p, T v) {
  std::memcpy(p, &v, sizeof v);
}

BadFileError bad(const std::string& detail) { return BadFileError("checkpoint", detail); }

}  // namespace

void write_framed(std::ostream& out, std::string_view magic, uint32_t version, std::string_view body) {
  char head[kFrameHeadBytes] = {};
  std::memcpy(head, magic.data(), std::min<size_t>(magic.size(), 8));
  store<uint32_t>(head + 8, version);
  store<uint32_t>(head + 12, crc32c(body.data(), body.size()));
  store<uint64_t>(head + 16, body.size());
  out.write(head, sizeof head);
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
}

std::string read_framed(std::istream& in, std::string_view magic, uint32_t version, const std::string& kind) {
  char head[kFrameHeadBytes] = {};
  in.read(head, sizeof head);
  const size_t got = static_cast<size_t>(in.gcount());
  if (std::memcmp(head, magic.data(), std::min(got, magic.size())) != 0)
    throw bad("not " + kind + " (bad magic)");
  if (got < sizeof head)
    throw bad(got == 0 ? std::string("the file is empty") : "truncated: " + std::to_string(got) + " bytes, less than the frame's " +
                                                                std::to_string(kFrameHeadBytes) + "-byte head");
  const uint32_t written = load<uint32_t>(head + 8);
  if (written != version)
    throw bad("format version " + std::to_string(written) + ", this pdsim reads version " + std::to_string(version) +
              " (a file of another pdsim version, or a corrupt one): run again from the start");
  const uint32_t crc = load<uint32_t>(head + 12);
  const uint64_t length = load<uint64_t>(head + 16);
  // In slices, so that a corrupt length allocates only what the file really has.
  std::string body;
  constexpr uint64_t kSlice = uint64_t{1} << 24;
  while (body.size() < length) {
    const size_t want = static_cast<size_t>(std::min<uint64_t>(kSlice, length - body.size()));
    const size_t at = body.size();
    body.resize(at + want);
    in.read(body.data() + at, static_cast<std::streamsize>(want));
    const size_t n = static_cast<size_t>(in.gcount());
    if (n < want) {
      body.resize(at + n);
      throw bad("truncated: the head announces " + std::to_string(length) + " bytes of body, " +
                std::to_string(body.size()) + " follow (checksum mismatch: the file is corrupt or truncated)");
    }
  }
  if (crc32c(body.data(), body.size()) != crc) throw bad("checksum mismatch: the file is corrupt or truncated");
  return body;
}

StringSink::int_type StringSink::overflow(int_type c) {
  if (!traits_type::eq_int_type(c, traits_type::eof())) out_->push_back(traits_type::to_char_type(c));
  return traits_type::not_eof(c);
}

std::streamsize StringSink::xsputn(const char* s, std::streamsize n) {
  out_->append(s, static_cast<size_t>(n));
  return n;
}

MemorySource::MemorySource(std::string_view bytes) {
  char* p = const_cast<char*>(bytes.data());  // read only: the get area is never written
  setg(p, p, p + bytes.size());
}

MemorySource::pos_type MemorySource::seekoff(off_type off, std::ios_base::seekdir dir, std::ios_base::openmode which) {
  if (!(which & std::ios_base::in)) return pos_type(off_type(-1));
  const off_type base = dir == std::ios_base::beg ? 0 : dir == std::ios_base::cur ? gptr() - eback() : egptr() - eback();
  const off_type to = base + off;
  if (to < 0 || to > egptr() - eback()) return pos_type(off_type(-1));
  setg(eback(), eback() + to, egptr());
  return pos_type(to);
}

MemorySource::pos_type MemorySource::seekpos(pos_type pos, std::ios_base::openmode which) {
  return seekoff(off_type(pos), std::ios_base::beg, which);
}

uint64_t bytes_left(std::istream& in) {
  const std::streamsize n = in.rdbuf()->in_avail();
  return n > 0 ? static_cast<uint64_t>(n) : 0;
}

}  // namespace pdsim
