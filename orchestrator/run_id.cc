#include "run_id.h"

#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <random>

namespace pdsim::orchestrator {

std::string make_run_id(const std::string& scenario_name) {
  std::string id;
  for (char c : scenario_name)
    id +=
        (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  std::random_device random;
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, "-%d-%08x", static_cast<int>(getpid()), random());
  return id + suffix;
}

pid_t orchestrator_pid_of(const std::string& run_id) {
  const size_t random = run_id.rfind('-');
  if (random == std::string::npos || run_id.size() - random != 9 || random == 0) return 0;
  const size_t pid = run_id.rfind('-', random - 1);
  if (pid == std::string::npos || pid + 1 == random) return 0;
  const std::string digits = run_id.substr(pid + 1, random - pid - 1);
  for (char c : digits)
    if (!std::isdigit(static_cast<unsigned char>(c))) return 0;
  return static_cast<pid_t>(std::atol(digits.c_str()));
}

bool process_running(pid_t pid) { return pid > 0 && (kill(pid, 0) == 0 || errno == EPERM); }

}  // namespace pdsim::orchestrator
