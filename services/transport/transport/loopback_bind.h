// Loopback-only sockets. Cyclone DDS 0.10 binds its unicast receive sockets to the wildcard
// address (0.0.0.0) whatever its configuration: its UDP transport sets "bind to any" for every
// unicast receive socket, and no option of 0.10 changes that. With a configuration that selects
// only the loopback interface, such a socket still takes datagrams from the network. So this
// library defines bind(2) for its programs: while bind_to_loopback(true), a bind to the wildcard
// address becomes a bind to the loopback address (127.0.0.1, ::1), and every other bind goes
// through unchanged. configure_dds switches it on for a loopback-only configuration.
#pragma once

#include <string>

namespace pdsim::transport {

// True when the Cyclone configuration text names network interfaces and every one of them is
// the loopback interface (name "lo", an address in 127.0.0.0/8, or ::1).
bool selects_loopback_only(const std::string& config_text);

void bind_to_loopback(bool on);
bool binds_to_loopback();

}  // namespace pdsim::transport
