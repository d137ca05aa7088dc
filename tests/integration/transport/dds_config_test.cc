// The loopback config: Cyclone 0.10.2 accepts every element of it (an unknown one fails the
// domain), and Cyclone's own trace shows it sending to 127.0.0.1 only.
#include <dds/dds.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <thread>

#include "test_support.h"
#include "transport/loopback_bind.h"
#include "transport/transport.h"

namespace pdsim::transport::testing {
namespace {

// Domains of their own, so these tests create them with an explicit configuration string.
constexpr dds_domainid_t kAcceptDomain = 21;
constexpr dds_domainid_t kTraceDomain = 22;

std::string loopback_uri() { return "file://" + default_dds_config_path(); }

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(TransportConfig, DefaultIsTheRepositoryLoopbackFile) {
  const std::filesystem::path path = default_dds_config_path();
  EXPECT_TRUE(std::filesystem::is_regular_file(path));
  EXPECT_EQ(path.filename(), "loopback.xml");
  EXPECT_EQ(path.parent_path().filename(), "dds");
}

TEST(TransportConfig, CycloneAcceptsEveryElementOfTheLoopbackFile) {
  const dds_entity_t domain = dds_create_domain(kAcceptDomain, loopback_uri().c_str());
  ASSERT_GT(domain, 0) << dds_strretcode(domain);
  dds_delete(domain);
  // The check can fail: an element Cyclone does not know makes the domain fail.
  const std::string bogus = loopback_uri() + ",<General><NoSuchElement>1</NoSuchElement></General>";
  const dds_entity_t refused = dds_create_domain(kAcceptDomain, bogus.c_str());
  EXPECT_LT(refused, 0);
  if (refused > 0) dds_delete(refused);
}

// Cyclone's finest trace lists the effective configuration, the selected interface and, for
// every packet, its destinations ("nn_xpack_send ... [ udp/A.B.C.D:port ... ]").
TEST(TransportConfig, EffectiveConfigurationSendsOnlyToLoopback) {
  const std::string trace = std::filesystem::temp_directory_path() /
                            (unique_run_id("trace") + ".log");
  const std::string config = loopback_uri() + ",<Tracing><Verbosity>finest</Verbosity>"
                             "<OutputFile>" + trace + "</OutputFile></Tracing>";
  const dds_entity_t domain = dds_create_domain(kTraceDomain, config.c_str());
  ASSERT_GT(domain, 0) << dds_strretcode(domain);
  const dds_entity_t participant = dds_create_participant(kTraceDomain, nullptr, nullptr);
  ASSERT_GT(participant, 0);
  std::this_thread::sleep_for(300ms);  // the participant announces itself (SPDP) meanwhile
  dds_delete(domain);
  const std::string text = read_file(trace);
  std::filesystem::remove(trace);

  EXPECT_NE(text.find("selected interfaces: lo "), std::string::npos) << text;
  EXPECT_NE(text.find("ownip: udp/127.0.0.1"), std::string::npos);
  EXPECT_NE(text.find("General/AllowMulticast/#text: false"), std::string::npos);
  EXPECT_NE(text.find("Discovery/ParticipantIndex/#text: auto"), std::string::npos);
  const std::regex address(R"(udp/(\d+)\.(\d+)\.(\d+)\.(\d+))");
  std::istringstream lines(text);
  int sends = 0;
  for (std::string line; std::getline(lines, line);) {
    const bool is_send = line.find("nn_xpack_send") != std::string::npos;
    const bool advertises = line.find("unicast_locator=") != std::string::npos;
    if (!is_send && !advertises) continue;
    sends += is_send;
    for (std::sregex_iterator it(line.begin(), line.end(), address), end; it != end; ++it)
      EXPECT_EQ((*it)[1], "127") << line;
  }
  EXPECT_GT(sends, 0) << "no packet in the trace: the check checked nothing";
}

TEST(TransportConfig, FlagOverridesTheEnvironmentAndMustExist) {
  ::setenv("CYCLONEDDS_URI", "file:///nonexistent/elsewhere.xml", 1);
  const std::string path = default_dds_config_path();
  EXPECT_EQ(configure_dds(path), "file://" + path);
  EXPECT_EQ(std::string(std::getenv("CYCLONEDDS_URI")), "file://" + path);
  EXPECT_THROW(configure_dds("/nonexistent/pdsim.xml"), TransportError);
}

TEST(TransportConfig, EnvironmentIsKeptWhenNoFlagIsGiven) {
  const std::string uri = "file://" + default_dds_config_path();
  ::setenv("CYCLONEDDS_URI", uri.c_str(), 1);
  EXPECT_EQ(configure_dds(""), uri);
}

// Cyclone 0.10 binds its unicast receive sockets to 0.0.0.0 whatever the configuration; pdsim's
// processes bind them to loopback themselves when the configuration selects only loopback.
TEST(TransportConfig, OnlyAConfigurationOfLoopbackInterfacesRestrictsTheBinds) {
  EXPECT_TRUE(selects_loopback_only(read_file(default_dds_config_path())));
  EXPECT_TRUE(selects_loopback_only(R"(<Interfaces><NetworkInterface address="127.0.0.1"/></Interfaces>)"));
  EXPECT_TRUE(selects_loopback_only(R"(<NetworkInterfaceAddress>lo</NetworkInterfaceAddress>)"));
  EXPECT_FALSE(selects_loopback_only(R"(<Interfaces><NetworkInterface name="eth0"/></Interfaces>)"));
  EXPECT_FALSE(selects_loopback_only(
      R"(<Interfaces><NetworkInterface name="lo"/><NetworkInterface address="10.0.0.2"/></Interfaces>)"));
  EXPECT_FALSE(selects_loopback_only(R"(<Interfaces><NetworkInterface autodetermine="true"/></Interfaces>)"));
  EXPECT_FALSE(selects_loopback_only("<General><AllowMulticast>true</AllowMulticast></General>"));  // Cyclone picks
  EXPECT_FALSE(selects_loopback_only(R"(<NetworkInterfaceAddress>192.168.1.4</NetworkInterfaceAddress>)"));
}

TEST(TransportConfig, TheLoopbackConfigurationBindsToLoopbackAndAnotherDoesNot) {
  ::unsetenv("CYCLONEDDS_URI");
  configure_dds("");
  EXPECT_TRUE(binds_to_loopback());
  const std::string other = std::filesystem::temp_directory_path() / (unique_run_id("eth") + ".xml");
  std::ofstream(other) << R"(<CycloneDDS><Domain><General><Interfaces><NetworkInterface name="eth0"/>)"
                          R"(</Interfaces></General></Domain></CycloneDDS>)";
  configure_dds(other);
  EXPECT_FALSE(binds_to_loopback());
  ::setenv("CYCLONEDDS_URI", loopback_uri().c_str(), 1);
  configure_dds("");  // the environment's URI is read the same way
  EXPECT_TRUE(binds_to_loopback());
  std::filesystem::remove(other);
}

TEST(TransportConfig, ParticipantComesUpOnTheLoopbackConfig) {
  // CYCLONEDDS_URI unset: the library sets it to the loopback file; any error in that file
  // would make the participant (and this test) fail.
  ::unsetenv("CYCLONEDDS_URI");
  configure_dds("");
  ASSERT_NE(std::getenv("CYCLONEDDS_URI"), nullptr);
  EXPECT_EQ(std::string(std::getenv("CYCLONEDDS_URI")), loopback_uri());
  EXPECT_NO_THROW(Participant(unique_run_id("cfg"), "dem-0"));
}

}  // namespace
}  // namespace pdsim::transport::testing
