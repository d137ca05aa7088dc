// The monitor's view of the bus: Telemetry and ServiceStatus of one run, or of every run.
// transport::Participant serves exactly one run (its partition is the run id, '*' refused),
// so the monitor has its own read-only DDS participant whose subscriber's partition is the
// run id or the wildcard "*": Cyclone DDS 0.10 matches a reader's wildcard partition against
// the writers' plain partition names (fnmatch-style), so one subscriber sees every run.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

#include "wire.pb.h"

namespace pdsim::monitor {

struct Tapped {
  std::string run_id;                        // the envelope's: which run the sample is from
  std::optional<wire::Telemetry> telemetry;  // exactly one of the two is set
  std::optional<wire::ServiceStatus> status;
};

class RunTap {
 public:
  // partition: a run id, or "*" for all runs. DDS must be configured (configure_dds) first.
  explicit RunTap(const std::string& partition);
  ~RunTap();
  RunTap(const RunTap&) = delete;
  RunTap& operator=(const RunTap&) = delete;

  // Everything that arrived, waiting up to `timeout` when nothing has yet.
  std::vector<Tapped> poll(std::chrono::milliseconds timeout);

 private:
  void take(dds_entity_t reader, bool telemetry, std::vector<Tapped>& out);

  dds_entity_t participant_ = 0;
  dds_entity_t telemetry_ = 0;
  dds_entity_t status_ = 0;
  dds_entity_t waitset_ = 0;
};

}  // namespace pdsim::monitor
