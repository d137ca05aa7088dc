// Checkpoint files: "PDSIMCKP", a length-prefixed CheckpointHeader, then raw state blocks, each
// length-prefixed so that a truncated or foreign file is refused instead of misread.
#pragma once

#include <cstdint>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "results.pb.h"

namespace pdsim {

void write_checkpoint_header(std::ostream& out, const CheckpointHeader& header);
CheckpointHeader read_checkpoint_header(std::istream& in);  // throws std::runtime_error
// Throws std::runtime_error naming what differs when `h` was not written for this state. With
// contact history (`history`) the backends' layouts differ: a file restarts on its own backend.
void check_checkpoint_header(const CheckpointHeader& h, uint64_t scene_hash, uint64_t particles,
                             const std::string& precision, const std::string& backend, bool history);

void write_block(std::ostream& out, const void* data, uint64_t bytes);
void read_block(std::istream& in, void* data, uint64_t bytes, const char* what);

template <class V>
void write_vector(std::ostream& out, const std::vector<V>& v) {
  write_block(out, v.data(), v.size() * sizeof(V));
}
template <class V>
void read_vector(std::istream& in, std::vector<V>* v, const char* what) {
  read_block(in, v->data(), v->size() * sizeof(V), what);
}

}  // namespace pdsim
