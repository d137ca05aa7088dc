// `pdsim monitor [--run RUN_ID] [--csv FILE] [--timeout S] [--dds-config FILE]`: a live table
// of the services' Telemetry, of one run or of all runs; exits when the run(s) ended.
#pragma once

#include <string>

namespace pdsim::monitor {

struct MonitorOptions {
  std::string run_id;       // empty: every run (partition wildcard "*")
  std::string csv_path;     // empty: no CSV; else one row per Telemetry sample, appended
  double timeout = 3600;    // s of wall time, then exit 124 (every wait is bounded)
  std::string dds_config;
};

// 0: the run(s) ended DONE; 1: one ended FAILED, is gone (every process of it lost liveliness
// without reporting an end) or, with --run, was not found (nothing heard in 5 s and its
// orchestrator does not run here); 124: the timeout came first; 2: bad setup.
int run_monitor(const MonitorOptions& options);

}  // namespace pdsim::monitor
