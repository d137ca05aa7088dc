// Two runs on one machine never see each other's messages (their partitions differ), a reader
// for one case drops the others' (saying so at debug level), and a writer can count one case's
// readers.
#include <gtest/gtest.h>

#include <memory>
#include <thread>

#include "test_messages.h"
#include "test_support.h"
#include "transport/transport.h"

namespace pdsim::transport::testing {
namespace {

// Long enough for a wrongly delivered sample to arrive on loopback (it takes ~100 us).
constexpr auto kSilence = 500ms;

TEST(TransportIsolation, TwoRunsDoNotSeeEachOther) {
  const std::string run_a = unique_run_id("iso-a");
  const std::string run_b = unique_run_id("iso-b");
  Participant writer_side(run_a, "dem-a");
  Participant same_run(run_a, "adapter-a");
  Participant other_run(run_b, "adapter-b");
  Reader<wire::Wrench> in_run_a(same_run);
  Reader<wire::Wrench> in_run_b(other_run);
  Writer<wire::Wrench> writer(writer_side);

  ASSERT_TRUE(writer.wait_for_readers(1, kDeliveryTimeout));
  writer.write(sample_wrench(run_a, 0, 1));
  EXPECT_TRUE(in_run_a.wait_for([](const wire::Wrench&) { return true; }, kDeliveryTimeout));
  // Exactly one reader matched: the other run's reader is in another partition.
  EXPECT_EQ(writer.matched_readers(), 1);
  EXPECT_FALSE(in_run_b.wait_for([](const wire::Wrench&) { return true; }, kSilence));
}

TEST(TransportIsolation, ReaderForOneCaseDropsTheOthers) {
  const std::string run = unique_run_id("case");
  LogCapture log;
  Participant dem(run, "dem-0");
  Participant adapter(run, "adapter-0");
  ReaderOptions case_two;
  case_two.case_id = 2;
  Reader<wire::Kinematics> reader(dem, case_two);
  Writer<wire::Kinematics> writer(adapter);
  ASSERT_TRUE(writer.wait_for_readers(1, kDeliveryTimeout));

  writer.write(sample_kinematics(run, 1, 10));
  writer.write(sample_kinematics(run, 2, 10));
  writer.write(sample_kinematics(run, 3, 10));
  const std::optional<wire::Kinematics> got =
      reader.wait_for([](const wire::Kinematics&) { return true; }, kDeliveryTimeout);
  ASSERT_TRUE(got);
  EXPECT_EQ(got->header().case_id(), 2u);
  EXPECT_FALSE(reader.wait_for([](const wire::Kinematics&) { return true; }, kSilence));
  EXPECT_NE(log.text().find("case 1 is not this reader's case 2"), std::string::npos) << log.text();
  EXPECT_NE(log.text().find("case 3 is not this reader's case 2"), std::string::npos) << log.text();
}

// A writer the run's cases share (the orchestrator's commands) waits for one case's readers: the
// other cases' readers, which come and go while it waits, do not count.
TEST(TransportIsolation, WriterCountsTheReadersOfOneCase) {
  const std::string run = unique_run_id("count");
  Participant orchestrator(run, "orchestrator");
  Participant services(run, "dem-0");
  Writer<wire::Kinematics> writer(orchestrator);
  ReaderOptions case_one, case_two;
  case_one.case_id = 1;
  case_two.case_id = 2;
  Reader<wire::Kinematics> first(services, case_one), second(services, case_one);
  auto other = std::make_unique<Reader<wire::Kinematics>>(services, case_two);
  Reader<wire::Kinematics> every_case(services);
  ASSERT_TRUE(writer.wait_for_readers(4, kDeliveryTimeout));
  EXPECT_TRUE(writer.wait_for_readers(2, kDeliveryTimeout, 1u));
  EXPECT_EQ(writer.matched_readers_of_case(1), 2);
  EXPECT_EQ(writer.matched_readers_of_case(2), 1);
  EXPECT_FALSE(writer.wait_for_readers(2, kSilence, 2u));  // 3 readers matched, 1 of case 2
  other.reset();  // a case ends: its reader goes, case 1's count stays
  const auto deadline = std::chrono::steady_clock::now() + kDeliveryTimeout;
  while (writer.matched_readers() > 3 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(10ms);
  EXPECT_EQ(writer.matched_readers(), 3);
  EXPECT_EQ(writer.matched_readers_of_case(1), 2);
  EXPECT_EQ(writer.matched_readers_of_case(2), 0);
}

TEST(TransportIsolation, WriterRefusesAMessageOfAnotherRun) {
  const std::string run = unique_run_id("own");
  Participant participant(run, "dem-0");
  Writer<wire::Wrench> writer(participant);
  EXPECT_THROW(writer.write(sample_wrench(run + "-other", 0, 1)), TransportError);
}

TEST(TransportIsolation, RunIdThatIsAPartitionWildcardIsRefused) {
  EXPECT_THROW(Participant("run*", "dem-0"), TransportError);
  EXPECT_THROW(Participant("", "dem-0"), TransportError);
}

}  // namespace
}  // namespace pdsim::transport::testing
