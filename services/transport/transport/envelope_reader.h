// The untyped half of Reader<Msg>: one DDS reader of envelopes on one topic of a run, with a
// waitset, the run/case filter, and the liveliness and incompatible-QoS listeners.
#pragma once

#include <dds/dds.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "transport/participant.h"
#include "transport/topics.h"

namespace pdsim::transport {

struct ReceivedEnvelope {
  uint32_t case_id = 0;
  uint64_t step = 0;
  std::string sender;
  std::string payload;
};

// Called on a DDS listener thread when a writer lost liveliness (its process died or hung);
// the argument names the writer's service. Keep it short and thread-safe.
using WriterLostCallback = std::function<void(const std::string& writer)>;

struct ReaderOptions {
  std::optional<uint32_t> case_id;       // only this case; unset: every case of the run
  std::optional<TopicKind> qos_kind;     // unset: the topic's kind (set only to test a mismatch)
  WriterLostCallback on_writer_lost;
  // Before blocking on the waitset, poll this long: saves a thread wake-up per message when the
  // answer is due within microseconds (a lock-step handshake), at the price of a busy core.
  std::chrono::microseconds spin{0};
};

class EnvelopeReader {
 public:
  EnvelopeReader(Participant& participant, TopicSpec topic, const ReaderOptions& options);
  ~EnvelopeReader();
  EnvelopeReader(const EnvelopeReader&) = delete;
  EnvelopeReader& operator=(const EnvelopeReader&) = delete;

  // Everything received so far that is for this run and case (the rest is dropped, at debug).
  std::vector<ReceivedEnvelope> take();
  // Blocks until data may be available, a writer lost liveliness, or the deadline.
  void wait_until(std::chrono::steady_clock::time_point deadline);

  int alive_writers() const { return alive_writers_.load(); }
  // Every writer that lost liveliness so far (service names), oldest first.
  std::vector<std::string> lost_writers() const;
  // True when a writer lost liveliness and none has been alive since: the peer is gone.
  bool peer_gone() const;
  int incompatible_qos_events() const { return incompatible_qos_events_.load(); }

  const std::string& topic_name() const { return topic_name_; }
  const std::string& run_id() const { return participant_.run_id(); }
  std::optional<uint32_t> case_filter() const { return case_id_; }

 private:
  static void on_liveliness_changed(dds_entity_t reader, const dds_liveliness_changed_status_t status,
                                    void* self);
  static void on_requested_incompatible_qos(dds_entity_t reader,
                                            const dds_requested_incompatible_qos_status_t status,
                                            void* self);
  void writer_became_alive(dds_entity_t reader, dds_instance_handle_t writer);
  void writer_lost(dds_instance_handle_t writer);
  bool accept(const char* run_id, uint32_t case_id, uint64_t step, const char* sender) const;
  size_t take_batch(std::vector<ReceivedEnvelope>& out);

  Participant& participant_;
  std::string topic_name_;
  std::optional<uint32_t> case_id_;
  WriterLostCallback on_writer_lost_;
  dds_entity_t guard_ = 0;  // triggered by the liveliness listener to wake a wait
  dds_entity_t reader_ = 0;
  dds_entity_t data_ = 0;   // read condition: any sample present
  dds_entity_t waitset_ = 0;

  std::atomic<int> alive_writers_{0};
  std::atomic<int> incompatible_qos_events_{0};
  mutable std::mutex writers_mutex_;
  std::map<dds_instance_handle_t, std::string> writer_names_;
  std::vector<std::string> lost_;
  bool lost_since_alive_ = false;
};

}  // namespace pdsim::transport
