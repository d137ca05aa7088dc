#include "transport/peer_check.h"

#include <mutex>
#include <utility>

namespace pdsim::transport {
namespace {

std::mutex g_mutex;
PeerRunningCheck g_check;

}  // namespace

void set_peer_running_check(PeerRunningCheck check) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_check = std::move(check);
}

bool peer_still_running(const std::string& service) {
  PeerRunningCheck check;
  {
    std::lock_guard<std::mutex> lock(g_mutex);
    check = g_check;
  }
  return check && check(service);
}

}  // namespace pdsim::transport
