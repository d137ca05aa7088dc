// The DEM side of the co-simulation over DDS (docs/cosim.md):
//   CouplingSetup (dt) -> settle -> Wrench(0) = settled preload -> Kinematics(0) -> start;
//   then per step the step handshake's particle half (coupling/step_handshake.h), which
//   CoupledRun drives too, so the numbers match: Kinematics(k+1) -> advance [t_k, t_k+1] ->
//   Wrench(k+1); a structure that iterates with the particles then sends Kinematics(k+1, n) ->
//   the interval again -> Wrench(k+1, n).
#include "dem/serve/dem_service.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>

#include "cosim/await.h"
#include "cosim/checkpoint_io.h"
#include "cosim/convert.h"
#include "cosim/service_checkpoints.h"
#include "cosim/telemetry.h"
#include "cosim/topics.h"
#include "coupling/coupled_run.h"
#include "coupling/dem_side.h"
#include "coupling/scenario_io.h"
#include "coupling/step_handshake.h"
#include "dem/core/batch_host.h"
#include "dem/core/format.h"
#include "dem/core/ledger_check.h"
#include "dem/core/precision_check.h"
#include "dem/core/settling.h"
#include "dem/core/solver.h"
#include "structure/registry.h"

namespace pdsim::cosim {
namespace {

// Where the solver runs, for the orchestrator's records: the backend, the CUDA_VISIBLE_DEVICES
// placement gave this process, and the card (CUDA only).
void describe_device(const std::string& backend, CouplingSetup* setup) {
  setup->set_backend(backend);
  const char* visible = std::getenv("CUDA_VISIBLE_DEVICES");
  setup->set_visible_devices(visible ? visible : "");
  std::string card;
  if (backend == "cuda" && cuda_device_present(&card)) setup->set_card(card);
}

// What cases must share to advance together in one batch (BatchHost): the time step, the
// exchange interval, the settling's length and the precision; or, empty, why this case cannot:
// `why` gets it.
std::string lockstep(const Scenario& scenario, const SceneSetup& setup, const CouplingPlan& plan,
                     const StructuralModel& model, bool restoring, std::string* why) {
  if (restoring) *why = "it resumes from a checkpoint, on a clock of its own";
  else if (model.iterates_with_particles()) *why = "its structure repeats each interval with it (a restore each time)";
  else if (setup.particles.empty()) *why = "it has no grains";
  for (const ParticleSet& s : scenario.scene().particles())
    if (why->empty() && s.packing().settle() && !(s.packing().settle_time() > 0))
      *why = "it settles until its bed is still (no packing.settle_time), each case to its own moment";
  if (!why->empty()) return "";
  return strf("dt %.17g s, exchange %.17g s, settling %.17g s, %s", setup.time_step.dt, plan.interval,
              settling_time_limit(scenario.scene()), Precision_Name(scenario.scene().precision()).c_str());
}

// The particle solver's topics of one case.
struct DemTopics {
  DemTopics(transport::Participant& p, uint32_t case_id)
      : setups(p), wrenches(p), kinematics(p, for_case(case_id)) {}
  transport::Writer<CouplingSetup> setups;
  transport::Writer<wire::Wrench> wrenches;
  transport::Reader<wire::Kinematics> kinematics;
};

class DemService {
 public:
  DemService(const ServiceArgs& args, BatchHost* host) : base_(args, wire::PARTICLE_SOLVER), host_(host) {}

  int run() {
    base_.status(wire::ServiceStatus::STARTING, 0, "waiting for the case assignment");
    const wire::CaseAssignment assignment = base_.await_assignment();
    const Scenario scenario = load_case_scenario(assignment.scene_path(), base_.args().case_id);
    structure_peer_ = structure_service_name(scenario);
    step_timeout_ = step_timeout(scenario);
    set_up(scenario);
    // A service whose orchestrator vanished (kill -9) stops at the next exchange, or the next
    // chunk of its settling, instead of running on as an orphan.
    orchestrator_gone_ = base_.orchestrator_watch();
    const bool restoring = !base_.args().restore.empty();
    double energy = 0;  // the particles' energy at the starting step (restored)
    const WrenchSample first = restoring ? restore(&energy) : settle(scenario);
    const KinematicsSample kin = open_conversation(first);
    if (restoring)
      particles_->resume(kin, first, energy);
    else
      particles_->start(kin, first);
    last_step_ = first.step;
    window_start_ = first.step;
    for (;;) {
      if (particles_->step() == window_start_ && !take_command()) return done(particles_->step());
      orchestrator_gone_();
      step();
    }
  }

  ServiceBase& base() { return base_; }
  uint64_t last_step() const { return last_step_; }
  // What the failure interrupted, for its message: the settling has steps but no coupling step.
  std::string doing() const {
    return settling_ ? "while settling the packing, before the coupling: " : "";
  }

