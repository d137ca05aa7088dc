#include "monitor/run_tap.h"

#include <spdlog/spdlog.h>

#include "envelope.h"
#include "transport/transport.h"

namespace pdsim::monitor {
namespace {

constexpr int32_t kTakeBatch = 64;

dds_entity_t reader_on(dds_entity_t participant, dds_entity_t subscriber, transport::TopicSpec spec) {
  const dds_entity_t topic = transport::dds_check(
      dds_create_topic(participant, &pdsim_Envelope_desc, spec.name, nullptr, nullptr),
      std::string("creating topic ") + spec.name);
  // The table's reader QoS for the kind: a status reader is transient-local, so attaching late
  // still shows every service's current state.
  const transport::Qos qos = transport::reader_qos(spec.kind);
  return transport::dds_check(dds_create_reader(subscriber, topic, qos.get(), nullptr),
                              std::string("creating the monitor's reader on ") + spec.name);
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
    status_ = reader_on(participant_, subscriber, transport::kServiceStatusTopic);
    waitset_ = transport::dds_check(dds_create_waitset(participant_), "creating the monitor's waitset");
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
  if (!out.empty()) return out;
  transport::dds_check(dds_waitset_wait(waitset_, nullptr, 0, DDS_MSECS(timeout.count())),
                       "waiting for telemetry");
  take(status_, false, out);
  take(telemetry_, true, out);
  return out;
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
