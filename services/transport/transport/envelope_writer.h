// The untyped half of Writer<Msg>: one DDS writer of envelopes on one topic of a run.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

#include "transport/participant.h"
#include "transport/topics.h"

namespace pdsim::transport {

class EnvelopeWriter {
 public:
  // qos_kind: the topic's own kind; another kind only to test a mismatch.
  EnvelopeWriter(Participant& participant, TopicSpec topic, TopicKind qos_kind);
  ~EnvelopeWriter();
  EnvelopeWriter(const EnvelopeWriter&) = delete;
  EnvelopeWriter& operator=(const EnvelopeWriter&) = delete;

  void write(uint32_t case_id, uint64_t step, const std::string& instance,
             const std::string& payload);

  int matched_readers() const;
  // Matched readers that take only case `case_id` (ReaderOptions::case_id).
  int matched_readers_of_case(uint32_t case_id) const;
  // Polls until at least `count` readers matched (of case `of_case` only, if given: a writer
  // the run's cases share); false at the timeout. Handshake writers call it before their first
  // write: a volatile sample written before discovery reaches no one.
  bool wait_for_readers(int count, std::chrono::nanoseconds timeout,
                        std::optional<uint32_t> of_case = std::nullopt) const;

  const std::string& topic_name() const { return topic_name_; }
  const Participant& participant() const { return participant_; }

 private:
  static void on_offered_incompatible_qos(dds_entity_t writer,
                                          const dds_offered_incompatible_qos_status_t status,
                                          void* self);
  Participant& participant_;
  std::string topic_name_;
  dds_entity_t writer_ = 0;
};

}  // namespace pdsim::transport