 private:
  // The solver, the plan, the topics, CouplingSetup out, the handshake's particle half.
  void set_up(const Scenario& scenario) {
    SolverOptions options;
    options.backend = parse_backend(base_.args().backend);
    auto setup = std::make_shared<const SceneSetup>(scenario.scene());
    const std::unique_ptr<StructuralModel> model = create_structural_model(scenario);
    plan_ = plan_coupling(scenario, *model, setup->time_step.dt);
    const uint32_t case_id = base_.args().case_id;
    std::string alone_because;
    const std::string in_step =
        host_ ? lockstep(scenario, *setup, plan_, *model, !base_.args().restore.empty(), &alone_because) : "";
    solver_ = host_ ? host_->join(case_id, setup, in_step, alone_because) : ParticleSolver::create(setup, options);
    // Which backend and device this case landed on (device placement, docs/cosim.md "Devices").
    spdlog::info("{} case {}: backend {}{}", base_.args().service, case_id,
                 backend_description(solver_->backend_name(), options.backend),
                 host_ ? "; " + host_->describe(case_id) : std::string());
    bodies_ = scenario.scene().body_size();
    topics_ = std::make_unique<DemTopics>(base_.participant(), base_.args().case_id);
    telemetry_ = std::make_unique<TelemetryPublisher>(base_.participant(), base_.args().case_id,
                                                      plan_.windows * plan_.exchanges_per_window,
                                                      plan_.dem_steps_per_exchange);
    publish_setup();
    dem_ = std::make_unique<DemSide>(*solver_, plan_.interval);
    if (scenario.structure().has_prescribed())
      dem_->follow_scene_motion(scenario.scene());  // as CoupledRun
    // A structure that iterates with the particles (MBDyn TIGHT; SERIAL, as validated) sends
    // each step's iterates: the DEM keeps its state at t_k in memory and repeats the interval.
    particles_ =
        std::make_unique<DemHandshake>(*dem_, plan_.scheme, model->iterates_with_particles(), true);
  }

  void publish_setup() {
    CouplingSetup setup;
    *setup.mutable_header() = base_.participant().header(base_.args().case_id, 0);
    setup.set_dem_time_step(solver_->dt());
    setup.set_particles(solver_->particle_count());
    describe_device(solver_->backend_name(), &setup);
    setup.set_precision_warning(precision_warning(*solver_));
    if (!setup.precision_warning().empty()) spdlog::warn("{}", setup.precision_warning());
    topics_->setups.write(setup);
  }

  // Wrench(s) of the restored step s; checked whole before the solver takes it
  // (cosim/service_checkpoints.h).
  WrenchSample restore(double* energy) {
    const std::string path = checkpoint_path(base_.args().restore, base_.args().service);
    const DemCheckpoint restored =
        read_dem_checkpoint(path, base_.args().service, dem_.get(), static_cast<size_t>(bodies_));
    *energy = restored.energy;
    base_.status(wire::ServiceStatus::RUNNING, restored.head.step, "restored from " + path);
    return restored.wrench;
  }

  // Wrench(0): the settled preload.
  WrenchSample settle(const Scenario& scenario) {
    base_.status(wire::ServiceStatus::RUNNING, 0, "settling the packing");
    settling_ = true;
    WrenchSample first;
    first.mean = dem_->settle(scenario.scene(), [this] { base_.throw_if_orchestrator_gone(); });
    settling_ = false;
    first.end = first.mean;
    return first;
  }

  // Wrench(s) out, the structure's Kinematics(s) in. This writer matched the structure's
  // reader; the reader may not have matched this writer yet (discovery runs on each side), and
  // step messages are volatile. Repeat the first Wrench every second until its Kinematics comes
  // (the structure takes one Wrench per step and drops the repeats).
  KinematicsSample open_conversation(const WrenchSample& first) {
    if (!topics_->wrenches.wait_for_readers(1, kStartupTimeout, base_.args().case_id))
      throw transport::TimeoutError("no structure subscribed to " + topics_->wrenches.topic_name());
    publish(first);
    auto sent = std::chrono::steady_clock::now();
    const auto repeat_first = [&] {
      orchestrator_gone_();
      if (std::chrono::steady_clock::now() - sent >= std::chrono::seconds(1)) {
        publish(first);
        sent = std::chrono::steady_clock::now();
      }
      return false;
    };
    return from_wire(*await_step(topics_->kinematics, base_.participant().run_id(), structure_peer_,
                                 base_.args().case_id, first.step, kStartupTimeout, repeat_first),
                     bodies_);
  }

  // Window starts: the DEM takes each WindowCommand (its length gives the next start) and,
  // when it asks for one, writes its checkpoint at exactly the step the structure does, before
  // stepping on. In SERIAL the structure's Kinematics(s+1) follows the command anyway; in
  // PARALLEL waiting for it costs one orchestrator round trip per window. False: STOP.
  bool take_command() {
    const uint64_t k = particles_->step();
    std::optional<wire::WindowCommand> command =
        early_command_
            ? std::move(early_command_)
            : await_step(base_.commands(), base_.participant().run_id(), kOrchestratorService,
                         base_.args().case_id, k, kStartupTimeout, orchestrator_gone_);
    early_command_.reset();
    if (command->action() == wire::WindowCommand::STOP) return false;
    window_start_ =
        k + (command->exchanges() > 0 ? command->exchanges() : plan_.exchanges_per_window);
    if (!command->checkpoint().empty())
      write_dem_checkpoint(checkpoint_path(command->checkpoint(), base_.args().service),
                           DemCheckpoint{{base_.args().service, k, command->header().window()},
                                         particles_->last_wrench(),
                                         particles_->energy()},
                           *dem_);
    return true;
  }

