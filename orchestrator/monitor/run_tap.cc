#include "monitor/run_tap.h"

#include <spdlog/spdlog.h>

#include "envelope.h"
#include "transport/transport.h"

namespace pdsim::monitor {
namespace {

constexpr int32_t kTakeBatch = 64;

dds_entity_t reader_on(dds_entity_t participant, dds_entity_t subscriber, transport::TopicSpec spec,
                       dds_listener_t* listener = nullptr) {
  const dds_entity_t topic = transport::dds_check(
      dds_create_topic(participant, &pdsim_Envelope_desc, spec.name, nullptr, nullptr),
      std::string("creating topic ") + spec.name);
  // The table's reader QoS for the kind: a status reader is transient-local, so attaching late
  // still shows every service's current state.
  const transport::Qos qos = transport::reader_qos(spec.kind);
  return transport::dds_check(dds_create_reader(subscriber, topic, qos.get(), listener),
                              std::string("creating the monitor's reader on ") + spec.name);
}

// The run (its publisher's partition) and the service (its user data) of a matched writer.
bool writer_identity(dds_entity_t reader, dds_instance_handle_t writer, std::string* run, std::string* service) {
  dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader, writer);
  if (endpoint == nullptr) return false;
  uint32_t n = 0;
  char** partitions = nullptr;
  if (dds_qget_partition(endpoint->qos, &n, &partitions) && n > 0) *run = partitions[0];
  for (uint32_t i = 0; i < n; ++i) dds_free(partitions[i]);
  dds_free(partitions);
  void* data = nullptr;
  size_t size = 0;
  if (dds_qget_userdata(endpoint->qos, &data, &size) && size > 0) service->assign(static_cast<const char*>(data), size);
  dds_free(data);
  dds_builtintopic_free_endpoint(endpoint);
  return !run->empty();
}

}  // namespace

RunTap::RunTap(const std::string& partition) {
  participant_ = transport::dds_check(dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr),
                                      "creating the monitor's DDS participant (check CYCLONEDDS_URI)");
  try {
    const transport::Qos qos = transport::partition_qos(partition);
    const dds_entity_t subscriber = transport::dds_check(
        dds_create_subscriber(participant_, qos.get(), nullptr), "creating the monitor's subscriber");
    telemetry_ = reader_on(participant_, subscriber, transport::kTelemetryTopic);
    woken_ = transport::dds_check(dds_create_guardcondition(participant_), "creating the monitor's guard condition");
    dds_listener_t* listener = dds_create_listener(this);
    dds_lset_liveliness_changed(listener, &RunTap::on_liveliness_changed);
    status_ = reader_on(participant_, subscriber, transport::kServiceStatusTopic, listener);
    dds_delete_listener(listener);
    waitset_ = transport::dds_check(dds_create_waitset(participant_), "creating the monitor's waitset");
    transport::dds_check(dds_waitset_attach(waitset_, woken_, woken_), "attaching the guard condition");
    for (const dds_entity_t reader : {telemetry_, status_}) {
      const dds_entity_t any = transport::dds_check(dds_create_readcondition(reader, DDS_ANY_STATE),
                                                    "creating a read condition");
      transport::dds_check(dds_waitset_attach(waitset_, any, any), "attaching a read condition");
    }
  } catch (...) {
    dds_delete(participant_);
    throw;
  }
}

RunTap::~RunTap() { dds_delete(participant_); }  // and every child

std::vector<Tapped> RunTap::poll(std::chrono::milliseconds timeout) {
  std::vector<Tapped> out;
  take(status_, false, out);
  take(telemetry_, true, out);
  take_liveliness(out);
  if (!out.empty()) return out;
  transport::dds_check(dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(timeout.count())),
                       "waiting for telemetry");
  dds_set_guardcondition(woken_, false);
  take(status_, false, out);
  take(telemetry_, true, out);
  take_liveliness(out);
  return out;
}

// A listener on a DDS thread: keep it short; poll() hands the events out in order.
void RunTap::on_liveliness_changed(dds_entity_t reader, const dds_liveliness_changed_status_t status, void* self) {
  auto* me = static_cast<RunTap*>(self);
  const bool alive = status.alive_count_change > 0;
  Tapped t;
  std::string service;
  {
    std::lock_guard<std::mutex> lock(me->liveliness_mutex_);
    const auto known = me->writers_.find(status.last_publication_handle);
    if (known != me->writers_.end()) {
      t.run_id = known->second.first;
      service = known->second.second;
    } else if (writer_identity(reader, status.last_publication_handle, &t.run_id, &service)) {
      me->writers_[status.last_publication_handle] = {t.run_id, service};
    } else {
      return;  // gone before it was ever seen: nothing to say about it
    }
    t.liveliness = WriterLiveliness{status.last_publication_handle, service, alive};
    me->liveliness_.push_back(std::move(t));
  }
  dds_set_guardcondition(me->woken_, true);
}

void RunTap::take_liveliness(std::vector<Tapped>& out) {
  std::lock_guard<std::mutex> lock(liveliness_mutex_);
  for (Tapped& t : liveliness_) out.push_back(std::move(t));
  liveliness_.clear();
}

void RunTap::take(dds_entity_t reader, bool telemetry, std::vector<Tapped>& out) {
  for (;;) {
    void* samples[kTakeBatch] = {nullptr};  // null: Cyclone lends its own buffers
    dds_sample_info_t infos[kTakeBatch];
    const int32_t count = transport::dds_check(dds_take(reader, samples, infos, kTakeBatch, kTakeBatch),
                                               "taking monitor samples");
    for (int32_t i = 0; i < count; ++i) {
      if (!infos[i].valid_data) continue;  // an instance state change (a writer gone), no sample
      const auto* envelope = static_cast<const pdsim_Envelope*>(samples[i]);
      const std::string payload(reinterpret_cast<const char*>(envelope->payload._buffer),
                                envelope->payload._length);
      Tapped t;
      t.run_id = envelope->run_id;
      bool parsed = false;
      if (telemetry) parsed = t.telemetry.emplace().ParseFromString(payload);
      else parsed = t.status.emplace().ParseFromString(payload);
      if (parsed) out.push_back(std::move(t));
      else spdlog::warn("monitor: dropped a sample of run {} from {}: payload not parsable", t.run_id, envelope->sender);
    }
    if (count > 0) dds_return_loan(reader, samples, count);
    if (count < kTakeBatch) return;
  }
}

}  // namespace pdsim::monitor
