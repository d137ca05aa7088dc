#include "transport/loopback_bind.h"

#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <regex>

namespace pdsim::transport {
namespace {

std::atomic<bool> g_loopback{false};

bool is_loopback_address(const std::string& address) {
  return address.rfind("127.", 0) == 0 || address == "::1" || address == "localhost";
}

// The value of attribute `name` in an element's attribute text, "" when absent.
std::string attribute(const std::string& attributes, const std::string& name) {
  const std::regex pattern("(^|\\s)" + name + "\\s*=\\s*\"([^\"]*)\"");
  std::smatch match;
  return std::regex_search(attributes, match, pattern) ? match[2].str() : "";
}

}  // namespace

bool selects_loopback_only(const std::string& config_text) {
  int interfaces = 0;
  const std::regex element(R"(<NetworkInterface\b([^>]*)>)");
  for (std::sregex_iterator it(config_text.begin(), config_text.end(), element), end; it != end;
       ++it) {
    const std::string attributes = (*it)[1].str();
    const std::string name = attribute(attributes, "name"),
                      address = attribute(attributes, "address");
    if (attribute(attributes, "autodetermine") == "true") return false;
    if (name != "lo" && !is_loopback_address(address)) return false;
    ++interfaces;
  }
  // Cyclone's older form of the same setting.
  const std::regex legacy(R"(<NetworkInterfaceAddress>\s*([^<\s]*)\s*</NetworkInterfaceAddress>)");
  for (std::sregex_iterator it(config_text.begin(), config_text.end(), legacy), end; it != end;
       ++it) {
    if ((*it)[1].str() != "lo" && !is_loopback_address((*it)[1].str())) return false;
    ++interfaces;
  }
  return interfaces > 0;
}

void bind_to_loopback(bool on) { g_loopback.store(on); }
bool binds_to_loopback() { return g_loopback.load(); }

}  // namespace pdsim::transport

// bind(2) for the programs that link this library: Cyclone's calls reach this definition before
// the C library's (symbol interposition by the executable). Async-signal-safe, like the call.
extern "C" int bind(int fd, const struct sockaddr* address, socklen_t length) noexcept {
  sockaddr_storage local;
  if (pdsim::transport::binds_to_loopback() && address != nullptr && length <= sizeof local) {
    std::memcpy(&local, address, length);
    if (local.ss_family == AF_INET && length >= sizeof(sockaddr_in)) {
      auto* v4 = reinterpret_cast<sockaddr_in*>(&local);
      if (v4->sin_addr.s_addr == htonl(INADDR_ANY)) {
        v4->sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        address = reinterpret_cast<const sockaddr*>(&local);
      }
    } else if (local.ss_family == AF_INET6 && length >= sizeof(sockaddr_in6)) {
      auto* v6 = reinterpret_cast<sockaddr_in6*>(&local);
      if (std::memcmp(&v6->sin6_addr, &in6addr_any, sizeof in6addr_any) == 0) {
        v6->sin6_addr = in6addr_loopback;
        address = reinterpret_cast<const sockaddr*>(&local);
      }
    }
  }
  return static_cast<int>(::syscall(SYS_bind, fd, address, length));
}
