// One case of a run over DDS: launch its particle solver and structure service (`--case k`),
// assign the case, drive the window handshake as the case driver decides (amplitude control,
// sweep), write the case's results as they come, stop the services. Several CaseRunners run at
// once in one orchestrator (one thread each), sharing its DDS participant; every reader takes
// only its own case.
#pragma once

#include <chrono>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include "children.h"
#include "control/case_list.h"
#include "cosim/topics.h"
#include "results_files.h"
#include "run_command.h"
#include "shared_particle_solver.h"
#include "scenario.pb.h"

namespace pdsim::orchestrator {

// An error that ends a case (or, before any case starts, the run); `code` is the exit code.
struct RunFailed : std::runtime_error {
  RunFailed(const std::string& what, int exit_code) : std::runtime_error(what), code(exit_code) {}
  int code;
};

// Set from the signal handler: every case stops at its next wait slice.
bool interrupted();
void note_interrupt(int signal);

// Where a resumed case starts (`pdsim run --resume`): the committed checkpoint of a window's
// first step and the case's summary as it was then (the windows before it).
struct CaseResume {
  std::string prefix;      // <case dir>/checkpoints/wNNNNN
  ScenarioSummary summary;
};

// <case dir>/checkpoints/wNNNNN: the checkpoint of window `window`'s first step.
std::string checkpoint_prefix(const std::string& case_dir, uint32_t window);
// Whether `name` is one of pdsim's checkpoint files, wNNNNN.<service>.ckpt, or the aside file
// of one (NAME.part<pid>); `window` gets NNNNN. Clean-up removes only files of such names.
bool is_checkpoint_name(const std::string& name, uint32_t* window);
// The orchestrator's own file of a checkpoint, written once both services' files exist: a
// checkpoint counts only with it (run_command.cc reads it back).
inline constexpr const char* kCheckpointCommit = "orchestrator";

struct CaseContext {
  const RunOptions* options = nullptr;
  std::string scenario_path;  // absolute: what the services load
  std::string run_id;
  std::string dir;            // the case's results directory
  bool tag_lines = false;     // prefix console lines with the case (several at once)
  std::optional<CaseResume> resume;  // set: continue from this checkpoint
  int device = -1;              // placement: the device of this case's particle solver (-1: none)
  std::string visible_devices;  // and the CUDA_VISIBLE_DEVICES it gets for it
  const transport::RunSecret* secret = nullptr;  // the run's: handed to each service it launches
  // Set: the case's particle solver is this process, shared with the other cases of its batch.
  std::shared_ptr<SharedParticleSolver> shared_dem;
};

// The run's writers, shared by its cases for the whole run: a writer deleted when its case ends
// would look, to the other cases' services, like the orchestrator losing liveliness.
struct RunWriters {
  explicit RunWriters(transport::Participant& p) : assignments(p), commands(p) {}
  transport::Writer<wire::CaseAssignment> assignments;
  transport::Writer<wire::WindowCommand> commands;
  // Writer::write serialises into the writer's one buffer: cases write from their own threads.
  std::mutex write_mutex;
};

class CaseRunner {
 public:
  CaseRunner(const Scenario& case_scenario, const CaseSpec& spec, const CaseContext& context,
             transport::Participant& participant, RunWriters& writers);
  // Runs the case to its end; throws RunFailed (the services are stopped, the summary says why).
  void run();
  void fail(const std::string& why);
  // The case's record as summary.json has it: the windows and results, the wall time so far and
  // where the particle solver ran.
  ScenarioSummary summary() const;

 private:
  void launch();
  void launch_particle_solver(const std::vector<std::string>& common);
  // Starts one service in `children` with the run's secret on an inherited pipe (--secret-fd).
  const Child& start_service(Children& children, const std::string& service, const std::string& program,
                             std::vector<std::string> args,
                             const std::vector<std::pair<std::string, std::string>>& env = {});
  [[noreturn]] void fail_for_exit(const Child& dead);
  void assign(const std::string& service, wire::Role role);
  void command(wire::WindowCommand::Action action, uint64_t step, uint32_t window, const WindowRequest& r,
               const std::string& checkpoint = "");
  // Starts window `window` at `step`: the command, with a checkpoint when one is due, then
  // (checkpoint) waits for both services' files and commits it with the summary so far.
  // `so_far`: the summary the checkpoint commits (the windows before this one).
  void start_window(uint32_t window, uint64_t step, const WindowRequest& request, const ScenarioSummary& so_far);
  bool checkpoints_enabled() const;
  void remove_checkpoints_except(uint32_t keep) const;
  void remove_checkpoints() const;
  void record_pending();
  void watch();
  void throw_if_failed(const std::string& context) const;
  void repeat_command();
  // The particle solver's CouplingSetup, within services.dem.wait_timeout.
  cosim::CouplingSetup await_setup();
  // The structure service's READY, within services.structure.wait_timeout.
  void await_ready(const std::string& service);
  template <class Msg>
  Msg await(transport::Reader<Msg>& reader, const std::string& peer, uint64_t step,
            std::chrono::seconds timeout, const std::string& what);
  void say(const std::string& line) const;
  void record_setup(const cosim::CouplingSetup& setup);
  void write_summary();  // with the wall time so far

  Scenario scenario_;
  CaseSpec spec_;
  CaseContext context_;
  std::string structure_service_;
  transport::Participant& participant_;
  transport::Writer<wire::CaseAssignment>& assignments_;
  transport::Writer<wire::WindowCommand>& commands_;
  std::mutex& write_mutex_;  // RunWriters'; held for each write
  std::optional<wire::WindowCommand> last_command_;  // repeated until its window's result
  std::chrono::steady_clock::time_point last_sent_{};
  transport::Reader<wire::ServiceStatus> statuses_;
  transport::Reader<cosim::CouplingSetup> setups_;
  transport::Reader<cosim::WindowResult> results_;
  Children children_;
  std::map<std::string, wire::ServiceStatus> last_status_;
  ResultsFiles files_;
  uint32_t checkpoint_every_ = 1;
  std::optional<uint32_t> committed_;  // the window of the last checkpoint committed (or resumed from)
  std::chrono::steady_clock::time_point started_ = std::chrono::steady_clock::now();
  // The windows and results: what a checkpoint commits and a resume replays, so it holds
  // nothing that differs between the run and its resumption (wall time, devices)...
  ScenarioSummary summary_;
  // The summary with a window that finished but is not in the files yet (its successor's
  // checkpoint is being taken); record_pending() makes it summary_.
  std::optional<ScenarioSummary> pending_;
  // ...which are here: device and dem_* fields only, merged into summary().
  ScenarioSummary placement_;
};

}  // namespace pdsim::orchestrator
