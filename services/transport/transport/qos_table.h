// The one QoS table of pdsim: every writer and reader gets its QoS from here, by topic kind,
// so that two services can never disagree on a topic's QoS by accident.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <string>

namespace pdsim::transport {

enum class TopicKind {
  kHandshake,  // Kinematics, Wrench, WindowReport, WindowCommand: reliable, keep-all
  kState,      // ServiceStatus, CaseAssignment: reliable, transient-local, keep-last 1
  kTelemetry,  // Telemetry: best-effort, keep-last
};

std::string to_string(TopicKind kind);

// Every writer asserts liveliness automatically with this lease: a reader learns that a peer
// died (kill -9, hang of the whole process) about one lease after it happened.
inline constexpr std::chrono::milliseconds kLivelinessLease{1000};
// How long a reliable write may block on a full history before it fails.
inline constexpr std::chrono::seconds kMaxBlockingTime{10};
// Telemetry history depth: the monitor only wants the latest few.
inline constexpr int32_t kTelemetryDepth = 16;

// Owns a dds_qos_t.
class Qos {
 public:
  Qos();
  ~Qos();
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&& other) noexcept;
  dds_qos_t* get() const { return qos_; }

 private:
  dds_qos_t* qos_;
};

Qos writer_qos(TopicKind kind);
Qos reader_qos(TopicKind kind);
// Publisher/subscriber QoS: the run's partition, so two runs on one machine never cross.
Qos partition_qos(const std::string& run_id);

// A reader of one case carries this in its user data, so that a writer shared by the run's
// cases can count the readers of one case (EnvelopeWriter::wait_for_readers).
std::string case_user_data(uint32_t case_id);

// Readable name of a DDS QoS policy id, for the incompatible-QoS log.
std::string qos_policy_name(dds_qos_policy_id_t id);

// Cyclone DDS 0.10 reports a reader and a writer of one topic in different partitions as an
// incompatible QoS (policy PARTITION). Partitions are how runs are kept apart, so that is two
// runs sharing a host, not a QoS outside the table: the listeners neither log nor count it.
bool is_another_run(dds_qos_policy_id_t id);

}  // namespace pdsim::transport
