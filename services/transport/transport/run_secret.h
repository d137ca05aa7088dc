// The run's secret: 32 random bytes the orchestrator makes for each run and hands privately to
// the processes of the run (an inherited pipe, or a file only its user can read). Every envelope
// of the run carries a MAC made with it (transport/envelope_mac.h), so that a process outside the
// run, which can join the run's partition, cannot pass off samples as the run's.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

namespace pdsim::transport {

inline constexpr size_t kRunSecretSize = 32;
using RunSecret = std::array<uint8_t, kRunSecretSize>;

// From the kernel's random source (getrandom); throws TransportError if it fails.
RunSecret generate_run_secret();

// Reads the secret from `fd` (exactly kRunSecretSize bytes, then the end of the pipe or file)
// and closes it. Throws TransportError saying what is wrong.
RunSecret read_run_secret_fd(int fd);

// The secret in `path`: a regular file (not a link) of this user that no other user can read or
// write (mode 0600 or stricter), of exactly kRunSecretSize bytes. Throws TransportError naming
// the file and what to do.
RunSecret read_run_secret_file(const std::string& path);

// Writes the secret to `path` with mode 0600; an existing file there is replaced, not followed.
void write_run_secret_file(const std::string& path, const RunSecret& secret);

// A pipe that holds the secret: returns its read end (close-on-exec, above the standard
// streams) for a child to inherit; the write end is closed.
int secret_pipe(const RunSecret& secret);

}  // namespace pdsim::transport
