// The structure side over DDS. Start-up: Wrench(0) = the settled preload -> start ->
// Kinematics(0). Per step: the step handshake's structure half (coupling/step_handshake.h),
// each Kinematics(k+1) out, its Wrench(k+1) in. Window handshake: WindowCommand for the window
// starting at step k in; WindowResult + WindowReport at the window's end out.
#include "adapters/host/structure_service.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstring>
#include <fstream>
#include <memory>

#include "cosim/await.h"
#include "cosim/checkpoint_io.h"
#include "cosim/convert.h"
#include "cosim/service_checkpoints.h"
#include "cosim/telemetry.h"
#include "cosim/topics.h"
#include "cosim/window_ledger.h"
#include "coupling/coupled_run.h"
#include "coupling/scenario_io.h"
#include "coupling/step_handshake.h"
#include "coupling/structure_side.h"
#include "coupling/window_stats.h"
#include "structure/registry.h"

namespace pdsim::cosim {
namespace {

// The structure's topics of one case, opened once the case is assigned.
struct StructureTopics {
  StructureTopics(transport::Participant& p, uint32_t case_id)
      : setups(p, for_case(case_id)),
        wrenches(p, for_case(case_id)),
        kinematics(p),
        results(p),
        reports(p) {}
  transport::Reader<CouplingSetup> setups;
  transport::Reader<wire::Wrench> wrenches;
  transport::Writer<wire::Kinematics> kinematics;
  transport::Writer<WindowResult> results;
  transport::Writer<wire::WindowReport> reports;
};

class StructureService {
 public:
  explicit StructureService(const ServiceArgs& args) : base_(args, wire::STRUCTURE) {}

  int run() {
    base_.status(wire::ServiceStatus::STARTING, 0, "waiting for the case assignment");
    const wire::CaseAssignment assignment = base_.await_assignment();
    const Scenario scenario = in_results_dir(load_case_scenario(assignment.scene_path(), base_.args().case_id),
                                             assignment.results_dir());
    step_timeout_ = step_timeout(scenario);
    topics_ = std::make_unique<StructureTopics>(base_.participant(), base_.args().case_id);
    // Until its first exchange a service waits for the others' set-up (minutes at most): it
    // still stops at once when its orchestrator is gone.
    orchestrator_gone_ = base_.orchestrator_watch();
    set_up(scenario, await_startup(topics_->setups, 0));
    const uint32_t first_window = base_.args().restore.empty() ? start() : restore();
    open_conversation(first_window);
    for (uint32_t window = first_window;; ++window) {
      const wire::WindowCommand command = await_command(window == first_window);
      if (command.action() == wire::WindowCommand::STOP) break;
      run_window(command, window);
    }
    base_.status(wire::ServiceStatus::DONE, kin_.step, "stopped by the orchestrator");
    return 0;
  }

  ServiceBase& base() { return base_; }
  uint64_t last_step() const { return last_step_; }

 private:
  // The particle solver's message of `step` during the start-up (no step timeout yet).
  template <class Msg>
  Msg await_startup(transport::Reader<Msg>& reader, uint64_t step) {
    return *await_step(reader, base_.participant().run_id(), kDemService, base_.args().case_id,
                       step, kStartupTimeout, orchestrator_gone_);
  }

  void set_up(const Scenario& scenario, const CouplingSetup& setup) {
    std::unique_ptr<StructuralModel> model = create_structural_model(scenario);
    plan_ = plan_coupling(scenario, *model, setup.dem_time_step());
    bodies_ = scenario.scene().body_size();
    structure_ = std::make_unique<StructureSide>(std::move(model), bodies_, plan_.interval);
  }

  uint32_t start() {
    const WrenchSample preload = from_wire(await_startup(topics_->wrenches, 0), bodies_);
    kin_ = structure_->start(preload.mean);
    wrench_ = preload;
    return 0;
  }

  // The state at a window's first step s (written by write_checkpoint): the model,
  // Kinematics(s) and the wrench W(s) it advances with next. The DEM restores the same step and
  // sends W(s) again. Returns the window to run next.
  uint32_t restore() {
    const std::string path = checkpoint_path(base_.args().restore, base_.args().service);
    const StructureCheckpoint restored = read_structure_checkpoint(
        path, base_.args().service, structure_.get(), static_cast<size_t>(bodies_));
    kin_ = restored.kinematics;
    wrench_ = restored.wrench;
    progress_.dissipated_energy = restored.dissipated_energy;
    progress_.response_rms = restored.response_rms;
    const uint32_t first_window = restored.head.window;
    last_step_ = kin_.step;
    base_.status(wire::ServiceStatus::STARTING, kin_.step,
                 "restored window " + std::to_string(first_window) + " from " + path);
    const WrenchSample again = from_wire(await_startup(topics_->wrenches, kin_.step), bodies_);
    if (again.mean.size() != wrench_.mean.size() ||
        std::memcmp(again.mean.data(), wrench_.mean.data(),
                    wrench_.mean.size() * sizeof(BodyWrench)) != 0)
      throw BadFileError(path, "the particle solver's checkpoint of step " +
                                   std::to_string(kin_.step) +
                                   " does not match this one: checkpoints of different runs?");
    return first_window;
  }

  // The first Kinematics, then READY.
  void open_conversation(uint32_t first_window) {
    if (!topics_->kinematics.wait_for_readers(1, kStartupTimeout, base_.args().case_id))
      throw transport::TimeoutError("no particle solver subscribed to " +
                                    topics_->kinematics.topic_name());
    first_label_ = first_window > 0 ? first_window - 1 : 0;
    publish(kin_, first_label_);
    base_.status(wire::ServiceStatus::READY, kin_.step, "");
    telemetry_ = std::make_unique<TelemetryPublisher>(
        base_.participant(), base_.args().case_id, plan_.windows * plan_.exchanges_per_window, 1);
    first_sent_ = std::chrono::steady_clock::now();
  }

