// The libmbc nodal protocol of MBDyn's `external structural` socket force, written from its
// public definition (MBDyn's libraries/libmbc/mbc.{h,c}, mbdyn/struct/strext.cc): one-byte
// codes, a negotiation of flags and node count, then per exchange one packed block of
// native-endian doubles each way. Both halves are here: the adapter uses the peer side
// (MbcChannel), the protocol test's scripted MBDyn the encoders of the MBDyn side.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pdsim::mbdyn {

// The one-byte codes (libmbc ESCmd). What each means in LOOSE and TIGHT: docs/mbdyn.md.
enum class MbcCode : uint8_t {
  kRegularData = 2,                // data follows; from the peer: "not converged"
  kGotoNextStep = 4,               // from the peer: converged, no data (keep the old forces)
  kAbort = 5,                      // from MBDyn: simulation over; from the peer: stop at step end
  kRegularDataAndGotoNextStep = 6, // data follows; from the peer: "converged"
  kNegotiation = 7,
  kOk = 8,
};
std::string code_name(uint8_t code);  // "REGULAR_DATA (2)", "unknown code 9"

// Negotiation flags (libmbc MBCType).
constexpr uint32_t kMbcNodal = 0x2, kMbcRefNode = 0x4, kMbcAccelerations = 0x8, kMbcLabels = 0x10;
constexpr uint32_t kMbcRotTheta = 0x100, kMbcRotMatrix = 0x200, kMbcRotEuler123 = 0x400;
constexpr uint32_t kMbcRotMask = kMbcRotTheta | kMbcRotMatrix | kMbcRotEuler123;

// Which fields travel and how many nodes: sizes and offsets of both blocks.
struct MbcLayout {
  uint32_t nodes = 0;
  bool labels = true;
  uint32_t rotation = kMbcRotMatrix;  // kMbcRot* or 0 (none: no orientation, omega, moments)
  bool accelerations = true;

  uint32_t flags() const;
  // Throws MbcError naming what is not supported (reference node, modal, two rotations).
  static MbcLayout from_flags(uint32_t flags, uint32_t nodes);
  size_t label_words() const { return labels ? nodes + nodes % 2 : 0; }  // padded to doubles
  size_t rotation_doubles() const;  // per node: 9, 3 or 0
  size_t kinematics_bytes() const;
  size_t forces_bytes() const;
  std::string describe() const;  // "3 nodes, labels, orientation matrix, accelerations"
};

// One kinematics block, field by field across nodes, global frame (strext.cc's order).
struct NodalKinematics {
  std::vector<uint32_t> labels;  // with labels
  std::vector<double> x;         // 3N, m
  std::vector<double> rotation;  // 9N column-major (R), or 3N (theta; Euler 123 in degrees)
  std::vector<double> v;         // 3N, m/s
  std::vector<double> omega;     // 3N, rad/s (with an orientation)
  std::vector<double> a;         // 3N, m/s^2 (with accelerations)
  std::vector<double> omega_dot; // 3N, rad/s^2 (with accelerations and an orientation)
};

struct NodalForces {
  std::vector<uint32_t> labels;  // with labels
  std::vector<double> f;         // 3N, N, global frame
  std::vector<double> m;         // 3N, N m, about the node (with an orientation)
};

std::vector<char> encode_kinematics(const MbcLayout& layout, const NodalKinematics& k);
NodalKinematics decode_kinematics(const MbcLayout& layout, const std::vector<char>& bytes);
std::vector<char> encode_forces(const MbcLayout& layout, const NodalForces& f);
NodalForces decode_forces(const MbcLayout& layout, const std::vector<char>& bytes);

class MbcError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The peer's end of a connected socket. Every read polls; while it waits, `alive` is called
// every `poll_ms` and may throw (e.g. "MBDyn exited with status 1; see its log").
class MbcChannel {
 public:
  MbcChannel(int fd, std::function<void()> alive, int poll_ms = 200);
  ~MbcChannel();  // closes the socket
  MbcChannel(const MbcChannel&) = delete;
  MbcChannel& operator=(const MbcChannel&) = delete;

  // Sends 7, flags, node count; MBDyn answers 8 (accepted) or 5: throws MbcError saying which
  // settings MBDyn checks, so the message can name the input's external structural force.
  void negotiate(const MbcLayout& layout);
  // Reads one message: REGULAR_DATA or REGULAR_DATA_AND_GOTO_NEXT_STEP with their block
  // (returned code), or ABORT (MBDyn is done; no data). Throws MbcError on anything else.
  MbcCode receive(NodalKinematics* out);
  // Replies: REGULAR_DATA / REGULAR_DATA_AND_GOTO_NEXT_STEP with `forces`, GOTO_NEXT_STEP or
  // ABORT without.
  void reply(MbcCode code, const NodalForces& forces);
  void reply(MbcCode code);  // GOTO_NEXT_STEP or ABORT

  const MbcLayout& layout() const { return layout_; }
  uint64_t messages() const { return messages_; }

  // Byte level (used by the scripted peer too).
  void read_bytes(void* data, size_t n, const char* what);
  void write_bytes(const void* data, size_t n, const char* what);

 private:
  int fd_;
  std::function<void()> alive_;
  int poll_ms_;
  MbcLayout layout_;
  uint64_t messages_ = 0;
};

// Connects to a unix socket path, retrying every 0.1 s while it does not exist or refuses
// (MBDyn creates it while parsing its input), calling `alive` between tries; throws MbcError
// after `timeout_s`.
int connect_unix(const std::string& path, double timeout_s, const std::function<void()>& alive);

}  // namespace pdsim::mbdyn
