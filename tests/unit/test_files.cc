// The files every pdsim program writes (services/files): the checksum against its published
// check value, atomic writes that keep the last good file when a write fails, appended records
// cut back to the last whole one, the results directory's lock, and clean-up that removes only
// pdsim's own files. A failing write is made with RLIMIT_FSIZE (EFBIG) and /dev/full (ENOSPC).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "files/append_file.h"
#include "files/atomic_file.h"
#include "files/checksum.h"
#include "files/run_directory.h"

namespace pdsim {
namespace {

namespace fs = std::filesystem;

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Files : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("pdsim-files-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string dir;
};

// Files larger than `bytes` fail with EFBIG while it lives (SIGXFSZ ignored, as a full disk
// gives no signal either).
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &saved_);
    old_handler_ = signal(SIGXFSZ, SIG_IGN);
    rlimit r = saved_;
    r.rlim_cur = bytes;
    setrlimit(RLIMIT_FSIZE, &r);
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &saved_);
    signal(SIGXFSZ, old_handler_);
  }

 private:
  rlimit saved_{};
  sighandler_t old_handler_;
};

TEST(Checksum, Crc32cCheckValueAndContinuation) {
  const std::string text = "123456789";
  EXPECT_EQ(crc32c(text.data(), text.size()), 0xE3069283u);  // the CRC-32C check value
  const std::string long_text(1000, 'x');
  const uint32_t whole = crc32c(long_text.data(), long_text.size());
  EXPECT_EQ(crc32c(long_text.data() + 333, 667, crc32c(long_text.data(), 333)), whole);
  EXPECT_EQ(crc32c(nullptr, 0), 0u);
  EXPECT_EQ(crc32c_portable(text.data(), text.size()), 0xE3069283u);
  std::string bytes(4099, '\0');
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>(i * 131 + 7);
  for (size_t n : {0u, 1u, 7u, 8u, 9u, 4096u, 4099u})  // the instruction and the table agree
    EXPECT_EQ(crc32c(bytes.data(), n), crc32c_portable(bytes.data(), n)) << n << " bytes";
}

TEST_F(Files, AtomicWriteReplacesWholeOrNotAtAll) {
  const std::string path = dir + "/summary.json";
  write_file_atomically(path, std::string("first"));
  EXPECT_EQ(read(path), "first");
  write_file_atomically(path, std::string("second"));
  EXPECT_EQ(read(path), "second");
  // A writer that fails half way: the file is the last good one and no aside file is left.
  EXPECT_THROW(write_file_atomically(path, [](std::ostream& out) {
                 out << "half";
                 throw std::runtime_error("the writer failed");
               }),
               std::runtime_error);
  EXPECT_EQ(read(path), "second");
  {
    const FileSizeLimit limit(4096);
    try {
      write_file_atomically(path, std::string(10000, 'z'));
      ADD_FAILURE() << "a write over the size limit succeeded";
    } catch (const FileWriteError& e) {
      EXPECT_EQ(std::string(e.what()), "cannot write " + path + ": File too large");
    }
  }
  EXPECT_EQ(read(path), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator{}), 1) << "an aside file was left";
  try {
    write_file_atomically(dir + "/no/such/dir/x", std::string("x"));
    ADD_FAILURE();
  } catch (const FileWriteError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write " + dir + "/no/such/dir/x: No such file or directory");
  }
}

