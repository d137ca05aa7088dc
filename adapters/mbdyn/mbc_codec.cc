#include "adapters/mbdyn/mbc_codec.h"

#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <thread>

namespace pdsim::mbdyn {
namespace {

// Appends / takes `n` doubles (or words) field by field, in the block's order.
class Packer {
 public:
  explicit Packer(std::vector<char>* out) : out_(out) {}
  template <class T>
  void put(const std::vector<T>& v, size_t n, const char* field) {
    if (v.size() != n)
      throw MbcError(std::string("MBC encode: field `") + field + "` has " + std::to_string(v.size()) +
                     " values, the layout needs " + std::to_string(n));
    const char* p = reinterpret_cast<const char*>(v.data());
    out_->insert(out_->end(), p, p + n * sizeof(T));
  }
  void pad_words(size_t n) { out_->insert(out_->end(), n * sizeof(uint32_t), 0); }

 private:
  std::vector<char>* out_;
};

class Unpacker {
 public:
  explicit Unpacker(const std::vector<char>& in) : in_(in) {}
  template <class T>
  std::vector<T> take(size_t n) {
    std::vector<T> v(n);
    if (pos_ + n * sizeof(T) > in_.size()) throw MbcError("MBC decode: the block is too short");
    std::memcpy(v.data(), in_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  void skip_words(size_t n) { pos_ += n * sizeof(uint32_t); }

 private:
  const std::vector<char>& in_;
  size_t pos_ = 0;
};

std::vector<uint32_t> labels_of(const MbcLayout& l, const std::vector<uint32_t>& labels) {
  if (!l.labels) return {};
  if (labels.size() != l.nodes)
    throw MbcError("MBC encode: " + std::to_string(labels.size()) + " labels for " +
                   std::to_string(l.nodes) + " nodes");
  return labels;
}

}  // namespace

std::string code_name(uint8_t code) {
  switch (code) {
    case 2: return "REGULAR_DATA (2)";
    case 4: return "GOTO_NEXT_STEP (4)";
    case 5: return "ABORT (5)";
    case 6: return "REGULAR_DATA_AND_GOTO_NEXT_STEP (6)";
    case 7: return "NEGOTIATION (7)";
    case 8: return "OK (8)";
    default: return "unknown code " + std::to_string(code);
  }
}

// ---- Layout ------------------------------------------------------------------------------

uint32_t MbcLayout::flags() const {
  return kMbcNodal | rotation | (labels ? kMbcLabels : 0) | (accelerations ? kMbcAccelerations : 0);
}

MbcLayout MbcLayout::from_flags(uint32_t flags, uint32_t nodes) {
  if ((flags & 0x3) != kMbcNodal) throw MbcError("MBC: only the nodal interface is supported (flags " + std::to_string(flags) + ")");
  if (flags & kMbcRefNode) throw MbcError("MBC: a reference node is not supported");
  const uint32_t rot = flags & kMbcRotMask;
  if (rot != 0 && rot != kMbcRotTheta && rot != kMbcRotMatrix && rot != kMbcRotEuler123)
    throw MbcError("MBC: more than one orientation format in flags " + std::to_string(flags));
  MbcLayout l;
  l.nodes = nodes;
  l.labels = (flags & kMbcLabels) != 0;
  l.rotation = rot;
  l.accelerations = (flags & kMbcAccelerations) != 0;
  return l;
}

size_t MbcLayout::rotation_doubles() const {
  return rotation == kMbcRotMatrix ? 9 : rotation == 0 ? 0 : 3;
}

size_t MbcLayout::kinematics_bytes() const {
  const bool rot = rotation != 0;
  size_t per_node = 3 + rotation_doubles() + 3 + (rot ? 3 : 0);
  if (accelerations) per_node += rot ? 6 : 3;
  return label_words() * sizeof(uint32_t) + per_node * nodes * sizeof(double);
}

size_t MbcLayout::forces_bytes() const {
  return label_words() * sizeof(uint32_t) + (rotation != 0 ? 6 : 3) * nodes * sizeof(double);
}

std::string MbcLayout::describe() const {
  std::string s = std::to_string(nodes) + (nodes == 1 ? " node" : " nodes");
  s += labels ? ", labels" : ", no labels";
  s += rotation == kMbcRotMatrix ? ", orientation matrix"
       : rotation == kMbcRotTheta ? ", orientation vector"
       : rotation == kMbcRotEuler123 ? ", euler 123" : ", orientation none";
  s += accelerations ? ", accelerations" : ", no accelerations";
  return s;
}

// ---- Blocks ------------------------------------------------------------------------------

std::vector<char> encode_kinematics(const MbcLayout& l, const NodalKinematics& k) {
  std::vector<char> out;
  Packer p(&out);
  const size_t n3 = 3 * l.nodes;
  if (l.labels) {
    p.put(labels_of(l, k.labels), l.nodes, "labels");
    p.pad_words(l.nodes % 2);
  }
  p.put(k.x, n3, "x");
  if (l.rotation != 0) p.put(k.rotation, l.rotation_doubles() * l.nodes, "rotation");
  p.put(k.v, n3, "v");
  if (l.rotation != 0) p.put(k.omega, n3, "omega");
  if (l.accelerations) {
    p.put(k.a, n3, "a");
    if (l.rotation != 0) p.put(k.omega_dot, n3, "omega_dot");
  }
  return out;
}

NodalKinematics decode_kinematics(const MbcLayout& l, const std::vector<char>& bytes) {
  if (bytes.size() != l.kinematics_bytes())
    throw MbcError("MBC decode: kinematics block of " + std::to_string(bytes.size()) + " bytes, expected " +
                   std::to_string(l.kinematics_bytes()));
  Unpacker u(bytes);
  NodalKinematics k;
  const size_t n3 = 3 * l.nodes;
  if (l.labels) {
    k.labels = u.take<uint32_t>(l.nodes);
    u.skip_words(l.nodes % 2);
  }
  k.x = u.take<double>(n3);
  if (l.rotation != 0) k.rotation = u.take<double>(l.rotation_doubles() * l.nodes);
  k.v = u.take<double>(n3);
  if (l.rotation != 0) k.omega = u.take<double>(n3);
  if (l.accelerations) {
    k.a = u.take<double>(n3);
    if (l.rotation != 0) k.omega_dot = u.take<double>(n3);
  }
  return k;
}

std::vector<char> encode_forces(const MbcLayout& l, const NodalForces& f) {
  std::vector<char> out;
  Packer p(&out);
  if (l.labels) {
    p.put(labels_of(l, f.labels), l.nodes, "labels");
    p.pad_words(l.nodes % 2);
  }
  p.put(f.f, 3 * l.nodes, "f");
  if (l.rotation != 0) p.put(f.m, 3 * l.nodes, "m");
  return out;
}

NodalForces decode_forces(const MbcLayout& l, const std::vector<char>& bytes) {
  if (bytes.size() != l.forces_bytes())
    throw MbcError("MBC decode: forces block of " + std::to_string(bytes.size()) + " bytes, expected " +
                   std::to_string(l.forces_bytes()));
  Unpacker u(bytes);
  NodalForces f;
  if (l.labels) {
    f.labels = u.take<uint32_t>(l.nodes);
    u.skip_words(l.nodes % 2);
  }
  f.f = u.take<double>(3 * l.nodes);
  if (l.rotation != 0) f.m = u.take<double>(3 * l.nodes);
  return f;
}

// ---- The channel -------------------------------------------------------------------------

MbcChannel::MbcChannel(int fd, std::function<void()> alive, int poll_ms)
    : fd_(fd), alive_(std::move(alive)), poll_ms_(poll_ms) {}

MbcChannel::~MbcChannel() {
  if (fd_ >= 0) ::close(fd_);
}

void MbcChannel::read_bytes(void* data, size_t n, const char* what) {
  char* p = static_cast<char*>(data);
  while (n > 0) {
    pollfd pfd{fd_, POLLIN, 0};
    const int ready = ::poll(&pfd, 1, poll_ms_);
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) throw MbcError(std::string("MBC: poll failed reading ") + what + ": " + std::strerror(errno));
    if (ready == 0) {
      if (alive_) alive_();
      continue;
    }
    const ssize_t got = ::recv(fd_, p, n, 0);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw MbcError(std::string("MBC: recv failed reading ") + what + ": " + std::strerror(errno));
    if (got == 0) {
      if (alive_) alive_();  // a dead MBDyn says so with its exit status
      throw MbcError(std::string("MBDyn closed the connection while pdsim was reading ") + what);
    }
    p += got;
    n -= static_cast<size_t>(got);
  }
}

void MbcChannel::write_bytes(const void* data, size_t n, const char* what) {
  const char* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t sent = ::send(fd_, p, n, MSG_NOSIGNAL);
    if (sent < 0 && errno == EINTR) continue;
    if (sent < 0) {
      const int err = errno;
      if (alive_) alive_();
      throw MbcError(std::string("MBC: send failed writing ") + what + ": " + std::strerror(err));
    }
    p += sent;
    n -= static_cast<size_t>(sent);
  }
}

void MbcChannel::negotiate(const MbcLayout& layout) {
  const uint8_t cmd = static_cast<uint8_t>(MbcCode::kNegotiation);
  const uint32_t words[2] = {layout.flags(), layout.nodes};
  write_bytes(&cmd, 1, "the negotiation code");
  write_bytes(words, sizeof words, "the negotiation flags and node count");
  uint8_t answer = 0;
  read_bytes(&answer, 1, "MBDyn's answer to the negotiation");
  if (answer == static_cast<uint8_t>(MbcCode::kOk)) {
    layout_ = layout;
    return;
  }
  if (answer == static_cast<uint8_t>(MbcCode::kAbort))
    throw MbcError("MBDyn refused the negotiation (" + layout.describe() + "): its external structural "
                   "force must list exactly these nodes with `labels, yes, orientation, orientation "
                   "matrix, accelerations, yes` (MBDyn names the mismatch in its log, e.g. \"node number "
                   "mismatch (local=N, remote=M)\")");
  throw MbcError("MBDyn answered the negotiation with " + code_name(answer) + ", expected OK (8) or ABORT (5)");
}

MbcCode MbcChannel::receive(NodalKinematics* out) {
  uint8_t code = 0;
  read_bytes(&code, 1, "MBDyn's message code");
  ++messages_;
  switch (code) {
    case 2:
    case 6: {
      std::vector<char> block(layout_.kinematics_bytes());
      read_bytes(block.data(), block.size(), "MBDyn's kinematics block");
      *out = decode_kinematics(layout_, block);
      return static_cast<MbcCode>(code);
    }
    case 5:
      return MbcCode::kAbort;
    default:
      throw MbcError("MBDyn sent " + code_name(code) + " where kinematics (2 or 6) or the end (5) was expected");
  }
}

void MbcChannel::reply(MbcCode code, const NodalForces& forces) {
  if (code != MbcCode::kRegularData && code != MbcCode::kRegularDataAndGotoNextStep)
    throw std::logic_error("MBC: forces go only with REGULAR_DATA (2) or REGULAR_DATA_AND_GOTO_NEXT_STEP (6)");
  std::vector<char> msg(1, static_cast<char>(code));
  const std::vector<char> block = encode_forces(layout_, forces);
  msg.insert(msg.end(), block.begin(), block.end());
  write_bytes(msg.data(), msg.size(), "the forces");
}

void MbcChannel::reply(MbcCode code) {
  if (code != MbcCode::kGotoNextStep && code != MbcCode::kAbort)
    throw std::logic_error("MBC: only GOTO_NEXT_STEP (4) and ABORT (5) go without data");
  const uint8_t c = static_cast<uint8_t>(code);
  write_bytes(&c, 1, "the reply code");
}

int connect_unix(const std::string& path, double timeout_s, const std::function<void()>& alive) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.size() >= sizeof addr.sun_path)
    throw MbcError("the socket path `" + path + "` is longer than " + std::to_string(sizeof addr.sun_path - 1) +
                   " characters; give a shorter one");
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd < 0) throw MbcError(std::string("socket(AF_UNIX) failed: ") + std::strerror(errno));
    if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0) return fd;
    const int err = errno;
    ::close(fd);
    if (err != ENOENT && err != ECONNREFUSED)
      throw MbcError("cannot connect to MBDyn's socket `" + path + "`: " + std::strerror(err));
    if (alive) alive();
    if (std::chrono::steady_clock::now() > deadline)
      throw MbcError("MBDyn's socket `" + path + "` did not accept a connection within " +
                     std::to_string(static_cast<int>(timeout_s)) + " s (last error: " + std::strerror(err) + ")");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

}  // namespace pdsim::mbdyn
