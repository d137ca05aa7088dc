#include "test_support.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <stdexcept>

#include <spdlog/sinks/ostream_sink.h>

extern char** environ;

namespace pdsim::transport::testing {

std::string unique_run_id(const std::string& label) {
  static std::atomic<int> counter{0};
  const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
  return "test-" + label + "-" + std::to_string(::getpid()) + "-" + std::to_string(now % 1000000) +
         "-" + std::to_string(counter++);
}

LogCapture::LogCapture()
    : stream_(std::make_shared<std::ostringstream>()), previous_(spdlog::default_logger()) {
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(*stream_);
  auto logger = std::make_shared<spdlog::logger>("capture", sink);
  logger->set_level(spdlog::level::debug);
  spdlog::set_default_logger(logger);
}

LogCapture::~LogCapture() { spdlog::set_default_logger(previous_); }

std::string LogCapture::text() const {
  spdlog::default_logger()->flush();
  return stream_->str();
}

PeerProcess::PeerProcess(const std::vector<std::string>& arguments) {
  std::vector<std::string> args{PDSIM_TRANSPORT_PEER};
  args.insert(args.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  if (posix_spawn(&pid_, argv[0], nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error(std::string("cannot start ") + PDSIM_TRANSPORT_PEER);
}

PeerProcess::~PeerProcess() { kill_hard(); }

void PeerProcess::kill_hard() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  ::waitpid(pid_, nullptr, 0);
  pid_ = -1;
}

}  // namespace pdsim::transport::testing
