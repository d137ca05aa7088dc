// `pdsim-dem run SCENE --out DIR`: a scene under its prescribed motion, no middleware.
#pragma once

#include <string>

namespace pdsim {

struct RunOptions {
  std::string scene_path;
  std::string out_dir;
  std::string backend = "auto";
  std::string restart;      // checkpoint to continue from
  bool quiet = false;
  bool progress = false;  // progress lines even when stderr is not a terminal
  bool allow_unsafe_step = false;
  bool force = false;       // write over the results of an earlier run in out_dir
};

// Returns the process exit code: 0 done, 2 bad input (a scene, a flag, a checkpoint it cannot
// use, --out in use by another run or holding one's results without --force, a write that
// failed), 3 a guard stopped the run.
int run_scene(const RunOptions& options);

}  // namespace pdsim
