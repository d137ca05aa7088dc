// The QoS table at work: a mismatched reader is reported (by topic), another run's is not, a late
// joiner sees the current status, and the handshake topics keep every step.
#include <gtest/gtest.h>

#include <map>
#include <thread>
#include <vector>

#include "test_messages.h"
#include "test_support.h"
#include "transport/transport.h"

namespace pdsim::transport::testing {
namespace {

TEST(TransportQos, IncompatibleReaderIsReportedWithItsTopic) {
  const std::string run = unique_run_id("qos");
  LogCapture log;
  Participant monitor(run, "monitor");
  Participant dem(run, "dem-0");
  Writer<wire::Telemetry> writer(dem);  // best effort, from the table
  ReaderOptions wrong;
  wrong.qos_kind = TopicKind::kHandshake;  // requests reliable: a best-effort writer cannot serve it
  Reader<wire::Telemetry> reader(monitor, wrong);

  const auto deadline = std::chrono::steady_clock::now() + kDeliveryTimeout;
  while (reader.incompatible_qos_events() == 0 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  EXPECT_GE(reader.incompatible_qos_events(), 1);
  const std::string text = log.text();
  EXPECT_NE(text.find("reader of topic pdsim_telemetry"), std::string::npos) << text;
  EXPECT_NE(text.find("reliability"), std::string::npos) << text;
  EXPECT_NE(text.find("writer of topic pdsim_telemetry"), std::string::npos) << text;
  EXPECT_EQ(writer.matched_readers(), 0);
}

// Cyclone DDS reports a writer of another run (another partition) as an incompatible QoS; two
// runs on one host are the normal case (concurrent tests, sweeps), not an error to log.
TEST(TransportQos, AnotherRunsWriterIsNeitherLoggedNorCounted) {
  LogCapture log;
  Participant dem(unique_run_id("run-a"), "dem-0");
  Participant monitor(unique_run_id("run-b"), "monitor");
  Writer<wire::Telemetry> writer(dem);
  Reader<wire::Telemetry> reader(monitor);
  // A real mismatch (the test above) is reported within milliseconds; wait well past that.
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(reader.incompatible_qos_events(), 0);
  EXPECT_EQ(writer.matched_readers(), 0);  // the partitions still keep the runs apart
  EXPECT_EQ(log.text().find("QoS"), std::string::npos) << log.text();
}

TEST(TransportQos, LateJoinerSeesTheCurrentStatusOfEveryService) {
  const std::string run = unique_run_id("late");
  Participant dem(run, "dem-0");
  Participant adapter(run, "adapter-0");
  Writer<wire::ServiceStatus> dem_status(dem);
  Writer<wire::ServiceStatus> adapter_status(adapter);
  for (auto state : {wire::ServiceStatus::STARTING, wire::ServiceStatus::READY}) {
    wire::ServiceStatus status;
    status.set_state(state);
    *status.mutable_header() = dem.header(0, 0);
    dem_status.write(status);
    *status.mutable_header() = adapter.header(0, 0);
    adapter_status.write(status);
  }

  Participant orchestrator(run, "orchestrator");  // joins after everything was written
  Reader<wire::ServiceStatus> reader(orchestrator);
  std::map<std::string, std::vector<int>> seen;
  const auto deadline = std::chrono::steady_clock::now() + kDeliveryTimeout;
  while (seen.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    reader.wait_until(deadline);
    for (const wire::ServiceStatus& s : reader.take()) seen[s.header().sender()].push_back(s.state());
  }
  // Keep-last 1 per (case, service): only the current state of each service, none lost.
  EXPECT_EQ(seen["dem-0"], std::vector<int>{wire::ServiceStatus::READY});
  EXPECT_EQ(seen["adapter-0"], std::vector<int>{wire::ServiceStatus::READY});
}

TEST(TransportQos, HandshakeKeepsEveryStepInOrder) {
  const std::string run = unique_run_id("keep");
  Participant dem(run, "dem-0");
  Participant adapter(run, "adapter-0");
  Reader<wire::Kinematics> reader(dem);
  Writer<wire::Kinematics> writer(adapter);
  ASSERT_TRUE(writer.wait_for_readers(1, kDeliveryTimeout));
  constexpr uint64_t kSteps = 500;  // written in a burst, far past any keep-last depth
  for (uint64_t step = 1; step <= kSteps; ++step) {
    wire::Kinematics k = sample_kinematics(run, 0, step);
    *k.mutable_header() = adapter.header(0, step);
    writer.write(k);
  }
  for (uint64_t step = 1; step <= kSteps; ++step) {
    const wire::Kinematics k = reader.expect_step("adapter-0", 0, step, kDeliveryTimeout);
    ASSERT_EQ(k.header().step(), step);
  }
}

}  // namespace
}  // namespace pdsim::transport::testing
