// Checkpoint files of the particle solver (format 2): the frame of files/framed.h ("PDSIMCKP",
// format, CRC-32C and length of the body, checked before anything is read), then in the body a
// length-prefixed CheckpointHeader and the backend's state blocks, each length-prefixed. Every
// refusal is a BadFileError("checkpoint", what is wrong); the caller that knows the file's
// path names it (BadFileError::in).
#pragma once

#include <cstdint>
#include <functional>
#include <istream>
#include <ostream>
#include <string>
#include <vector>

#include "files/file_errors.h"
#include "files/framed.h"
#include "results.pb.h"

namespace pdsim {

constexpr uint32_t kCheckpointFormat = 2;

// Writes the frame around `header` and the blocks `state` writes (some `size_hint` bytes: the
// body is built in memory, its checksum goes in front of it).
void write_checkpoint(std::ostream& out, const CheckpointHeader& header, const std::function<void(std::ostream&)>& state,
                      size_t size_hint = 0);

// A checkpoint read back: the frame checked and the header parsed; state() reads the blocks.
class CheckpointReader {
 public:
  explicit CheckpointReader(std::istream& in);
  const CheckpointHeader& header() const { return header_; }
  std::istream& state() { return in_; }
  void expect_end();  // the state was read to its last byte

 private:
  std::string body_;
  MemorySource source_;
  std::istream in_;
  CheckpointHeader header_;
};

// Refuses `h` unless it was written for this state: format, scene (name, hash, particle
// count, precision) and, with contact history (`history`), backend, whose layouts then differ.
void check_checkpoint_header(const CheckpointHeader& h, const std::string& scene_name, uint64_t scene_hash,
                             uint64_t particles, const std::string& precision, const std::string& backend, bool history);

void write_block(std::ostream& out, const void* data, uint64_t bytes);
void read_block(std::istream& in, void* data, uint64_t bytes, const char* what);
// A block holding a protobuf message of at most `max_bytes`.
void write_message_block(std::ostream& out, const google::protobuf::Message& m);
void read_message_block(std::istream& in, google::protobuf::Message* m, uint64_t max_bytes, const char* what);

// Refuses `m` unless each of its (singular) double fields is finite; `what` names it.
void check_finite_fields(const google::protobuf::Message& m, const std::string& what);

template <class V>
void write_vector(std::ostream& out, const std::vector<V>& v) {
  write_block(out, v.data(), v.size() * sizeof(V));
}
template <class V>
void read_vector(std::istream& in, std::vector<V>* v, const char* what) {
  read_block(in, v->data(), v->size() * sizeof(V), what);
}

}  // namespace pdsim
