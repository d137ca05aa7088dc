// Typed endpoints: Writer<Msg> and Reader<Msg> carry a protobuf wire message (wire.proto) in
// the envelope's payload, on the message's topic (TopicFor<Msg>) with the QoS table's QoS.
#pragma once

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "transport/envelope_reader.h"
#include "transport/envelope_writer.h"
#include "transport/errors.h"
#include "transport/participant.h"
#include "transport/topics.h"
#include "transport/wait_budget.h"

namespace pdsim::transport {

struct WriterOptions {
  std::optional<TopicKind> qos_kind;  // unset: the topic's kind (set only to test a mismatch)
};

template <class Msg>
class Writer {
 public:
  explicit Writer(Participant& participant, WriterOptions options = {})
      : Writer(participant, TopicFor<Msg>::spec, options) {}
  Writer(Participant& participant, TopicSpec topic, WriterOptions options = {})
      : core_(participant, topic, options.qos_kind.value_or(topic.kind)) {}

  // Case and step travel from message.header(); its run id must be empty or the participant's.
  void write(const Msg& message) {
    const wire::Header& header = message.header();
    const std::string& run_id = core_.participant().run_id();
    if (!header.run_id().empty() && header.run_id() != run_id)
      throw TransportError("writing a message of run " + header.run_id() + " on topic " +
                           core_.topic_name() + " of run " + run_id);
    message.SerializeToString(&buffer_);  // buffer_ keeps its capacity between writes
    std::string instance = instance_of(message);
    if (instance.empty()) instance = core_.participant().service();
    core_.write(header.case_id(), header.step(), instance, buffer_);
  }

  int matched_readers() const { return core_.matched_readers(); }
  int matched_readers_of_case(uint32_t case_id) const { return core_.matched_readers_of_case(case_id); }
  bool wait_for_readers(int count, std::chrono::nanoseconds timeout,
                        std::optional<uint32_t> of_case = std::nullopt) const {
    return core_.wait_for_readers(count, timeout, of_case);
  }
  const std::string& topic_name() const { return core_.topic_name(); }

 private:
  EnvelopeWriter core_;
  std::string buffer_;
};

template <class Msg>
class Reader {
 public:
  using Predicate = std::function<bool(const Msg&)>;

  explicit Reader(Participant& participant, ReaderOptions options = {})
      : Reader(participant, TopicFor<Msg>::spec, std::move(options)) {}
  Reader(Participant& participant, TopicSpec topic, ReaderOptions options = {})
      : core_(std::make_unique<EnvelopeReader>(participant, topic, options)), spin_(options.spin) {}

  // Every message received so far, oldest first (including any a wait set aside).
  std::vector<Msg> take() {
    pull();
    std::vector<Msg> out(std::make_move_iterator(pending_.begin()),
                         std::make_move_iterator(pending_.end()));
    pending_.clear();
    return out;
  }

  // The first message that matches, waiting up to `timeout` of this process's running time
  // (WaitBudget); the ones that do not match are kept for later calls (a pipelined step k+1
  // may arrive before step k is asked for).
  std::optional<Msg> wait_for(const Predicate& match, std::chrono::nanoseconds timeout) {
    WaitBudget budget(timeout);
    return wait_within(match, budget);
  }

  // As wait_for, but throws TimeoutError (or PeerLostError when every writer lost liveliness)
  // with a message naming the peer, the step awaited, the topic, run and case.
  Msg expect(const Predicate& match, std::chrono::nanoseconds timeout, WaitContext context) {
    WaitBudget budget(timeout);
    if (std::optional<Msg> found = wait_within(match, budget)) return std::move(*found);
    fill(context);
    if (core_->peer_gone()) {
      const std::vector<std::string> lost = core_->lost_writers();
      throw PeerLostError(peer_lost_message(context, lost.empty() ? "?" : lost.back()));
    }
    throw TimeoutError(timeout_message(context, budget.counted(), alive_writers(), budget.stalled()));
  }

  // Exactly step `step` of case `case_id` from `peer`; older steps from that peer are dropped.
  Msg expect_step(const std::string& peer, uint32_t case_id, uint64_t step,
                  std::chrono::nanoseconds timeout) {
    discard_if([&](const Msg& m) { return is_from(m, peer, case_id) && m.header().step() < step; });
    const std::string awaited = Msg::descriptor()->name() + " step " + std::to_string(step);
    return expect([&](const Msg& m) { return is_from(m, peer, case_id) && m.header().step() == step; },
                  timeout, WaitContext{peer, awaited, "", "", case_id});
  }

  // Drops the set-aside messages that match (at debug); returns how many.
  size_t discard_if(const Predicate& match) {
    pull();
    size_t dropped = 0;
    for (auto it = pending_.begin(); it != pending_.end();) {
      if (!match(*it)) { ++it; continue; }
      spdlog::debug("{}: dropped step {} from {}: not needed any more", core_->topic_name(),
                    it->header().step(), it->header().sender());
      it = pending_.erase(it);
      ++dropped;
    }
    return dropped;
  }

  int alive_writers() const { return core_->alive_writers(); }
  std::vector<std::string> lost_writers() const { return core_->lost_writers(); }
  bool peer_gone() const { return core_->peer_gone(); }
  int incompatible_qos_events() const { return core_->incompatible_qos_events(); }
  long rejected_samples() const { return core_->rejected_samples(); }
  const std::string& topic_name() const { return core_->topic_name(); }
  // Blocks until something may have arrived (or a writer was lost), at most until deadline.
  void wait_until(std::chrono::steady_clock::time_point deadline) { core_->wait_until(deadline); }

 private:
  static bool is_from(const Msg& m, const std::string& peer, uint32_t case_id) {
    return m.header().case_id() == case_id && (peer.empty() || m.header().sender() == peer);
  }

  std::optional<Msg> wait_within(const Predicate& match, WaitBudget& budget) {
    const auto spin_until = std::chrono::steady_clock::now() + std::min<std::chrono::nanoseconds>(spin_, budget.left());
    std::chrono::nanoseconds asked{0};  // the slice last waited
    for (;;) {
      pull();
      if (std::optional<Msg> found = extract(match)) return found;
      if (std::chrono::steady_clock::now() < spin_until) continue;
      budget.count(asked);
      if (core_->peer_gone() || budget.spent()) return std::nullopt;
      asked = budget.slice();
      core_->wait_until(std::chrono::steady_clock::now() + asked);
    }
  }

  void pull() {
    for (ReceivedEnvelope& envelope : core_->take()) {
      Msg message;
      if (!message.ParseFromString(envelope.payload)) {
        spdlog::error("{}: dropped step {} from {}: the payload is not a {}", core_->topic_name(),
                      envelope.step, envelope.sender, Msg::descriptor()->full_name());
        continue;
      }
      pending_.push_back(std::move(message));
    }
  }

  std::optional<Msg> extract(const Predicate& match) {
    for (auto it = pending_.begin(); it != pending_.end(); ++it) {
      if (!match(*it)) continue;
      Msg found = std::move(*it);
      pending_.erase(it);
      return found;
    }
    return std::nullopt;
  }

  void fill(WaitContext& context) const {
    if (context.topic.empty()) context.topic = core_->topic_name();
    if (context.run_id.empty()) context.run_id = core_->run_id();
  }

  std::unique_ptr<EnvelopeReader> core_;  // stable address: the listeners hold a pointer
  std::chrono::microseconds spin_;
  std::deque<Msg> pending_;
};

}  // namespace pdsim::transport
