// Participants that hold the run's secret sign every envelope and take only envelopes signed
// with it: a writer in the run's partition without the secret, or with another key, is dropped,
// counted and named once in a warning. A participant without a secret takes everything, as a
// transport without secrets does (the monitor reads that way).
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <thread>

#include "test_messages.h"
#include "test_support.h"
#include "transport/transport.h"

namespace pdsim::transport::testing {
namespace {

// Long enough for a wrongly delivered sample to arrive on loopback (it takes ~100 us).
constexpr auto kSilence = 500ms;

RunSecret key(uint8_t seed) {
  RunSecret k;
  k.fill(seed);
  return k;
}

std::vector<uint64_t> steps(Reader<wire::Kinematics>& reader, size_t count) {
  std::vector<uint64_t> out;
  const auto deadline = std::chrono::steady_clock::now() + kDeliveryTimeout;
  while (out.size() < count && std::chrono::steady_clock::now() < deadline) {
    if (auto m = reader.wait_for([](const wire::Kinematics&) { return true; }, kSilence))
      out.push_back(m->header().step());
  }
  return out;
}

TEST(TransportAuthenticity, TheRunsSignedSamplesPass) {
  const std::string run = unique_run_id("auth-ok");
  Participant dem(run, "dem-0", key(1));
  Participant adapter(run, "adapter-sdof", key(1));
  Reader<wire::Kinematics> reader(dem);
  Writer<wire::Kinematics> writer(adapter);
  ASSERT_TRUE(writer.wait_for_readers(1, kDeliveryTimeout));
  for (uint64_t step = 1; step <= 3; ++step) writer.write(sample_kinematics(run, 0, step));
  EXPECT_EQ(steps(reader, 3), (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(reader.rejected_samples(), 0);
}

TEST(TransportAuthenticity, UnsignedAndOtherwiseSignedSamplesAreDroppedCountedAndNamedOnce) {
  const std::string run = unique_run_id("auth-forged");
  LogCapture log;
  Participant dem(run, "dem-0", key(1));
  Participant adapter(run, "adapter-sdof", key(1));
  Participant unsigned_forger(run, "adapter-sdof");       // no secret: no MAC
  Participant keyed_forger(run, "adapter-sdof", key(2));  // a key of its own: a wrong MAC
  Reader<wire::Kinematics> reader(dem);
  Writer<wire::Kinematics> real(adapter), forged(unsigned_forger), keyed(keyed_forger);
  for (auto* w : {&real, &forged, &keyed}) ASSERT_TRUE(w->wait_for_readers(1, kDeliveryTimeout));
  for (uint64_t step = 100; step < 105; ++step) {
    forged.write(sample_kinematics(run, 0, step));
    keyed.write(sample_kinematics(run, 0, step + 100));
  }
  real.write(sample_kinematics(run, 0, 1));
  EXPECT_EQ(steps(reader, 1), (std::vector<uint64_t>{1}));
  EXPECT_FALSE(reader.wait_for([](const wire::Kinematics&) { return true; }, kSilence));
  EXPECT_EQ(reader.rejected_samples(), 10);
  const std::string text = log.text();
  const std::string head = "pdsim_kinematics \\(run " + run + ", service dem-0\\): dropped step ";
  for (const char* verdict : {"missing", "wrong"}) {
    const std::regex line(head + "[0-9]+ from \"adapter-sdof\": its MAC is " + verdict);
    const auto all =
        std::distance(std::sregex_iterator(text.begin(), text.end(), line), std::sregex_iterator());
    EXPECT_EQ(all, 5) << verdict << "\n" << text;  // every drop is logged (debug)...
    const std::regex warning("\\[warning\\] " + head + "[0-9]+ from \"adapter-sdof\": its MAC is " +
                             verdict);
    EXPECT_EQ(std::distance(std::sregex_iterator(text.begin(), text.end(), warning),
                            std::sregex_iterator()),
              1)
        << verdict << "\n"
        << text;  // ...the first one of each kind as a warning
  }
}

TEST(TransportAuthenticity, AParticipantWithoutASecretTakesEverything) {
  const std::string run = unique_run_id("auth-none");
  Participant monitor(run, "monitor");
  Participant signer(run, "dem-0", key(1));
  Participant plain(run, "adapter-sdof");
  Reader<wire::Kinematics> reader(monitor);
  Writer<wire::Kinematics> signed_writer(signer), plain_writer(plain);
  for (auto* w : {&signed_writer, &plain_writer})
    ASSERT_TRUE(w->wait_for_readers(1, kDeliveryTimeout));
  signed_writer.write(sample_kinematics(run, 0, 1));
  plain_writer.write(sample_kinematics(run, 0, 2));
  std::vector<uint64_t> got = steps(reader, 2);
  std::sort(got.begin(), got.end());
  EXPECT_EQ(got, (std::vector<uint64_t>{1, 2}));
  EXPECT_EQ(reader.rejected_samples(), 0);
}

}  // namespace
}  // namespace pdsim::transport::testing
