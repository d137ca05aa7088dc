#include "dem/core/checkpoint.h"

#include <google/protobuf/descriptor.h>

#include <cmath>

namespace pdsim {
namespace {

constexpr char kMagic[] = "PDSIMCKP";
constexpr uint64_t kMaxHeaderBytes = 1u << 20;

BadFileError bad(const std::string& detail) { return BadFileError("checkpoint", detail); }

}  // namespace

void write_block(std::ostream& out, const void* data, uint64_t bytes) {
  out.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
}

void read_block(std::istream& in, void* data, uint64_t bytes, const char* what) {
  uint64_t stored = 0;
  in.read(reinterpret_cast<char*>(&stored), sizeof stored);
  if (!in || stored != bytes)
    throw bad(std::string("block `") + what + "` has " + std::to_string(stored) + " bytes, expected " +
              std::to_string(bytes) + ": the file is truncated or from another scene");
  in.read(static_cast<char*>(data), static_cast<std::streamsize>(bytes));
  if (!in) throw bad(std::string("block `") + what + "` is truncated");
}

void write_message_block(std::ostream& out, const google::protobuf::Message& m) {
  const std::string bytes = m.SerializeAsString();
  write_block(out, bytes.data(), bytes.size());
}

void read_message_block(std::istream& in, google::protobuf::Message* m, uint64_t max_bytes, const char* what) {
  uint64_t size = 0;
  in.read(reinterpret_cast<char*>(&size), sizeof size);
  if (!in || size > max_bytes || size > bytes_left(in))
    throw bad(std::string("block `") + what + "` is corrupt (" + std::to_string(size) + " bytes)");
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  if (!in || !m->ParseFromString(bytes)) throw bad(std::string("block `") + what + "` is corrupt");
}

void write_checkpoint(std::ostream& out, const CheckpointHeader& header, const std::function<void(std::ostream&)>& state,
                      size_t size_hint) {
  std::string body;
  body.reserve(size_hint + 4096);  // header, clock and ledger blocks
  StringSink sink(&body);
  std::ostream o(&sink);
  write_message_block(o, header);
  state(o);
  write_framed(out, std::string_view(kMagic, 8), kCheckpointFormat, body);
}

CheckpointReader::CheckpointReader(std::istream& in)
    : body_(read_framed(in, std::string_view(kMagic, 8), kCheckpointFormat, "a pdsim checkpoint")),
      source_(body_),
      in_(&source_) {
  read_message_block(in_, &header_, kMaxHeaderBytes, "header");
}

void CheckpointReader::expect_end() {
  if (bytes_left(in_) > 0)
    throw bad(std::to_string(bytes_left(in_)) + " bytes follow the last block: the file is corrupt");
}

void check_finite_fields(const google::protobuf::Message& m, const std::string& what) {
  const google::protobuf::Descriptor* d = m.GetDescriptor();
  for (int f = 0; f < d->field_count(); ++f) {
    const google::protobuf::FieldDescriptor* field = d->field(f);
    if (field->cpp_type() != google::protobuf::FieldDescriptor::CPPTYPE_DOUBLE || field->is_repeated()) continue;
    const double v = m.GetReflection()->GetDouble(m, field);
    if (!std::isfinite(v)) throw bad(what + "'s " + field->name() + " " + std::to_string(v) + " is not finite");
  }
}

void check_checkpoint_header(const CheckpointHeader& h, const std::string& scene_name, uint64_t scene_hash,
                             uint64_t particles, const std::string& precision, const std::string& backend, bool history) {
  if (h.version() != kCheckpointFormat)
    throw bad("its header says format " + std::to_string(h.version()) + ", its frame " + std::to_string(kCheckpointFormat) +
              ": the file is corrupt");
  if (h.scene_name() != scene_name || h.scene_hash() != scene_hash || h.particles() != particles ||
      h.precision() != precision)
    throw bad("written for scene `" + h.scene_name() + "` (" + std::to_string(h.particles()) + " particles, " +
              h.precision() + "), not this one; restart from a checkpoint of the same scene file");
  const std::string written = h.backend();
  if (written != "cpu" && written != "cuda") throw bad("written by an unknown backend `" + written + "`: the file is corrupt");
  if (history && written != backend)
    throw bad("written by the " + written + " backend, restarting on " + backend + "; restart with --backend " + written +
              " (the contact history is stored per backend)");
}

}  // namespace pdsim
