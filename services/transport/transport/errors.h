// Errors of the transport layer. Every message names the topic, and for waits the peer and the
// step awaited, so that a stalled co-simulation says which handshake stalled.
#pragma once

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

namespace pdsim::transport {

class TransportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A wait ran out of time.
class TimeoutError : public TransportError {
 public:
  using TransportError::TransportError;
};

// Every writer the wait depended on lost liveliness (its process died or hung).
class PeerLostError : public TransportError {
 public:
  using TransportError::TransportError;
};

// What a wait is for, supplied by the caller: "waiting for <awaited> from <peer> on <topic>".
struct WaitContext {
  std::string peer;     // e.g. "adapter-sdof"
  std::string awaited;  // e.g. "Kinematics step 42"
  std::string topic;    // filled in by the reader when left empty
  std::string run_id;   // filled in by the reader when left empty
  uint32_t case_id = 0;
};

// The caller's part of a WaitContext; the reader fills in the topic and run.
inline WaitContext wait_context(std::string peer, std::string awaited, uint32_t case_id = 0) {
  return WaitContext{std::move(peer), std::move(awaited), "", "", case_id};
}

// "timed out after 2.000 s waiting for Kinematics step 42 from adapter-sdof on topic
// pdsim_kinematics (run r1, case 3; 1 writer alive)".
// `stalled`: time this process was not running during the wait (not counted in `waited`).
std::string timeout_message(const WaitContext& context, std::chrono::nanoseconds waited,
                            int alive_writers,
                            std::chrono::nanoseconds stalled = std::chrono::nanoseconds::zero());
std::string peer_lost_message(const WaitContext& context, const std::string& lost_writer);

// Throws TransportError("<what>: <Cyclone's error text>") for a negative return code.
int32_t dds_check(int32_t rc, const std::string& what);

}  // namespace pdsim::transport
