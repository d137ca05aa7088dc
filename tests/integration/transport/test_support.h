// Helpers of the transport tests: unique run ids, a captured log, a child peer process.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>

namespace pdsim::transport::testing {

using namespace std::chrono_literals;

// How long a test waits for discovery/delivery that should take milliseconds on loopback.
inline constexpr std::chrono::seconds kDeliveryTimeout{10};

// A run id no other test (or parallel ctest job) uses: the tests' isolation is the partition.
std::string unique_run_id(const std::string& label);

// Routes spdlog's default logger into a string for the test's lifetime (debug level).
class LogCapture {
 public:
  LogCapture();
  ~LogCapture();
  std::string text() const;

 private:
  std::shared_ptr<std::ostringstream> stream_;
  std::shared_ptr<spdlog::logger> previous_;
};

// The test peer (transport_peer.cc) as a child process; killed and reaped on destruction.
class PeerProcess {
 public:
  explicit PeerProcess(const std::vector<std::string>& arguments);
  ~PeerProcess();
  PeerProcess(const PeerProcess&) = delete;
  PeerProcess& operator=(const PeerProcess&) = delete;

  void kill_hard();  // SIGKILL: no goodbye on the wire, as when a service crashes
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
};

}  // namespace pdsim::transport::testing
