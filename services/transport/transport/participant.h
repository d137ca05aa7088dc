// A DDS participant of one run: the domain, the participant, and the run's partition on a
// publisher/subscriber pair that every Writer/Reader of the run is created under.
#pragma once

#include <dds/dds.h>

#include <map>
#include <mutex>
#include <optional>
#include <string>

#include "transport/run_secret.h"
#include "wire.pb.h"

namespace pdsim::transport {

class Participant {
 public:
  // run_id: [A-Za-z0-9._-]+ (it names the partition, where '*' and '?' would be wildcards);
  // service: this process's name, e.g. "dem-0", written into every envelope as the sender.
  // secret: the run's (run_secret.h); with it every writer of this participant signs its
  // envelopes and every reader takes only signed ones. Without it (a transport test, a tool)
  // nothing is signed or checked.
  // Configures DDS (loopback by default, see dds_config.h) if the process has not yet.
  Participant(std::string run_id, std::string service, std::optional<RunSecret> secret = std::nullopt,
              dds_domainid_t domain = DDS_DOMAIN_DEFAULT);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const std::string& run_id() const { return run_id_; }
  const std::string& service() const { return service_; }
  // The run's secret, or null without one.
  const RunSecret* secret() const { return secret_ ? &*secret_ : nullptr; }
  dds_entity_t handle() const { return participant_; }
  dds_entity_t publisher() const { return publisher_; }
  dds_entity_t subscriber() const { return subscriber_; }

  // The envelope topic of this name, created on first use.
  dds_entity_t topic(const std::string& name);

  // A header of this run, sent by this service.
  wire::Header header(uint32_t case_id, uint64_t step, uint32_t window = 0, double time = 0) const;

 private:
  std::string run_id_;
  std::string service_;
  std::optional<RunSecret> secret_;
  dds_entity_t participant_ = 0;
  dds_entity_t publisher_ = 0;
  dds_entity_t subscriber_ = 0;
  std::mutex topics_mutex_;
  std::map<std::string, dds_entity_t> topics_;
};

}  // namespace pdsim::transport
