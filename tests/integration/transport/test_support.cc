#include "test_support.h"

#include <unistd.h>

#include <atomic>

#include <spdlog/sinks/ostream_sink.h>

#include "process/spawn.h"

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
  std::vector<std::string> argv{PDSIM_TRANSPORT_PEER};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  pid_ = process::spawn(argv);
}

PeerProcess::~PeerProcess() { kill_hard(); }

void PeerProcess::kill_hard() {
  if (pid_ <= 0) return;
  process::stop(pid_, std::chrono::milliseconds(0));  // grace 0: SIGKILL at once
  pid_ = -1;
}

}  // namespace pdsim::transport::testing
