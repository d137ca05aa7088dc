// The monitor's view of the bus: Telemetry and ServiceStatus of one run, or of every run.
// transport::Participant serves exactly one run (its partition is the run id, '*' refused),
// so the monitor has its own read-only DDS participant whose subscriber's partition is the
// run id or the wildcard "*": Cyclone DDS 0.10 matches a reader's wildcard partition against
// the writers' plain partition names (fnmatch-style), so one subscriber sees every run.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "wire.pb.h"

namespace pdsim::monitor {

// A service's ServiceStatus writer became alive or lost liveliness (its process started, died
// or stalled past its lease).
struct WriterLiveliness {
  uint64_t writer = 0;  // its DDS instance handle: one per process (cases share service names)
  std::string service;
  bool alive = false;
};

struct Tapped {
  std::string run_id;                        // the envelope's (the writer's partition): its run
  std::optional<wire::Telemetry> telemetry;  // exactly one of the three is set
  std::optional<wire::ServiceStatus> status;
  std::optional<WriterLiveliness> liveliness;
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
  static void on_liveliness_changed(dds_entity_t reader, const dds_liveliness_changed_status_t status,
                                    void* self);
  void take_liveliness(std::vector<Tapped>& out);

  std::mutex liveliness_mutex_;  // the listener runs on a DDS thread
  std::vector<Tapped> liveliness_;
  // Writers seen alive: a writer that is gone may no longer be matched, so its run and service
  // cannot be asked for any more.
  std::map<dds_instance_handle_t, std::pair<std::string, std::string>> writers_;
  dds_entity_t woken_ = 0;  // guard condition: a liveliness change wakes poll()

  dds_entity_t participant_ = 0;
  dds_entity_t telemetry_ = 0;
  dds_entity_t status_ = 0;
  dds_entity_t waitset_ = 0;
};

}  // namespace pdsim::monitor
