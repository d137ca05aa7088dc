// `pdsim run SCENARIO.pbtxt [--out DIR] [--dds-config FILE] [--backend B] [--devices D]`: one
// co-simulation over DDS, with the services launched as child processes (docs/cosim.md).
// `pdsim run --resume DIR [--dds-config FILE] [--devices D]`: continues the run in DIR from its
// checkpoints.
#pragma once

#include <string>

#include "scenario.pb.h"

namespace pdsim::orchestrator {

struct RunOptions {
  std::string scenario_path;
  std::string out_dir;     // default: the scenario's outputs.directory, else runs/<name>
  std::string dds_config;  // default: loopback (transport)
  std::string backend = "auto";
  std::string resume_dir;  // set: resume that run (scenario, out and backend from DIR/run.json)
  std::string devices;     // --devices: "0,1", "0-3", "auto", "none"; "": the scenario's control.devices
  bool force = false;      // --force: write over the results of an earlier run in the directory
  int batch = 0;           // --batch N: cases a particle solver process hosts (0: the scenario's control.batch_cases)
};

// Exit codes: 0 finished, 1 the run failed (a service died, failed or timed out), 2 bad input
// (nothing was started; or the results directory is in use by another run or holds one's
// results without --force, a checkpoint cannot be used, a write failed), 3 a guard stopped the
// particle solver.
int run_scenario(const RunOptions& options);
// The same exit codes; 2 also when DIR is not a run directory or its scenario changed.
int resume_run(const RunOptions& options);

// Every case as its services will load and check it when they start (load_case_scenario,
// case_preflight.h): a case they would refuse is refused before anything starts. Throws with
// the message (the file, the case, the field and the fix).
void check_cases_can_start(const Scenario& scenario, const std::string& path);

}  // namespace pdsim::orchestrator
