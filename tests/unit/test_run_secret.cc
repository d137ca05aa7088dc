// The run's secret and the envelopes' MAC: a sample is taken only with the MAC of the run's key
// over every field a reader trusts; the secret reaches a service only from a pipe or a file no
// other user can read, and every way of getting that wrong is refused with what to do.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cosim/service_args.h"
#include "transport/envelope_mac.h"
#include "transport/errors.h"
#include "transport/run_secret.h"

namespace pdsim::transport {
namespace {

namespace fs = std::filesystem;

RunSecret secret_of(uint8_t seed) {
  RunSecret s;
  for (size_t i = 0; i < s.size(); ++i) s[i] = static_cast<uint8_t>(seed + 7 * i);
  return s;
}

const std::string kPayload("\x0a\x05hello\x11\x00\x00\x00\x00\x00\x00\x08\x40", 16);

EnvelopeFields fields() {
  return EnvelopeFields{"sdof-damper-1-abc",    3,       "adapter-sdof", "orchestrator", 1030,
                        "pdsim_window_command", kPayload};
}

MacVerdict verdict(const RunSecret& key, const EnvelopeFields& f, const EnvelopeMac& mac) {
  return check_envelope_mac(key, f, mac.data(), mac.size());
}

TEST(EnvelopeMac, TheRunsKeyAndUnchangedFieldsPass) {
  const EnvelopeMac mac = envelope_mac(secret_of(1), fields());
  EXPECT_EQ(verdict(secret_of(1), fields(), mac), MacVerdict::kValid);
  EXPECT_EQ(mac, envelope_mac(secret_of(1), fields()));  // deterministic
}

// The layout docs/protocol.md describes, by hand: a tag, then each field (texts after their
// 4-byte little-endian length, the case as 4 bytes, the step as 8), under plain HMAC-SHA256.
TEST(EnvelopeMac, IsHmacSha256OfTheDocumentedLayout) {
  const EnvelopeFields f{"r1", 2, "in", "me", 0x0102, "t", "pay"};
  const std::string bytes = std::string("pdsim envelope mac 1") + std::string("\x02\0\0\0r1", 6) +
                            std::string("\x02\0\0\0", 4) + std::string("\x02\0\0\0in", 6) +
                            std::string("\x02\0\0\0me", 6) +
                            std::string("\x02\x01\0\0\0\0\0\0", 8) + std::string("\x01\0\0\0t", 5) +
                            std::string("\x03\0\0\0pay", 7);
  EnvelopeMac expected{};
  unsigned int size = 0;
  const RunSecret k = secret_of(3);
  ASSERT_NE(HMAC(EVP_sha256(), k.data(), static_cast<int>(k.size()),
                 reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(),
                 expected.data(), &size),
            nullptr);
  EXPECT_EQ(envelope_mac(k, f), expected);
  EXPECT_NE(envelope_mac(secret_of(4), f), expected);
  EXPECT_EQ(envelope_mac(k, f), expected);  // the same key again, after another one
}

TEST(EnvelopeMac, AnotherKeyIsRefused) {
  const EnvelopeMac mac = envelope_mac(secret_of(2), fields());
  EXPECT_EQ(verdict(secret_of(1), fields(), mac), MacVerdict::kWrong);
  RunSecret one_bit = secret_of(1);
  one_bit[31] ^= 1;
  EXPECT_EQ(verdict(one_bit, fields(), envelope_mac(secret_of(1), fields())), MacVerdict::kWrong);
}

TEST(EnvelopeMac, AFlippedPayloadBitIsRefused) {
  const EnvelopeMac mac = envelope_mac(secret_of(1), fields());
  for (size_t byte = 0; byte < kPayload.size(); ++byte) {
    std::string flipped = kPayload;
    flipped[byte] = static_cast<char>(flipped[byte] ^ 0x10);
    EnvelopeFields f = fields();
    f.payload = flipped;
    EXPECT_EQ(verdict(secret_of(1), f, mac), MacVerdict::kWrong) << "byte " << byte;
  }
}

TEST(EnvelopeMac, EveryTrustedFieldIsCovered) {
  const EnvelopeMac mac = envelope_mac(secret_of(1), fields());
  std::vector<EnvelopeFields> changed(6, fields());
  changed[0].run_id = "sdof-damper-1-abd";
  changed[1].case_id = 4;
  changed[2].instance = "dem-0";
  changed[3].sender = "adapter-sdof";
  changed[4].step = 1031;
  changed[5].topic = "pdsim_window_report";
  for (size_t i = 0; i < changed.size(); ++i)
    EXPECT_EQ(verdict(secret_of(1), changed[i], mac), MacVerdict::kWrong) << "field " << i;
  // Field boundaries count: the same characters split otherwise are another envelope.
  EnvelopeFields a = fields(), b = fields();
  a.instance = "ab";
  a.sender = "c";
  b.instance = "a";
  b.sender = "bc";
  EXPECT_EQ(verdict(secret_of(1), b, envelope_mac(secret_of(1), a)), MacVerdict::kWrong);
}

TEST(EnvelopeMac, AMissingOrShortMacIsRefused) {
  const EnvelopeMac mac = envelope_mac(secret_of(1), fields());
  EXPECT_EQ(check_envelope_mac(secret_of(1), fields(), nullptr, 0), MacVerdict::kMissing);
  EXPECT_EQ(check_envelope_mac(secret_of(1), fields(), mac.data(), 31), MacVerdict::kWrong);
  EXPECT_STREQ(verdict_name(MacVerdict::kMissing), "missing");
  EXPECT_STREQ(verdict_name(MacVerdict::kWrong), "wrong");
}

TEST(RunSecret, EachRunGetsAnotherSecret) {
  EXPECT_NE(generate_run_secret(), generate_run_secret());
}

fs::path scratch() {
  const fs::path dir = fs::temp_directory_path() / ("pdsim-secret-" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir;
}

std::string refusal(const std::string& path) {
  try {
    read_run_secret_file(path);
  } catch (const TransportError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(RunSecret, AFileIsWrittenForItsUserOnlyAndReadBack) {
  const fs::path path = scratch() / "run.secret";
  write_run_secret_file(path, secret_of(5));
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0600u);
  EXPECT_EQ(read_run_secret_file(path), secret_of(5));
  write_run_secret_file(path, secret_of(6));  // replaced
  EXPECT_EQ(read_run_secret_file(path), secret_of(6));
}

TEST(RunSecret, WritingReplacesALinkInsteadOfFollowingIt) {
  const fs::path dir = scratch();
  std::ofstream(dir / "elsewhere") << "untouched";
  fs::remove(dir / "linked.secret");
  fs::create_symlink(dir / "elsewhere", dir / "linked.secret");
  write_run_secret_file(dir / "linked.secret", secret_of(7));
  EXPECT_FALSE(fs::is_symlink(dir / "linked.secret"));
  std::ifstream in(dir / "elsewhere");
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "untouched");
}

TEST(RunSecret, AFileOthersCanReadIsRefusedWithTheFix) {
  const fs::path path = scratch() / "open.secret";
  write_run_secret_file(path, secret_of(1));
  fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                            fs::perms::others_read);
  EXPECT_EQ(refusal(path), "--secret-file " + path.string() +
                               ": has mode 0644: other users can read or change it; chmod 600 " +
                               path.string());
}

TEST(RunSecret, ALinkAMissingFileAndAFolderAreRefused) {
  const fs::path dir = scratch();
  write_run_secret_file(dir / "real.secret", secret_of(1));
  fs::remove(dir / "link.secret");
  fs::create_symlink(dir / "real.secret", dir / "link.secret");
  EXPECT_EQ(refusal(dir / "link.secret"), "--secret-file " + (dir / "link.secret").string() +
                                              ": is a symbolic link; give the file itself");
  EXPECT_EQ(refusal(dir / "none"),
            "--secret-file " + (dir / "none").string() + ": No such file or directory");
  fs::create_directories(dir / "folder");
  fs::permissions(dir / "folder", fs::perms::owner_all);
  EXPECT_EQ(refusal(dir / "folder"),
            "--secret-file " + (dir / "folder").string() + ": is not a regular file");
}

TEST(RunSecret, ASecretOfAnotherSizeIsRefused) {
  const fs::path path = scratch() / "short.secret";
  for (const size_t size : {size_t{0}, size_t{31}, size_t{33}}) {
    fs::remove(path);
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT, 0600);
    ASSERT_GE(fd, 0);
    const std::string bytes(size, 'k');
    ASSERT_EQ(::write(fd, bytes.data(), bytes.size()), static_cast<ssize_t>(size));
    ::close(fd);
    EXPECT_EQ(refusal(path), "--secret-file " + path.string() + ": the run's secret is 32 bytes, " +
                                 (size > 32 ? std::string("this holds more")
                                            : "this holds " + std::to_string(size)));
  }
}

TEST(RunSecret, APipeCarriesTheSecretOnceAndIsClosed) {
  const int fd = secret_pipe(secret_of(9));
  EXPECT_GT(fd, 2);
  EXPECT_EQ(::fcntl(fd, F_GETFD) & FD_CLOEXEC, FD_CLOEXEC);  // only a child it is passed to gets it
  EXPECT_EQ(read_run_secret_fd(fd), secret_of(9));
  EXPECT_EQ(::fcntl(fd, F_GETFD), -1);  // closed after reading
}

TEST(RunSecret, ADescriptorThatIsNotOpenOrShortIsRefused) {
  try {
    read_run_secret_fd(250);
    FAIL() << "accepted";
  } catch (const TransportError& e) {
    EXPECT_STREQ(
        e.what(),
        "--secret-fd 250: Bad file descriptor (the descriptor is not open: `pdsim run` passes it "
        "to the services it starts; a service started by hand takes --secret-file FILE)");
  }
  int ends[2];
  ASSERT_EQ(::pipe(ends), 0);
  ASSERT_EQ(::write(ends[1], "12345", 5), 5);
  ::close(ends[1]);
  try {
    read_run_secret_fd(ends[0]);
    FAIL() << "accepted";
  } catch (const TransportError& e) {
    EXPECT_EQ(std::string(e.what()), "--secret-fd " + std::to_string(ends[0]) +
                                         ": the run's secret is 32 bytes, this holds 5");
  }
}

// parse_service_args: the services' flags for the secret, with the messages a user reads.
std::string service_args_error(std::vector<std::string> args) {
  std::vector<char*> argv;
  static std::string program = "pdsim-dem-serve";
  argv.push_back(program.data());
  for (std::string& a : args) argv.push_back(a.data());
  try {
    cosim::parse_service_args(static_cast<int>(argv.size()), argv.data(), "dem-0");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(ServiceSecretFlags, ASecretIsRequiredFromOneSource) {
  EXPECT_EQ(service_args_error({"--run-id", "r1", "--case", "0"}),
            "missing --secret-fd N or --secret-file FILE: the run's secret (`pdsim run` passes "
            "--secret-fd to the "
            "services it starts; for a service you start yourself, give the --secret-file it "
            "printed, docs/cosim.md)");
  EXPECT_EQ(service_args_error({"--run-id", "r1", "--secret-fd", "5", "--secret-file", "/x"}),
            "give --secret-fd or --secret-file, not both");
  EXPECT_EQ(service_args_error({"--run-id", "r1", "--secret-fd", "five"}),
            "--secret-fd five: not a descriptor number above 2");
  EXPECT_EQ(service_args_error({"--run-id", "r1", "--secret-fd", "1"}),
            "--secret-fd 1: not a descriptor number above 2");
  const fs::path path = scratch() / "flags.secret";
  write_run_secret_file(path, secret_of(3));
  ::chmod(path.c_str(), 0640);
  EXPECT_EQ(service_args_error({"--run-id", "r1", "--secret-file", path.string()}),
            "--secret-file " + path.string() +
                ": has mode 0640: other users can read or change it; chmod 600 " + path.string());
}

TEST(ServiceSecretFlags, TheSecretFileIsRead) {
  const fs::path path = scratch() / "good.secret";
  write_run_secret_file(path, secret_of(4));
  std::vector<std::string> args{"pdsim-dem-serve", "--run-id",   "r1", "--case", "2",
                                "--secret-file",   path.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  const cosim::ServiceArgs parsed =
      cosim::parse_service_args(static_cast<int>(argv.size()), argv.data(), "dem-0");
  EXPECT_EQ(parsed.secret, secret_of(4));
  EXPECT_EQ(parsed.case_id, 2u);
}

// --case N or a list of cases one particle solver process hosts (pdsim run --batch).
TEST(ServiceCaseFlag, AListOfCasesEachOnceOrAClearError) {
  EXPECT_EQ(service_args_error({"--run-id", "r1", "--case", "0,1,x", "--secret-fd", "9"}),
            "--case 0,1,x: `x` is not a case number; give one (--case 3) or a list (--case 0,1,2)");
  EXPECT_EQ(service_args_error({"--run-id", "r1", "--case", "2,", "--secret-fd", "9"}),
            "--case 2,: `` is not a case number; give one (--case 3) or a list (--case 0,1,2)");
  EXPECT_EQ(service_args_error({"--run-id", "r1", "--case", "1,2,1", "--secret-fd", "9"}),
            "--case 1,2,1: case 1 is named twice; name each case once");
  EXPECT_EQ(service_args_error({"--run-id", "r1", "--case", "-1", "--secret-fd", "9"}),
            "--case -1: `-1` is not a case number; give one (--case 3) or a list (--case 0,1,2)");
  const fs::path path = scratch() / "cases.secret";
  write_run_secret_file(path, secret_of(5));
  std::vector<std::string> args{"pdsim-dem-serve", "--run-id", "r1", "--case", "4,2,7", "--secret-file", path.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  const cosim::ServiceArgs parsed = cosim::parse_service_args(static_cast<int>(argv.size()), argv.data(), "dem-0");
  EXPECT_EQ(parsed.cases, (std::vector<uint32_t>{4, 2, 7}));
  EXPECT_EQ(parsed.case_id, 4u);
}

}  // namespace
}  // namespace pdsim::transport
