// Topic names and which message travels on which topic, with which QoS kind.
#pragma once

#include <string>

#include "transport/qos_table.h"
#include "wire.pb.h"

namespace pdsim::transport {

struct TopicSpec {
  const char* name;
  TopicKind kind;
};

inline constexpr TopicSpec kKinematicsTopic{"pdsim_kinematics", TopicKind::kHandshake};
inline constexpr TopicSpec kWrenchTopic{"pdsim_wrench", TopicKind::kHandshake};
inline constexpr TopicSpec kWindowReportTopic{"pdsim_window_report", TopicKind::kHandshake};
inline constexpr TopicSpec kWindowCommandTopic{"pdsim_window_command", TopicKind::kHandshake};
inline constexpr TopicSpec kCaseAssignmentTopic{"pdsim_case_assignment", TopicKind::kState};
inline constexpr TopicSpec kServiceStatusTopic{"pdsim_service_status", TopicKind::kState};
inline constexpr TopicSpec kTelemetryTopic{"pdsim_telemetry", TopicKind::kTelemetry};

// TopicFor<Msg>::spec: the topic a message type travels on.
template <class Msg>
struct TopicFor;
template <> struct TopicFor<wire::Kinematics> { static constexpr TopicSpec spec = kKinematicsTopic; };
template <> struct TopicFor<wire::Wrench> { static constexpr TopicSpec spec = kWrenchTopic; };
template <> struct TopicFor<wire::WindowReport> { static constexpr TopicSpec spec = kWindowReportTopic; };
template <> struct TopicFor<wire::WindowCommand> { static constexpr TopicSpec spec = kWindowCommandTopic; };
template <> struct TopicFor<wire::CaseAssignment> { static constexpr TopicSpec spec = kCaseAssignmentTopic; };
template <> struct TopicFor<wire::ServiceStatus> { static constexpr TopicSpec spec = kServiceStatusTopic; };
template <> struct TopicFor<wire::Telemetry> { static constexpr TopicSpec spec = kTelemetryTopic; };

// The DDS instance a message updates (with the case id): on keep-last-1 topics one sample is
// kept per instance. A status is per sending service; an assignment per service assigned.
template <class Msg>
std::string instance_of(const Msg& message) {
  return message.header().sender();
}
inline std::string instance_of(const wire::CaseAssignment& message) { return message.service(); }

}  // namespace pdsim::transport
