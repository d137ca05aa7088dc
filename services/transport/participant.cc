#include "transport/participant.h"

#include <algorithm>
#include <cctype>

#include "envelope.h"
#include "transport/dds_config.h"
#include "transport/errors.h"
#include "transport/qos_table.h"

namespace pdsim::transport {
namespace {

void check_run_id(const std::string& run_id) {
  const bool valid = !run_id.empty() && std::all_of(run_id.begin(), run_id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
  });
  if (!valid)
    throw TransportError("run id '" + run_id +
                         "' is not usable as a DDS partition: use letters, digits, '.', '_', '-'");
}

}  // namespace

Participant::Participant(std::string run_id, std::string service, std::optional<RunSecret> secret,
                         dds_domainid_t domain)
    : run_id_(std::move(run_id)), service_(std::move(service)), secret_(secret) {
  check_run_id(run_id_);
  if (service_.empty()) throw TransportError("a participant needs a service name");
  ensure_dds_configured();
  participant_ = dds_check(dds_create_participant(domain, nullptr, nullptr),
                           "creating the DDS participant of " + service_ + " (check CYCLONEDDS_URI)");
  const Qos partition = partition_qos(run_id_);
  try {
    publisher_ = dds_check(dds_create_publisher(participant_, partition.get(), nullptr),
                           "creating the publisher of run " + run_id_);
    subscriber_ = dds_check(dds_create_subscriber(participant_, partition.get(), nullptr),
                            "creating the subscriber of run " + run_id_);
  } catch (...) {
    dds_delete(participant_);
    throw;
  }
}

Participant::~Participant() {
  // Deletes every child: publisher, subscriber, topics, readers, writers, waitsets.
  dds_delete(participant_);
}

dds_entity_t Participant::topic(const std::string& name) {
  std::lock_guard<std::mutex> lock(topics_mutex_);
  auto found = topics_.find(name);
  if (found != topics_.end()) return found->second;
  const dds_entity_t topic = dds_check(
      dds_create_topic(participant_, &pdsim_Envelope_desc, name.c_str(), nullptr, nullptr),
      "creating topic " + name);
  topics_.emplace(name, topic);
  return topic;
}

wire::Header Participant::header(uint32_t case_id, uint64_t step, uint32_t window, double time) const {
  wire::Header header;
  header.set_run_id(run_id_);
  header.set_case_id(case_id);
  header.set_step(step);
  header.set_window(window);
  header.set_time(time);
  header.set_sender(service_);
  return header;
}

}  // namespace pdsim::transport
