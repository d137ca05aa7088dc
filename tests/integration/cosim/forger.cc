// A process that is not part of a run but joins its DDS partition (the run id is on the
// services' command lines) and forges the orchestrator's WindowCommands with another amplitude:
// for every command it sees, the same command for the next window, sent ahead of the real one.
//   pdsim-test-forger RUN_ID CASE AMPLITUDE SECONDS [random-key]
// random-key: sign the forgeries with a key of its own (it cannot know the run's secret), so
// that their MAC is there but wrong; without it they carry none.
// Runs SECONDS (or until the run's STOP), says when it starts forging and, at the end, how many
// commands it forged.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>

#include "transport/transport.h"

namespace pdsim::transport {
namespace {

using Clock = std::chrono::steady_clock;

// The prefix of window `window`'s checkpoint next to `prefix` (<case dir>/checkpoints/wNNNNN).
std::string checkpoint_of(const std::string& prefix, uint32_t window) {
  if (prefix.empty()) return "";
  char name[16];
  std::snprintf(name, sizeof name, "w%05u", window);
  return prefix.substr(0, prefix.rfind('/') + 1) + name;
}

wire::WindowCommand next_window(const wire::WindowCommand& real, double amplitude) {
  wire::WindowCommand forged = real;
  const uint32_t window = real.header().window() + 1;
  forged.mutable_header()->set_window(window);
  forged.mutable_header()->set_step(real.header().step() + real.exchanges());
  forged.set_amplitude(amplitude);
  forged.set_checkpoint(checkpoint_of(real.checkpoint(), window));
  return forged;
}

int forge(const std::string& run_id, uint32_t case_id, double amplitude, double seconds,
          bool random_key) {
  // Reads without a secret (nothing is checked); writes under the name the services take
  // commands from.
  Participant listener(run_id, "forger");
  Participant participant(
      run_id, "orchestrator",
      random_key ? std::optional<RunSecret>(generate_run_secret()) : std::nullopt);
  ReaderOptions only_case;
  only_case.case_id = case_id;
  Reader<wire::WindowCommand> commands(listener, only_case);
  Writer<wire::WindowCommand> writer(participant);
  std::optional<wire::WindowCommand> latest;
  long forged = 0;
  const auto end = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < end) {
    for (const wire::WindowCommand& c : commands.take()) {
      if (c.amplitude() == amplitude) continue;  // one of ours
      if (c.action() == wire::WindowCommand::STOP) {
        std::printf("forger: %ld commands forged\n", forged);
        return 0;
      }
      if (c.action() == wire::WindowCommand::CONTINUE) latest = c;
    }
    if (latest) {
      if (forged == 0) {
        std::printf("forger: forging commands from window %u on\n", latest->header().window());
        std::fflush(stdout);
      }
      wire::WindowCommand now = *latest;
      now.set_amplitude(amplitude);
      writer.write(now);
      writer.write(next_window(*latest, amplitude));
      forged += 2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("forger: %ld commands forged\n", forged);
  return 0;
}

}  // namespace
}  // namespace pdsim::transport

int main(int argc, char** argv) {
  const bool random_key = argc == 6 && std::string(argv[5]) == "random-key";
  if (argc != 5 && !random_key) {
    std::fprintf(stderr, "usage: pdsim-test-forger RUN_ID CASE AMPLITUDE SECONDS [random-key]\n");
    return 2;
  }
  return pdsim::transport::forge(argv[1], static_cast<uint32_t>(std::atoi(argv[2])),
                                 std::atof(argv[3]), std::atof(argv[4]), random_key);
}
