// Which Cyclone DDS configuration a process uses. By default the loopback-only one
// (deploy/dds/loopback.xml): nothing leaves 127.0.0.0/8 unless the user passes another file.
#pragma once

#include <string>

namespace pdsim::transport {

// Sets CYCLONEDDS_URI for this process, before any domain exists:
//  * flag_value non-empty (the --dds-config FILE flag): file://FILE, overriding the environment;
//  * else CYCLONEDDS_URI already set: left as the user set it;
//  * else the loopback config found by default_dds_config_path().
// Returns the URI in effect. Throws TransportError when the file does not exist. When that
// configuration selects only the loopback interface, the process's sockets are bound to the
// loopback address too (transport/loopback_bind.h).
std::string configure_dds(const std::string& flag_value = "");

// Called by Participant: configure_dds("") unless the process already called configure_dds.
void ensure_dds_configured();

// deploy/dds/loopback.xml, looked for above the executable's directory (build trees, an
// installed tree with share/pdsim) and then in the source tree the library was built from.
std::string default_dds_config_path();

}  // namespace pdsim::transport
