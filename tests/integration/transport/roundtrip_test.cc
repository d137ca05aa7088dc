// Every wire message goes through DDS and comes back equal: between two participants of one
// process, and between two processes (the echo peer).
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include "test_messages.h"
#include "test_support.h"
#include "transport/transport.h"

namespace pdsim::transport::testing {
namespace {

using google::protobuf::util::MessageDifferencer;

template <class Msg>
bool any(const Msg&) {
  return true;
}

template <class Msg>
void expect_round_trip(Participant& from, Participant& to, const Msg& sent) {
  Reader<Msg> reader(to);
  Writer<Msg> writer(from);
  ASSERT_TRUE(writer.wait_for_readers(1, kDeliveryTimeout)) << writer.topic_name();
  writer.write(sent);
  const std::optional<Msg> received = reader.wait_for(any<Msg>, kDeliveryTimeout);
  ASSERT_TRUE(received) << "nothing on " << reader.topic_name();
  EXPECT_TRUE(MessageDifferencer::Equals(*received, sent)) << received->DebugString();
}

TEST(TransportRoundTrip, EveryMessageBetweenTwoParticipantsOfOneProcess) {
  const std::string run = unique_run_id("rt");
  Participant alice(run, "alice");
  Participant bob(run, "bob");
  expect_round_trip(alice, bob, sample_kinematics(run, 3, 42));
  expect_round_trip(bob, alice, sample_wrench(run, 3, 42));
  expect_round_trip(bob, alice, sample_window_report(run, 3));
  expect_round_trip(alice, bob, sample_window_command(run, 3));
  expect_round_trip(alice, bob, sample_case_assignment(run, 3));
  expect_round_trip(bob, alice, sample_service_status(run, 3));
  expect_round_trip(bob, alice, sample_telemetry(run, 3));
}

// Writes `sent` in the test's run; expects it back from the echo peer in run-echo.
template <class Msg>
struct EchoCheck {
  EchoCheck(Participant& out, Participant& back) : writer(out), reader(back) {}
  void send_and_check(Msg sent, const std::string& echo_run) {
    ASSERT_TRUE(writer.wait_for_readers(1, kDeliveryTimeout)) << writer.topic_name();
    writer.write(sent);
    const auto from_tester = [](const Msg& m) { return m.header().sender() == "tester"; };
    const std::optional<Msg> echoed = reader.wait_for(from_tester, kDeliveryTimeout);
    ASSERT_TRUE(echoed) << "no echo on " << reader.topic_name();
    sent.mutable_header()->set_run_id(echo_run);
    EXPECT_TRUE(MessageDifferencer::Equals(*echoed, sent)) << echoed->DebugString();
  }
  Writer<Msg> writer;
  Reader<Msg> reader;
};

TEST(TransportRoundTrip, EveryMessageBetweenTwoProcesses) {
  const std::string run = unique_run_id("rt2");
  const std::string echo_run = run + "-echo";
  Participant out(run, "tester");
  Participant back(echo_run, "tester");
  EchoCheck<wire::Kinematics> kinematics(out, back);
  EchoCheck<wire::Wrench> wrench(out, back);
  EchoCheck<wire::WindowReport> report(out, back);
  EchoCheck<wire::WindowCommand> command(out, back);
  EchoCheck<wire::CaseAssignment> assignment(out, back);
  EchoCheck<wire::ServiceStatus> status(out, back);
  EchoCheck<wire::Telemetry> telemetry(out, back);
  PeerProcess peer({"echo", run, "30"});

  const auto ready = [](const wire::ServiceStatus& s) {
    return s.header().sender() == "echo-peer" && s.state() == wire::ServiceStatus::READY;
  };
  status.reader.expect(ready, kDeliveryTimeout, wait_context("echo-peer", "READY status"));

  kinematics.send_and_check(sample_kinematics(run, 1, 7), echo_run);
  wrench.send_and_check(sample_wrench(run, 1, 7), echo_run);
  report.send_and_check(sample_window_report(run, 1), echo_run);
  command.send_and_check(sample_window_command(run, 1), echo_run);
  assignment.send_and_check(sample_case_assignment(run, 1), echo_run);
  status.send_and_check(sample_service_status(run, 1), echo_run);
  telemetry.send_and_check(sample_telemetry(run, 1), echo_run);
}

}  // namespace
}  // namespace pdsim::transport::testing
