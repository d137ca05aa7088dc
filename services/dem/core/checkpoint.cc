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
