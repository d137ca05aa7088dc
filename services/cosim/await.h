// Waiting for exactly one step (or window) of a peer while also watching for a stop: the
// services wait in short slices so that a STOP command or a lost peer ends the wait at once,
// and the timeout's message names the peer, the step and the topic (transport's format).
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>

#include "coupling/step_handshake.h"
#include "transport/transport.h"

namespace pdsim::cosim {

// Waits that are not one coupling step (solver set-up, settling, discovery): the step timeout
// (coupling.step_timeout, possibly well under a second) would be far too short for them.
inline constexpr std::chrono::seconds kStartupTimeout{600};

// The first message of `peer` (case `case_id`) that `match` accepts; messages of steps below
// `lowest_step` are dropped. nullopt when `stop()` became true first. Throws TimeoutError /
// PeerLostError naming peer and `awaited` ("Kinematics step 12").
// The timeout counts the time this process ran (transport::WaitBudget): a stop of the waiter
// itself (SIGSTOP of the run's process group) is not its peer's silence.
template <class Msg>
std::optional<Msg> await_message(transport::Reader<Msg>& reader, const std::string& run_id,
                                 const std::string& peer, uint32_t case_id, uint64_t lowest_step,
                                 const std::string& awaited, const std::function<bool(const Msg&)>& match,
                                 std::chrono::nanoseconds timeout, const std::function<bool()>& stop = {}) {
  const auto from_peer = [&](const Msg& m) { return m.header().case_id() == case_id && m.header().sender() == peer; };
  const auto wanted = [&](const Msg& m) { return from_peer(m) && match(m); };
  reader.discard_if([&](const Msg& m) { return from_peer(m) && m.header().step() < lowest_step; });
  transport::WaitContext context = transport::wait_context(peer, awaited, case_id);
  context.topic = reader.topic_name();
  context.run_id = run_id;
  transport::WaitBudget budget(timeout);
  for (;;) {
    const std::chrono::nanoseconds asked = budget.slice();
    if (std::optional<Msg> m = reader.wait_for(wanted, asked)) return m;
    budget.count(asked);
    if (reader.peer_gone()) {
      const auto lost = reader.lost_writers();
      throw transport::PeerLostError(transport::peer_lost_message(context, lost.empty() ? peer : lost.back()));
    }
    if (stop && stop()) return std::nullopt;
    if (budget.spent()) {
      if (std::optional<Msg> m = reader.wait_for(wanted, std::chrono::nanoseconds::zero())) return m;
      throw transport::TimeoutError(
          transport::timeout_message(context, budget.counted(), reader.alive_writers(), budget.stalled()));
    }
  }
}

// The message of `peer` with header step `step` (case `case_id`), as await_message.
template <class Msg>
std::optional<Msg> await_step(transport::Reader<Msg>& reader, const std::string& run_id,
                              const std::string& peer,
                              uint32_t case_id, uint64_t step, std::chrono::nanoseconds timeout,
                              const std::function<bool()>& stop = {}) {
  return await_message<Msg>(reader, run_id, peer, case_id, step, Msg::descriptor()->name() + " step " + std::to_string(step),
                            [step](const Msg& m) { return m.header().step() == step; }, timeout, stop);
}

// The step handshake's message `awaited` (coupling/step_handshake.h) of `peer`, as await_message.
template <class Msg>
std::optional<Msg> await_handshake(transport::Reader<Msg>& reader, const std::string& run_id,
                                   const std::string& peer, uint32_t case_id,
                                   const Awaited& awaited, std::chrono::nanoseconds timeout,
                                   const std::function<bool()>& stop = {}) {
  return await_message<Msg>(
      reader, run_id, peer, case_id, awaited.step, awaited.text(),
      [&awaited](const Msg& m) { return awaited.matches(m.header().step(), m.iteration()); },
      timeout, stop);
}

}  // namespace pdsim::cosim
