#include "dem/core/checkpoint.h"

namespace pdsim {
namespace {
constexpr char kMagic[8] = {'P', 'D', 'S', 'I', 'M', 'C', 'K', 'P'};
}

void write_block(std::ostream& out, const void* data, uint64_t bytes) {
  out.write(reinterpret_cast<const char*>(&bytes), sizeof bytes);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
}

void read_block(std::istream& in, void* data, uint64_t bytes, const char* what) {
  uint64_t stored = 0;
  in.read(reinterpret_cast<char*>(&stored), sizeof stored);
  if (!in || stored != bytes)
    throw std::runtime_error(std::string("checkpoint: block `") + what + "` has " +
                             std::to_string(stored) + " bytes, expected " + std::to_string(bytes) +
                             ": the file is truncated or from another scene");
  in.read(static_cast<char*>(data), static_cast<std::streamsize>(bytes));
  if (!in) throw std::runtime_error(std::string("checkpoint: block `") + what + "` is truncated");
}

void write_checkpoint_header(std::ostream& out, const CheckpointHeader& header) {
  out.write(kMagic, sizeof kMagic);
  const std::string bytes = header.SerializeAsString();
  write_block(out, bytes.data(), bytes.size());
}

CheckpointHeader read_checkpoint_header(std::istream& in) {
  char magic[8] = {};
  in.read(magic, sizeof magic);
  if (!in || std::string(magic, 8) != std::string(kMagic, 8))
    throw std::runtime_error("checkpoint: not a pdsim checkpoint (bad magic)");
  uint64_t size = 0;
  in.read(reinterpret_cast<char*>(&size), sizeof size);
  if (!in || size > (1u << 20)) throw std::runtime_error("checkpoint: header is corrupt");
  std::string bytes(size, '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  CheckpointHeader h;
  if (!in || !h.ParseFromString(bytes)) throw std::runtime_error("checkpoint: header is corrupt");
  return h;
}

}  // namespace pdsim

namespace pdsim {

void check_checkpoint_header(const CheckpointHeader& h, uint64_t scene_hash, uint64_t particles,
                             const std::string& precision, const std::string& backend, bool history) {
  if (h.scene_hash() != scene_hash || h.particles() != particles || h.precision() != precision)
    throw std::runtime_error("checkpoint: written for scene `" + h.scene_name() + "` (" +
                             std::to_string(h.particles()) + " particles, " + h.precision() +
                             "), not this one; restart from a checkpoint of the same scene file");
  const std::string written = h.backend().empty() ? "cpu" : h.backend();
  if (history && written != backend)
    throw std::runtime_error("checkpoint: written by the " + written + " backend, restarting on " +
                             backend + "; restart with --backend " + written +
                             " (the contact history is stored per backend)");
}

}  // namespace pdsim
