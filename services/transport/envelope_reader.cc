#include "transport/envelope_reader.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <cstring>

#include "envelope.h"
#include "transport/envelope_mac.h"
#include "transport/errors.h"
#include "transport/peer_check.h"

namespace pdsim::transport {
namespace {

constexpr int32_t kTakeBatch = 32;
// A forger chooses its sender names: at most this many are named in warnings, per reader.
constexpr size_t kWarnedSendersMax = 8;

// A name from the wire as a log line may show it: no control characters, at most 64 of them.
std::string printable(const char* text) {
  std::string out;
  for (const char* c = text; *c != '\0' && out.size() < 64; ++c)
    out += static_cast<unsigned char>(*c) < 0x20 || *c == 0x7f ? '?' : *c;
  return out;
}

std::string handle_text(dds_instance_handle_t handle) {
  char text[32];
  std::snprintf(text, sizeof text, "writer %016llx", static_cast<unsigned long long>(handle));
  return text;
}

// The service name a writer put in its user data (EnvelopeWriter does), or its handle.
std::string writer_service(dds_entity_t reader, dds_instance_handle_t writer) {
  std::string name;
  if (dds_builtintopic_endpoint_t* endpoint = dds_get_matched_publication_data(reader, writer)) {
    void* data = nullptr;
    size_t size = 0;
    if (dds_qget_userdata(endpoint->qos, &data, &size) && size > 0)
      name.assign(static_cast<const char*>(data), size);
    dds_free(data);
    dds_builtintopic_free_endpoint(endpoint);
  }
  return name.empty() ? handle_text(writer) : name;
}

}  // namespace

EnvelopeReader::EnvelopeReader(Participant& participant, TopicSpec topic,
                               const ReaderOptions& options)
    : participant_(participant),
      topic_name_(topic.name),
      case_id_(options.case_id),
      on_writer_lost_(options.on_writer_lost) {
  // Everything the listeners touch exists before the reader does: they may fire at creation.
  guard_ = dds_check(dds_create_guardcondition(participant.handle()),
                     "creating the guard condition of topic " + topic_name_);
  const Qos qos = reader_qos(options.qos_kind.value_or(topic.kind));
  if (case_id_) {
    const std::string tag = case_user_data(*case_id_);
    dds_qset_userdata(qos.get(), tag.data(), tag.size());
  }
  dds_listener_t* listener = dds_create_listener(this);
  dds_lset_liveliness_changed(listener, &EnvelopeReader::on_liveliness_changed);
  dds_lset_requested_incompatible_qos(listener, &EnvelopeReader::on_requested_incompatible_qos);
  reader_ = dds_create_reader(participant.subscriber(), participant.topic(topic_name_), qos.get(),
                              listener);
  dds_delete_listener(listener);
  dds_check(reader_, "creating a reader on topic " + topic_name_);
  data_ = dds_check(dds_create_readcondition(reader_, DDS_ANY_STATE),
                    "creating the read condition of topic " + topic_name_);
  waitset_ = dds_check(dds_create_waitset(participant.handle()),
                       "creating the waitset of topic " + topic_name_);
  dds_check(dds_waitset_attach(waitset_, data_, data_), "attaching the read condition");
  dds_check(dds_waitset_attach(waitset_, guard_, guard_), "attaching the guard condition");
}

EnvelopeReader::~EnvelopeReader() {
  // Deleting the reader waits for running listener callbacks, so `this` outlives them.
  dds_delete(waitset_);
  dds_delete(reader_);
  dds_delete(guard_);
}

std::vector<ReceivedEnvelope> EnvelopeReader::take() {
  std::vector<ReceivedEnvelope> received;
  while (take_batch(received) == static_cast<size_t>(kTakeBatch)) {
  }
  return received;
}

size_t EnvelopeReader::take_batch(std::vector<ReceivedEnvelope>& out) {
  void* samples[kTakeBatch] = {nullptr};  // null: Cyclone lends its own buffers
  dds_sample_info_t infos[kTakeBatch];
  const int32_t count = dds_check(dds_take(reader_, samples, infos, kTakeBatch, kTakeBatch),
                                  "taking samples of topic " + topic_name_);
  for (int32_t i = 0; i < count; ++i) {
    if (!infos[i].valid_data) continue;  // an instance state change, no sample
    const auto* envelope = static_cast<const pdsim_Envelope*>(samples[i]);
    if (!accept(envelope->run_id, envelope->case_id, envelope->step, envelope->sender)) continue;
    if (!authentic(*envelope)) continue;
    ReceivedEnvelope& sample = out.emplace_back();
    sample.case_id = envelope->case_id;
    sample.step = envelope->step;
    sample.sender = envelope->sender;
    sample.payload.assign(reinterpret_cast<const char*>(envelope->payload._buffer),
                          envelope->payload._length);
  }
  if (count > 0) dds_return_loan(reader_, samples, count);
  return static_cast<size_t>(count);
}

bool EnvelopeReader::accept(const char* run_id, uint32_t case_id, uint64_t step,
                            const char* sender) const {
  // The partition already separates runs; the run id check guards against a misconfigured
  // partition (a wildcard, a shared name) mixing two runs silently.
  if (std::strcmp(run_id, participant_.run_id().c_str()) != 0) {
    spdlog::debug("{}: dropped step {} from {}: run {} is not this reader's run {}", topic_name_,
                  step, sender, run_id, participant_.run_id());
    return false;
  }
  if (case_id_ && *case_id_ != case_id) {
    spdlog::debug("{}: dropped step {} from {}: case {} is not this reader's case {}", topic_name_,
                  step, sender, case_id, *case_id_);
    return false;
  }
  return true;
}

bool EnvelopeReader::authentic(const pdsim_Envelope& envelope) {
  const RunSecret* secret = participant_.secret();
  if (secret == nullptr) return true;
  const EnvelopeFields fields{envelope.run_id, envelope.case_id, envelope.instance, envelope.sender, envelope.step,
                              topic_name_,
                              std::string_view(reinterpret_cast<const char*>(envelope.payload._buffer),
                                               envelope.payload._length)};
  const MacVerdict verdict = check_envelope_mac(*secret, fields, envelope.mac._buffer, envelope.mac._length);
  if (verdict == MacVerdict::kValid) return true;
  rejected_samples_.fetch_add(1);
  const std::string sender = printable(envelope.sender);
  // The first refusal of each sender and verdict is a warning.
  const bool first = warned_senders_.size() < kWarnedSendersMax &&
                     warned_senders_.insert(sender + " " + verdict_name(verdict)).second;
  spdlog::log(first ? spdlog::level::warn : spdlog::level::debug,
              "{} (run {}, service {}): dropped step {} from \"{}\": its MAC is {}, so no process of this run "
              "sent it{}",
              topic_name_, participant_.run_id(), participant_.service(), envelope.step, sender,
              verdict_name(verdict), first ? " (further such drops are counted, logged at debug)" : "");
  return false;
}

void EnvelopeReader::wait_until(std::chrono::steady_clock::time_point deadline) {
  const auto left = deadline - std::chrono::steady_clock::now();
  if (left <= left.zero()) return;
  const dds_duration_t timeout =
      std::chrono::duration_cast<std::chrono::nanoseconds>(left).count();
  dds_check(dds_waitset_wait(waitset_, nullptr, 0, timeout), "waiting on topic " + topic_name_);
  dds_set_guardcondition(guard_, false);
}

std::vector<std::string> EnvelopeReader::lost_writers() const {
  std::lock_guard<std::mutex> lock(writers_mutex_);
  return lost_;
}

bool EnvelopeReader::peer_gone() const {
  std::string last_lost;
  {
    std::lock_guard<std::mutex> lock(writers_mutex_);
    if (!lost_since_alive_ || alive_writers_.load() != 0) return false;
    last_lost = lost_.empty() ? "" : lost_.back();
  }
  return !peer_still_running(last_lost);  // a lapsed lease of a live process is not a loss
}

void EnvelopeReader::on_liveliness_changed(dds_entity_t reader,
                                           const dds_liveliness_changed_status_t status,
                                           void* self) {
  auto* me = static_cast<EnvelopeReader*>(self);
  me->alive_writers_.store(static_cast<int>(status.alive_count));
  if (status.alive_count_change > 0) me->writer_became_alive(reader, status.last_publication_handle);
  if (status.not_alive_count_change > 0) me->writer_lost(status.last_publication_handle);
}

void EnvelopeReader::writer_became_alive(dds_entity_t reader, dds_instance_handle_t writer) {
  const std::string name = writer_service(reader, writer);
  std::lock_guard<std::mutex> lock(writers_mutex_);
  writer_names_[writer] = name;
  lost_since_alive_ = false;
  spdlog::debug("{} (run {}): writer {} alive", topic_name_, participant_.run_id(), name);
}

void EnvelopeReader::writer_lost(dds_instance_handle_t writer) {
  std::string name;
  {
    std::lock_guard<std::mutex> lock(writers_mutex_);
    auto known = writer_names_.find(writer);
    name = known != writer_names_.end() ? known->second : handle_text(writer);
    lost_.push_back(name);
    lost_since_alive_ = true;
  }
  spdlog::warn("{} (run {}): writer {} lost liveliness (lease {} ms)", topic_name_,
               participant_.run_id(), name, kLivelinessLease.count());
  if (on_writer_lost_) on_writer_lost_(name);
  dds_set_guardcondition(guard_, true);
}

void EnvelopeReader::on_requested_incompatible_qos(
    dds_entity_t, const dds_requested_incompatible_qos_status_t status, void* self) {
  const auto policy = static_cast<dds_qos_policy_id_t>(status.last_policy_id);
  if (is_another_run(policy)) return;
  auto* me = static_cast<EnvelopeReader*>(self);
  me->incompatible_qos_events_.fetch_add(1);
  spdlog::error(
      "reader of topic {} (run {}, service {}): a writer offers a QoS incompatible with the one "
      "requested ({}); no data flows from it - every QoS must come from the QoS table",
      me->topic_name_, me->participant_.run_id(), me->participant_.service(), qos_policy_name(policy));
}

}  // namespace pdsim::transport
