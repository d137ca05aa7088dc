// The services' checkpoint files for `pdsim run --resume` (docs/cosim.md, Resume): the state of
// one service at a window's first step, `<prefix>.<service>.ckpt` (wire.proto WindowCommand.
// checkpoint). A file is written aside under a name of this process and renamed when complete,
// so a file of that name is always whole: a service killed while writing leaves only the aside
// file. Raw values, same machine and build (a restart file, not an exchange format).
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "adapters/sdk/binary_io.h"
#include "coupling/exchange.h"

namespace pdsim::cosim {

inline std::string checkpoint_path(const std::string& prefix, const std::string& service) {
  return prefix + "." + service + ".ckpt";
}

// Writes `path` through `write` aside and renames it; throws std::runtime_error naming the path.
inline void write_checkpoint_file(const std::string& path, const std::function<void(std::ostream&)>& write) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  const std::string aside = path + ".part" + std::to_string(getpid());
  {
    std::ofstream out(aside, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write the checkpoint `" + aside + "`");
    write(out);
    out.flush();
    if (!out) throw std::runtime_error("writing the checkpoint `" + aside + "` failed (disk full?)");
  }
  if (std::rename(aside.c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot rename the checkpoint `" + aside + "` to `" + path + "`");
}

// The common head of a service checkpoint: which service, which step and window.
inline constexpr char kServiceCheckpointMagic[16] = "pdsim-svc-ckpt1";

struct CheckpointHead {
  std::string service;
  uint64_t step = 0;
  uint32_t window = 0;
};

inline void put_string(std::ostream& out, const std::string& s) {
  put(out, static_cast<uint64_t>(s.size()));
  out.write(s.data(), static_cast<std::streamsize>(s.size()));
}
inline std::string get_string(std::istream& in) {
  uint64_t n = 0;
  get(in, &n);
  if (!in || n > (uint64_t{1} << 32)) throw std::runtime_error("checkpoint truncated");
  std::string s(n, '\0');
  in.read(s.data(), static_cast<std::streamsize>(n));
  return s;
}

inline void put_head(std::ostream& out, const CheckpointHead& h) {
  out.write(kServiceCheckpointMagic, sizeof kServiceCheckpointMagic);
  put_string(out, h.service);
  put(out, h.step);
  put(out, h.window);
}
// Throws std::runtime_error unless the file is `service`'s checkpoint.
inline CheckpointHead get_head(std::istream& in, const std::string& service, const std::string& path) {
  char magic[sizeof kServiceCheckpointMagic] = {};
  in.read(magic, sizeof magic);
  if (!in || std::string(magic, sizeof magic) != std::string(kServiceCheckpointMagic, sizeof magic))
    throw std::runtime_error("`" + path + "` is not a pdsim service checkpoint");
  CheckpointHead h;
  h.service = get_string(in);
  get(in, &h.step);
  get(in, &h.window);
  if (!in) throw std::runtime_error("`" + path + "` is truncated");
  if (h.service != service)
    throw std::runtime_error("`" + path + "` is the checkpoint of " + h.service + ", not of " + service);
  return h;
}

template <class T>
void put_vector(std::ostream& out, const std::vector<T>& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  put(out, static_cast<uint64_t>(v.size()));
  for (const T& x : v) put(out, x);
}
template <class T>
std::vector<T> get_vector(std::istream& in) {
  uint64_t n = 0;
  get(in, &n);
  if (!in || n > (uint64_t{1} << 24)) throw std::runtime_error("checkpoint truncated");
  std::vector<T> v(n);
  for (T& x : v) get(in, &x);
  return v;
}

template <class Proto>
void put_proto(std::ostream& out, const Proto& m) {
  put_string(out, m.SerializeAsString());
}
template <class Proto>
void get_proto(std::istream& in, Proto* m) {
  if (!m->ParseFromString(get_string(in))) throw std::runtime_error("checkpoint: a bad " + m->GetTypeName());
}

inline void put_sample(std::ostream& out, const KinematicsSample& k) {
  put(out, k.step);
  put(out, k.time);
  put_vector(out, k.bodies);
}
inline KinematicsSample get_kinematics_sample(std::istream& in) {
  KinematicsSample k;
  get(in, &k.step);
  get(in, &k.time);
  k.bodies = get_vector<BodyKinematics>(in);
  return k;
}

inline void put_sample(std::ostream& out, const WrenchSample& w) {
  put(out, w.step);
  put(out, w.time);
  put_vector(out, w.mean);
  put_vector(out, w.end);
  put_proto(out, w.losses);
  put(out, w.dem_steps);
}
inline WrenchSample get_wrench_sample(std::istream& in) {
  WrenchSample w;
  get(in, &w.step);
  get(in, &w.time);
  w.mean = get_vector<BodyWrench>(in);
  w.end = get_vector<BodyWrench>(in);
  get_proto(in, &w.losses);
  get(in, &w.dem_steps);
  return w;
}

}  // namespace pdsim::cosim
