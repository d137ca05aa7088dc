// Several cases' particle solvers in one process, their scenes advanced together where they can
// be (one SolverBatch: on CUDA one launch for all of them, where each small damper alone would
// leave the card idle). Each case keeps its own thread and its own coupling: it drives a
// ParticleSolver as if it were alone. The batch's members meet at every advance (and clock
// reset): the last to arrive advances all scenes, and each member gets its own result, the
// same bits as a solver of its own (SolverBatch's promise). What happens between those meetings
// (ledger, checkpoint, snapshot) is the member's own, one at a time.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "dem/core/solver.h"

namespace pdsim {

class Lockstep;

class BatchHost {
 public:
  // `cases`: the case ids this process hosts; each joins (or withdraws) once.
  BatchHost(std::vector<uint32_t> cases, SolverOptions options);

  // Blocks until every case has joined or withdrawn, then returns this case's solver: a member
  // of the batch of the cases with the same `lockstep` (what must agree for the scenes to
  // advance together: the time step, the exchange interval, the settling), or a solver of its
  // own when `lockstep` is empty, no other case shares it, or the backend cannot batch them
  // (SolverBatch::create's SceneError; `describe` then says why). `alone_because`: why a case
  // with an empty `lockstep` cannot advance in step with others, for `describe`.
  std::unique_ptr<ParticleSolver> join(uint32_t case_id, std::shared_ptr<const SceneSetup> setup,
                                       const std::string& lockstep, const std::string& alone_because = "");
  // A case that failed before its solver: the others stop waiting for it.
  void withdraw(uint32_t case_id);
  // For the case's log: "batched with cases 1, 2 (cuda: one launch for 3 scenes)", "alone: ...".
  std::string describe(uint32_t case_id) const;

 private:
  struct Entry {
    std::shared_ptr<const SceneSetup> setup;
    std::string lockstep, alone_because;
    bool withdrawn = false;
    std::shared_ptr<Lockstep> group;  // null: alone
    size_t index = 0;                 // in the group
    std::string note;
  };
  void form_groups();  // under mutex_, once every case has joined or withdrawn

  std::vector<uint32_t> cases_;
  SolverOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable all_in_;
  std::map<uint32_t, Entry> entries_;
  bool formed_ = false;
};

}  // namespace pdsim