TEST_F(Files, AppendedRecordsAreCutBackToTheLastWholeOne) {
  const std::string path = dir + "/energy.csv";
  AppendFile csv(path);
  csv.write("t,e\n");
  const std::string row = "0.001,123456789\n";
  {
    const FileSizeLimit limit(90);  // the sixth row crosses it: 6 of its bytes are written, then EFBIG
    try {
      for (int i = 0; i < 100; ++i) csv.write(row);
      ADD_FAILURE() << "no write failed";
    } catch (const FileWriteError& e) {
      EXPECT_EQ(std::string(e.what()), "cannot write " + path + ": File too large");
    }
  }
  const std::string text = read(path);
  EXPECT_EQ(text.size(), 4 + 5 * row.size()) << "half a row was left: " << text;
  csv.write(row);  // once there is room again the file goes on from its last whole row
  EXPECT_EQ(read(path), text + row);
  try {
    AppendFile full("/dev/full");
    full.write("x\n");
    ADD_FAILURE() << "a write to /dev/full succeeded";
  } catch (const FileWriteError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write /dev/full: No space left on device");
  }
}

TEST_F(Files, ASecondLockOnADirectoryIsRefusedNamingTheHolder) {
  const std::string run = dir + "/run";
  {
    const RunDirectoryLock first(run);
    try {
      const RunDirectoryLock second(run);
      ADD_FAILURE() << "two locks on one directory";
    } catch (const RunDirectoryError& e) {
      EXPECT_EQ(std::string(e.what()), run + " is in use by another run (pid " + std::to_string(getpid()) +
                                           "); wait for it to end, or give another results directory");
    }
  }
  EXPECT_NO_THROW(RunDirectoryLock again(run));  // released with its holder
}

TEST_F(Files, EarlierResultsAreRefusedUnlessForced) {
  std::ofstream(dir + "/summary.json") << "{}";
  fs::create_directories(dir + "/cases");
  const std::vector<std::string> results = {"run.json", "summary.json", "windows.csv", "cases"};
  try {
    refuse_previous_results(dir, results, false, "give another --out, or --force to replace them");
    ADD_FAILURE();
  } catch (const RunDirectoryError& e) {
    EXPECT_EQ(std::string(e.what()), dir + " already holds the results of another run (summary.json, cases); give "
                                           "another --out, or --force to replace them");
  }
  EXPECT_NO_THROW(refuse_previous_results(dir, results, true, ""));
  EXPECT_NO_THROW(refuse_previous_results(dir + "/cases", results, false, ""));
}

TEST_F(Files, CleanUpRemovesOnlyOwnRegularFiles) {
  const std::string d = dir + "/checkpoints";
  fs::create_directories(d);
  for (const char* f : {"w00001.dem-0.ckpt", "w00001.dem-0.ckpt.part123", "notes.txt"}) std::ofstream(d + "/" + f) << "x";
  fs::create_symlink(dir + "/elsewhere", d + "/w00002.dem-0.ckpt");
  ASSERT_EQ(mkfifo((d + "/w00003.dem-0.ckpt").c_str(), 0644), 0);
  const auto ours = [](const std::string& name) { return name.rfind("w0000", 0) == 0; };
  EXPECT_EQ(remove_own_files(d, ours), 2);
  EXPECT_FALSE(fs::exists(d + "/w00001.dem-0.ckpt"));
  EXPECT_FALSE(fs::exists(d + "/w00001.dem-0.ckpt.part123"));
  EXPECT_TRUE(fs::exists(d + "/notes.txt"));
  EXPECT_TRUE(fs::is_symlink(d + "/w00002.dem-0.ckpt"));
  EXPECT_TRUE(fs::is_fifo(d + "/w00003.dem-0.ckpt"));
  for (const char* f : {"notes.txt", "w00002.dem-0.ckpt", "w00003.dem-0.ckpt"}) fs::remove(d + "/" + f);
  std::ofstream(d + "/w00004.dem-0.ckpt") << "x";
  EXPECT_EQ(remove_own_files(d, ours), 1);
  EXPECT_FALSE(fs::exists(d)) << "the emptied directory stays";
  EXPECT_TRUE(is_aside_name("summary.json.part77"));
  EXPECT_FALSE(is_aside_name("summary.json.part"));
  EXPECT_FALSE(is_aside_name("part1.csv"));
}

}  // namespace
}  // namespace pdsim
