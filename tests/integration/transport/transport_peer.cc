// The other process of the transport tests.
//   pdsim-transport-peer echo RUN SECONDS   every message of run RUN is sent back in run
//                                           RUN-echo, unchanged but for the run id; READY is published there first
//   pdsim-transport-peer beat RUN           sends Kinematics step 1 in run RUN, then idles until
//                                           it is killed (the liveliness test kills it -9)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "transport/transport.h"

namespace pdsim::transport {
namespace {

using Clock = std::chrono::steady_clock;

template <class Msg>
struct Relay {
  Relay(Participant& from, Participant& to) : reader(from), writer(to), run_id(to.run_id()) {}
  // The test creates its echo readers before starting the peer: wait until they are matched,
  // or the first (volatile) echoes would go to no one.
  bool connected() { return writer.wait_for_readers(1, std::chrono::seconds(20)); }
  void forward() {
    for (Msg& message : reader.take()) {
      message.mutable_header()->set_run_id(run_id);  // a writer only sends its own run's messages
      writer.write(message);
    }
  }
  Reader<Msg> reader;
  Writer<Msg> writer;
  std::string run_id;
};

void publish_ready(Writer<wire::ServiceStatus>& status, Participant& participant) {
  wire::ServiceStatus ready;
  *ready.mutable_header() = participant.header(0, 0);
  ready.set_state(wire::ServiceStatus::READY);
  status.write(ready);
}

int echo(const std::string& run_id, double seconds) {
  Participant in(run_id, "echo-peer");
  Participant out(run_id + "-echo", "echo-peer");
  Relay<wire::Kinematics> kinematics(in, out);
  Relay<wire::Wrench> wrench(in, out);
  Relay<wire::WindowReport> report(in, out);
  Relay<wire::WindowCommand> command(in, out);
  Relay<wire::CaseAssignment> assignment(in, out);
  Relay<wire::ServiceStatus> status(in, out);
  Relay<wire::Telemetry> telemetry(in, out);
  Writer<wire::ServiceStatus> ready(out, WriterOptions{});
  const bool all_connected = kinematics.connected() && wrench.connected() && report.connected() &&
                             command.connected() && assignment.connected() && status.connected() &&
                             telemetry.connected();
  if (!all_connected) {
    std::fprintf(stderr, "pdsim-transport-peer: the test's echo readers never matched\n");
    return 1;
  }
  publish_ready(ready, out);
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    kinematics.reader.wait_until(Clock::now() + std::chrono::milliseconds(2));
    kinematics.forward();
    wrench.forward();
    report.forward();
    command.forward();
    assignment.forward();
    status.forward();
    telemetry.forward();
  }
  return 0;
}

int beat(const std::string& run_id) {
  Participant participant(run_id, "beat-peer");
  Writer<wire::Kinematics> writer(participant);
  if (!writer.wait_for_readers(1, std::chrono::seconds(20))) return 1;
  wire::Kinematics kinematics;
  *kinematics.mutable_header() = participant.header(0, 1);
  writer.write(kinematics);
  for (;;) std::this_thread::sleep_for(std::chrono::seconds(1));
}

}  // namespace
}  // namespace pdsim::transport

int main(int argc, char** argv) {
  const std::string mode = argc > 1 ? argv[1] : "";
  try {
    if (mode == "echo" && argc == 4) return pdsim::transport::echo(argv[2], std::atof(argv[3]));
    if (mode == "beat" && argc == 3) return pdsim::transport::beat(argv[2]);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "pdsim-transport-peer: %s\n", error.what());
    return 1;
  }
  std::fprintf(stderr, "usage: pdsim-transport-peer echo RUN SECONDS | beat RUN\n");
  return 2;
}
