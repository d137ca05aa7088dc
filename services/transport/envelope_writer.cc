#include "transport/envelope_writer.h"

#include <spdlog/spdlog.h>

#include <thread>
#include <vector>

#include "envelope.h"
#include "transport/envelope_mac.h"
#include "transport/errors.h"
#include "transport/qos_table.h"
#include "transport/wait_budget.h"

namespace pdsim::transport {
namespace {

constexpr std::chrono::milliseconds kMatchPollInterval{5};

// The writer's user data carries the service name, so that a reader can name a writer whose
// liveliness changed before it ever sent a sample.
void set_service_user_data(dds_qos_t* qos, const std::string& service) {
  dds_qset_userdata(qos, service.data(), service.size());
}

}  // namespace

EnvelopeWriter::EnvelopeWriter(Participant& participant, TopicSpec topic, TopicKind qos_kind)
    : participant_(participant), topic_name_(topic.name) {
  Qos qos = writer_qos(qos_kind);
  set_service_user_data(qos.get(), participant.service());
  dds_listener_t* listener = dds_create_listener(this);
  dds_lset_offered_incompatible_qos(listener, &EnvelopeWriter::on_offered_incompatible_qos);
  const dds_entity_t topic_entity = participant.topic(topic_name_);
  writer_ = dds_create_writer(participant.publisher(), topic_entity, qos.get(), listener);
  dds_delete_listener(listener);
  dds_check(writer_, "creating a writer on topic " + topic_name_);
}

EnvelopeWriter::~EnvelopeWriter() { dds_delete(writer_); }

void EnvelopeWriter::write(uint32_t case_id, uint64_t step, const std::string& instance,
                           const std::string& payload) {
  // Cyclone only reads the sample during dds_write: point into the caller's strings.
  pdsim_Envelope envelope{};
  envelope.run_id = const_cast<char*>(participant_.run_id().c_str());
  envelope.case_id = case_id;
  envelope.instance = const_cast<char*>(instance.c_str());
  envelope.sender = const_cast<char*>(participant_.service().c_str());
  envelope.step = step;
  envelope.payload._buffer = reinterpret_cast<uint8_t*>(const_cast<char*>(payload.data()));
  envelope.payload._length = static_cast<uint32_t>(payload.size());
  envelope.payload._maximum = envelope.payload._length;
  envelope.payload._release = false;
  EnvelopeMac mac{};
  if (const RunSecret* secret = participant_.secret()) {
    mac = envelope_mac(*secret, EnvelopeFields{participant_.run_id(), case_id, instance, participant_.service(), step,
                                               topic_name_, payload});
    envelope.mac._buffer = mac.data();
    envelope.mac._length = envelope.mac._maximum = static_cast<uint32_t>(mac.size());
    envelope.mac._release = false;
  }
  dds_check(dds_write(writer_, &envelope),
            "writing step " + std::to_string(step) + " of case " + std::to_string(case_id) +
                " on topic " + topic_name_);
}

int EnvelopeWriter::matched_readers() const {
  dds_publication_matched_status_t status{};
  dds_check(dds_get_publication_matched_status(writer_, &status),
            "reading the matched readers of topic " + topic_name_);
  return static_cast<int>(status.current_count);
}

int EnvelopeWriter::matched_readers_of_case(uint32_t case_id) const {
  std::vector<dds_instance_handle_t> readers(16);
  for (;;) {  // the matched set may grow between the calls: until it fits
    const dds_return_t n = dds_check(dds_get_matched_subscriptions(writer_, readers.data(), readers.size()),
                                     "listing the matched readers of topic " + topic_name_);
    if (static_cast<size_t>(n) <= readers.size()) {
      readers.resize(static_cast<size_t>(n));
      break;
    }
    readers.resize(static_cast<size_t>(n));
  }
  const std::string tag = case_user_data(case_id);
  int count = 0;
  for (dds_instance_handle_t reader : readers) {
    dds_builtintopic_endpoint_t* endpoint = dds_get_matched_subscription_data(writer_, reader);
    if (!endpoint) continue;  // unmatched since the listing
    void* data = nullptr;
    size_t size = 0;
    if (dds_qget_userdata(endpoint->qos, &data, &size) && size > 0 &&
        std::string(static_cast<const char*>(data), size) == tag)
      ++count;
    dds_free(data);
    dds_builtintopic_free_endpoint(endpoint);
  }
  return count;
}

bool EnvelopeWriter::wait_for_readers(int count, std::chrono::nanoseconds timeout,
                                      std::optional<uint32_t> of_case) const {
  WaitBudget budget(timeout);
  while ((of_case ? matched_readers_of_case(*of_case) : matched_readers()) < count) {
    budget.count(kMatchPollInterval);
    if (budget.spent()) return false;
    std::this_thread::sleep_for(kMatchPollInterval);
  }
  return true;
}

void EnvelopeWriter::on_offered_incompatible_qos(dds_entity_t,
                                                 const dds_offered_incompatible_qos_status_t status,
                                                 void* self) {
  const auto policy = static_cast<dds_qos_policy_id_t>(status.last_policy_id);
  if (is_another_run(policy)) return;
  const auto* writer = static_cast<const EnvelopeWriter*>(self);
  spdlog::error(
      "writer of topic {} (run {}, service {}): a reader requests a QoS this writer does not "
      "offer ({}); no data flows to it - every QoS must come from the QoS table",
      writer->topic_name_, writer->participant_.run_id(), writer->participant_.service(),
      qos_policy_name(policy));
}

}  // namespace pdsim::transport
