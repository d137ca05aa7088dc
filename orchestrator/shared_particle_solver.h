// One particle solver process for several cases of a run (pdsim run --batch): the first case
// to launch starts it for all (`pdsim-dem-serve --case 0,1,2`), each case watches it for an
// exit, and the run stops it once every case of the batch has ended.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "children.h"

namespace pdsim::orchestrator {

class SharedParticleSolver {
 public:
  explicit SharedParticleSolver(std::vector<uint32_t> cases) : cases_(std::move(cases)) {}
  const std::vector<uint32_t>& cases() const { return cases_; }
  // "0,1,2": what the process' --case takes.
  std::string case_list() const;

  // `start(children)` starts the process the first time a case calls; every call returns the
  // child and whether this call started it.
  std::pair<Child, bool> start_once(const std::function<const Child&(Children&)>& start);
  // The process, if it has exited (seen by waitpid once, then remembered for every case).
  std::optional<Child> exited();
  // After the batch's cases: waits `grace` for the process to end by itself, then signals it.
  std::vector<std::string> stop(std::chrono::milliseconds grace);

 private:
  std::vector<uint32_t> cases_;
  std::mutex mutex_;
  Children children_;
  std::optional<Child> started_, exited_;
};

}  // namespace pdsim::orchestrator