  // The command for the window starting at the current step. As the DEM repeats its first
  // Wrench: the first Kinematics may have gone out before this case's particle solver matched
  // the writer (another case's reader counts too). Repeat it every second while waiting for
  // the first command; the DEM drops the repeats.
  wire::WindowCommand await_command(bool first) {
    const auto repeat_first = [&] {
      orchestrator_gone_();
      if (std::chrono::steady_clock::now() - first_sent_ >= std::chrono::seconds(1)) {
        publish(kin_, first_label_);
        first_sent_ = std::chrono::steady_clock::now();
      }
      return false;
    };
    return *await_step(base_.commands(), base_.participant().run_id(), kOrchestratorService,
                       base_.args().case_id, kin_.step, kStartupTimeout,
                       first ? std::function<bool()>(repeat_first) : orchestrator_gone_);
  }

  // The window's statistics are computed as CoupledRun::run_window does, in the same order.
  void run_window(const wire::WindowCommand& command, uint32_t window) {
    // Before the window's excitation is set: the state a resumed run starts the window from.
    if (!command.checkpoint().empty()) write_checkpoint(command.checkpoint(), window);
    const Excitation current = structure_->model().excitation();
    if (command.amplitude() != current.amplitude || command.frequency() != current.frequency)
      structure_->model().set_excitation(command.amplitude(), command.frequency());
    base_.status(wire::ServiceStatus::RUNNING, kin_.step, "window " + std::to_string(window));
    progress_.force_amplitude = command.amplitude();
    WindowLedger ledger(structure_->model(), kin_.time);
    const uint64_t exchanges =
        command.exchanges() > 0 ? command.exchanges() : plan_.exchanges_per_window;
    for (uint64_t i = 0; i < exchanges; ++i) {
      KinematicsSample next = exchange(window);
      if (i == 0) ledger.set_particle_energy_start(wrench_.losses.initial_total());
      particles_now_ = wrench_.losses;
      ledger.add_exchange(next.time, structure_->model(), wrench_.losses);
      last_step_ = next.step;
      kin_ = std::move(next);
      telemetry_->offer(kin_.step, window, kin_.time, progress_);
    }
    publish_result(ledger, window);
  }

  // One step of the handshake: each Kinematics(k+1) out, the Wrench answering it in.
  KinematicsSample exchange(uint32_t window) {
    return structure_exchange(*structure_, kin_, &wrench_, [&](const KinematicsSample& trial) {
      publish(trial, window);
      orchestrator_gone_();
      return from_wire(*await_handshake(topics_->wrenches, base_.participant().run_id(),
                                        kDemService, base_.args().case_id, wrench_answering(trial),
                                        step_timeout_, orchestrator_gone_),
                       bodies_);
    });
  }

  void publish_result(const WindowLedger& ledger, uint32_t window) {
    WindowResult result;
    *result.mutable_header() =
        base_.participant().header(base_.args().case_id, kin_.step, window, kin_.time);
    *result.mutable_record() =
        ledger.finish(window, structure_->model(), kin_.time, particles_now_);
    topics_->results.write(result);
    topics_->reports.write(window_report(result));
    progress_.response_rms = result.record().response_rms();
    progress_.dissipated_energy += result.record().damper().total();
    telemetry_->publish(kin_.step, window, kin_.time, progress_);
  }

  void write_checkpoint(const std::string& prefix, uint32_t window) {
    write_structure_checkpoint(checkpoint_path(prefix, base_.args().service),
                               StructureCheckpoint{{base_.args().service, kin_.step, window},
                                                   kin_,
                                                   wrench_,
                                                   progress_.dissipated_energy,
                                                   progress_.response_rms},
                               *structure_);
  }

  void publish(const KinematicsSample& k, uint32_t window) {
    wire::Kinematics m;
    *m.mutable_header() = base_.participant().header(base_.args().case_id, k.step, window, k.time);
    to_wire(k, &m);
    topics_->kinematics.write(m);
  }

  ServiceBase base_;
  std::chrono::nanoseconds step_timeout_{};
  uint64_t last_step_ = 0;
  std::unique_ptr<StructureTopics> topics_;
  std::function<bool()> orchestrator_gone_;
  CouplingPlan plan_;
  int bodies_ = 0;
  std::unique_ptr<StructureSide> structure_;
  KinematicsSample kin_;        // step k
  WrenchSample wrench_;         // the Wrench(k) the structure advances with next
  TelemetryValues progress_;    // response and dissipation as of the last finished window
  EnergyLedger particles_now_;  // their energies at the last Wrench (its state fields)
  std::unique_ptr<TelemetryPublisher> telemetry_;
  uint32_t first_label_ = 0;  // the window the first Kinematics is labelled with
  std::chrono::steady_clock::time_point first_sent_;
};

}  // namespace

int serve_structure(const ServiceArgs& args) {
  StructureService service(args);
  try {
    return service.run();
  } catch (const std::exception& e) {
    const std::string what = e.what();
    const uint32_t code = failure_code(e);
    spdlog::error("{}: {}", args.service, what);
    service.base().status(wire::ServiceStatus::FAILED, service.last_step(), what, code);
    return static_cast<int>(code);
  }
}

}  // namespace pdsim::cosim
