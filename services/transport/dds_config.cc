#include "transport/dds_config.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "transport/errors.h"
#include "transport/loopback_bind.h"

namespace pdsim::transport {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUriVariable = "CYCLONEDDS_URI";
constexpr int kMaxLevelsAboveExecutable = 6;

std::mutex& config_mutex() {
  static std::mutex mutex;
  return mutex;
}
bool configured = false;  // guarded by config_mutex()

std::string file_uri(const fs::path& file) {
  std::error_code error;
  if (!fs::is_regular_file(file, error))
    throw TransportError("DDS config '" + file.string() +
                         "' does not exist or is not a file (pass --dds-config FILE with an "
                         "existing Cyclone XML file)");
  return "file://" + fs::absolute(file).lexically_normal().string();
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// The XML a Cyclone URI stands for: its comma-separated items are file:// URIs, file paths or
// XML fragments.
std::string config_text(const std::string& uri) {
  std::string text;
  std::stringstream items(uri);
  for (std::string item; std::getline(items, item, ',');) {
    if (item.rfind("file://", 0) == 0) text += file_text(item.substr(7));
    else if (!item.empty() && item.front() == '<') text += item;
    else text += file_text(item);
  }
  return text;
}

// Sockets bound to loopback only when the configuration in effect selects loopback only.
std::string restrict_binds(const std::string& uri) {
  const bool loopback = selects_loopback_only(config_text(uri));
  bind_to_loopback(loopback);
  spdlog::debug("DDS config {}: sockets bound to {}", uri, loopback ? "loopback only" : "the wildcard address");
  return uri;
}

std::string set_uri(const std::string& uri) {
  // Process-local and before the first domain: Cyclone reads it when the domain is created.
  ::setenv(kUriVariable, uri.c_str(), 1);
  configured = true;
  spdlog::debug("DDS config: {}", uri);
  return restrict_binds(uri);
}

std::string configure_locked(const std::string& flag_value) {
  if (!flag_value.empty()) return set_uri(file_uri(flag_value));
  if (const char* from_environment = std::getenv(kUriVariable)) {
    configured = true;
    return restrict_binds(from_environment);
  }
  return set_uri(file_uri(default_dds_config_path()));
}

}  // namespace

std::string default_dds_config_path() {
  const fs::path relative = fs::path("deploy") / "dds" / "loopback.xml";
  const fs::path installed = fs::path("share") / "pdsim" / "dds" / "loopback.xml";
  std::error_code error;
  fs::path dir = fs::read_symlink("/proc/self/exe", error).parent_path();
  for (int level = 0; !error && level < kMaxLevelsAboveExecutable && !dir.empty(); ++level) {
    for (const fs::path& candidate : {dir / relative, dir / installed})
      if (fs::is_regular_file(candidate, error)) return candidate.string();
    if (dir == dir.root_path()) break;
    dir = dir.parent_path();
  }
  const fs::path source = fs::path(PDSIM_SOURCE_DIR) / relative;
  if (fs::is_regular_file(source, error)) return source.string();
  throw TransportError("no default DDS config: " + relative.string() +
                       " is neither above the executable nor in " PDSIM_SOURCE_DIR
                       " (pass --dds-config FILE or set CYCLONEDDS_URI)");
}

std::string configure_dds(const std::string& flag_value) {
  std::lock_guard<std::mutex> lock(config_mutex());
  return configure_locked(flag_value);
}

void ensure_dds_configured() {
  std::lock_guard<std::mutex> lock(config_mutex());
  if (!configured) configure_locked("");
}

}  // namespace pdsim::transport