  // One step of the handshake: the Kinematics it needs in (if any), Wrench(k+1) out, then the
  // structure's iterates of the step, if it iterates.
  void step() {
    const std::optional<Awaited> awaited = particles_->awaited();
    publish(awaited ? *particles_->take(from_wire(
                          *await_kinematics(*awaited, step_timeout_, orchestrator_gone_), bodies_))
                    : particles_->run());
    if (particles_->iterating()) serve_repeats();
    particles_->finish_step();  // a STOP ended the iterates: the last one stands
    const WrenchSample& w = particles_->last_wrench();
    last_step_ = w.step;
    // The DEM knows neither response nor force: only its rate and the damper's dissipation.
    if (w.step == window_start_ || telemetry_->due())
      telemetry_->publish(w.step, static_cast<uint32_t>(w.step / plan_.exchanges_per_window),
                          w.time, TelemetryValues{0, 0, total_dissipation(dem_->ledger())});
    if (w.step % 64 == 0) base_.status(wire::ServiceStatus::RUNNING, w.step, "");  // progress
  }

  // After Wrench(k+1): the structure's next iterate of step k+1 (the interval again from t_k)
  // or its Kinematics(k+2), which accepts the last iterate and is kept for the next step. At a
  // window's end the window's command may come first (it is kept too); a STOP there means no
  // Kinematics(k+2) will come.
  void serve_repeats() {
    const uint64_t end = particles_->step() + 1;
    const bool window_end = end == window_start_;
    const uint32_t case_id = base_.args().case_id;
    const auto stopped = [&] {
      orchestrator_gone_();
      if (window_end && !early_command_)
        early_command_ = base_.commands().wait_for(
            [&](const wire::WindowCommand& c) {
              return c.header().case_id() == case_id &&
                     c.header().sender() == kOrchestratorService && c.header().step() == end;
            },
            std::chrono::nanoseconds::zero());
      return early_command_ && early_command_->action() == wire::WindowCommand::STOP;
    };
    while (particles_->iterating()) {
      const std::optional<wire::Kinematics> m = await_kinematics(
          *particles_->awaited(), window_end ? kStartupTimeout : step_timeout_, stopped);
      if (!m) return;
      if (const std::optional<WrenchSample> again = particles_->take(from_wire(*m, bodies_)))
        publish(*again);
    }
  }

  std::optional<wire::Kinematics> await_kinematics(const Awaited& awaited,
                                                   std::chrono::nanoseconds timeout,
                                                   const std::function<bool()>& stop) {
    return await_handshake(topics_->kinematics, base_.participant().run_id(), structure_peer_,
                           base_.args().case_id, awaited, timeout, stop);
  }

  void publish(const WrenchSample& w) {
    wire::Wrench m;
    *m.mutable_header() = base_.participant().header(base_.args().case_id, w.step, 0, w.time);
    to_wire(w, &m);
    topics_->wrenches.write(m);
  }

  int done(uint64_t step) {
    base_.status(wire::ServiceStatus::DONE, step, "stopped by the orchestrator");
    return 0;
  }

  ServiceBase base_;
  BatchHost* host_;
  std::string structure_peer_;
  std::chrono::nanoseconds step_timeout_{};
  uint64_t last_step_ = 0;
  bool settling_ = false;
  std::unique_ptr<ParticleSolver> solver_;
  CouplingPlan plan_;
  int bodies_ = 0;
  std::unique_ptr<DemTopics> topics_;
  std::unique_ptr<TelemetryPublisher> telemetry_;
  std::unique_ptr<DemSide> dem_;
  std::unique_ptr<DemHandshake> particles_;  // the step handshake's particle half
  std::function<bool()> orchestrator_gone_;
  uint64_t window_start_ = 0;                         // the next window's first step
  std::optional<wire::WindowCommand> early_command_;  // repeats: a command taken while waiting for it
};

}  // namespace

int serve_dem(const ServiceArgs& args, BatchHost* host) {
  // However this case ends, the process' other cases stop waiting for it to join their batch.
  struct Withdraw {
    BatchHost* host;
    uint32_t case_id;
    ~Withdraw() {
      if (host) host->withdraw(case_id);
    }
  } withdraw{host, args.case_id};
  DemService service(args, host);
  try {
    return service.run();
  } catch (const GuardError& e) {
    const std::string what = service.doing() + e.what();
    service.base().status(wire::ServiceStatus::FAILED, service.last_step(), "guard: " + what, 3);
    spdlog::error("{}: guard: {}", args.service, what);
    return 3;
  } catch (const std::exception& e) {
    const std::string what = service.doing() + e.what();
    const uint32_t code = failure_code(e);
    spdlog::error("{}: {}", args.service, what);
    service.base().status(wire::ServiceStatus::FAILED, service.last_step(), what, code);
    return static_cast<int>(code);
  }
}

}  // namespace pdsim::cosim
