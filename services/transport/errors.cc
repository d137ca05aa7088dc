#include "transport/errors.h"

#include <dds/dds.h>

#include <cstdio>

namespace pdsim::transport {
namespace {

std::string where(const WaitContext& c) {
  return "waiting for " + c.awaited + " from " + c.peer + " on topic " + c.topic + " (run " +
         c.run_id + ", case " + std::to_string(c.case_id);
}

}  // namespace

std::string timeout_message(const WaitContext& context, std::chrono::nanoseconds waited,
                            int alive_writers, std::chrono::nanoseconds stalled) {
  char seconds[96];
  std::snprintf(seconds, sizeof seconds, "%.3f", std::chrono::duration<double>(waited).count());
  std::string text = "timed out after " + std::string(seconds) + " s " + where(context) + "; " +
                     std::to_string(alive_writers) + (alive_writers == 1 ? " writer" : " writers") + " alive";
  if (stalled > std::chrono::nanoseconds::zero()) {
    std::snprintf(seconds, sizeof seconds, "; not counting %.3f s this process was stopped",
                  std::chrono::duration<double>(stalled).count());
    text += seconds;
  }
  return text + ")";
}

std::string peer_lost_message(const WaitContext& context, const std::string& lost_writer) {
  return "peer lost while " + where(context) + "): writer " + lost_writer +
         " lost liveliness and no writer is left";
}

int32_t dds_check(int32_t rc, const std::string& what) {
  if (rc < 0) throw TransportError(what + ": " + dds_strretcode(rc));
  return rc;
}

}  // namespace pdsim::transport
