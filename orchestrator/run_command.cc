// The orchestrator of one case: validate, launch the services, assign the case, drive the
// window handshake (WindowReport/WindowResult in, WindowCommand CONTINUE/STOP out), write the
// results as they come, stop the services. Every wait is sliced so that a dead child, a
// FAILED status or a lost peer ends the run at once with a message naming service and step.
#include "run_command.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <stdexcept>
#include <thread>

#include "adapters/sdk/registry.h"
#include "children.h"
#include "coupling/coupled_run.h"
#include "coupling/scenario_io.h"
#include "cosim/await.h"
#include "cosim/service_args.h"
#include "cosim/topics.h"
#include "dem/scene/scene_io.h"
#include "results_files.h"

namespace pdsim::orchestrator {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::atomic<int> g_signal{0};
void on_signal(int signal) { g_signal = signal; }

// An error that ends the run; `code` is the exit code.
struct RunFailed : std::runtime_error {
  RunFailed(const std::string& what, int exit_code) : std::runtime_error(what), code(exit_code) {}
  int code;
};

std::string make_run_id(const std::string& scenario_name) {
  std::string id;
  for (char c : scenario_name) id += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  std::random_device random;
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, "-%d-%08x", static_cast<int>(getpid()), random());
  return id + suffix;
}

class Orchestrator {
 public:
  Orchestrator(const Scenario& scenario, const RunOptions& options, const std::string& scenario_path)
      : scenario_(scenario),
        options_(options),
        scenario_path_(scenario_path),
        run_id_(make_run_id(scenario.name())),
        structure_service_(cosim::structure_service_name(scenario)),
        participant_(run_id_, cosim::kOrchestratorService),
        assignments_(participant_),
        commands_(participant_),
        status_(participant_),
        statuses_(participant_),
        setups_(participant_),
        results_(participant_),
        reports_(participant_) {}

  int run(ResultsFiles& files) {
    std::printf("run %s: scenario %s, results in %s\n", run_id_.c_str(), scenario_path_.c_str(), files.dir().c_str());
    status(wire::ServiceStatus::RUNNING, 0, "");
    launch();
    assign(cosim::kDemService, wire::PARTICLE_SOLVER);
    assign(structure_service_, wire::STRUCTURE);

    const cosim::CouplingSetup setup = await(setups_, cosim::kDemService, 0, 600s, "the particle solver's setup");
    std::unique_ptr<StructuralModel> model = create_structural_model(scenario_);
    const CouplingPlan plan = plan_coupling(scenario_, *model, setup.dem_time_step());
    summary_.set_scenario(scenario_.name());
    summary_.set_structure_model(structural_model_name(scenario_));
    summary_.set_scheme(scheme_name(plan.scheme));
    summary_.set_dem_steps_per_exchange(plan.dem_steps_per_exchange);
    summary_.set_exchange_interval(plan.interval);
    summary_.set_dem_time_step(setup.dem_time_step());
    summary_.set_particles(setup.particles());
    std::printf("%llu particles, dt %.4g s, %u DEM steps per exchange (%s), %llu exchanges per window, %u windows\n",
                static_cast<unsigned long long>(setup.particles()), setup.dem_time_step(), plan.dem_steps_per_exchange,
                scheme_name(plan.scheme).c_str(), static_cast<unsigned long long>(plan.exchanges_per_window), plan.windows);
    files.write_summary(summary_);

    // Both services read commands (the DEM only for STOP): a volatile command written before
    // they subscribed would reach no one.
    if (!commands_.wait_for_readers(2, 60s)) throw RunFailed("the services never subscribed to WindowCommand", 1);
    const Excitation excitation = model->excitation();
    for (uint32_t window = 0; window < plan.windows; ++window) {
      const uint64_t start = window * plan.exchanges_per_window;
      command(wire::WindowCommand::CONTINUE, start, window, excitation);
      const cosim::WindowResult result =
          await(results_, structure_service_, start + plan.exchanges_per_window, 3600s, "the end of window " + std::to_string(window));
      const WindowRecord& w = result.record();
      *summary_.add_window() = w;
      summary_.set_exchanges(result.header().step());
      files.add_window(w);
      files.write_summary(summary_);
      std::printf("window %2u  t %.4f-%.4f s  rms %.4g  amplitude %.4g  in %.4g J  damper %.4g J  residual %.2g J\n",
                  w.index(), w.t_start(), w.t_end(), w.response_rms(), w.response_amplitude(), w.energy_in(),
                  w.damper().total(), w.balance_residual());
      std::fflush(stdout);
    }
    command(wire::WindowCommand::STOP, plan.windows * plan.exchanges_per_window, plan.windows, excitation);
    const std::vector<std::string> signalled = children_.stop(10s);
    for (const std::string& s : signalled) std::fprintf(stderr, "pdsim: %s did not stop by itself; signalled\n", s.c_str());
    return 0;
  }

  void fail(ResultsFiles* files, const std::string& why) {
    children_.stop(0ms);
    try {
      status(wire::ServiceStatus::FAILED, summary_.exchanges(), why);
    } catch (const std::exception& e) {  // called from a handler: the run's failure comes first
      std::fprintf(stderr, "pdsim: could not publish the FAILED status: %s\n", e.what());
    }
    summary_.set_completed(false);
    summary_.set_stopped_because(why);
    if (files) files->write_summary(summary_);
  }
  void complete(ResultsFiles& files, double wall) {
    summary_.set_completed(true);
    summary_.set_wall_time(wall);
    files.write_summary(summary_);
    status(wire::ServiceStatus::DONE, summary_.exchanges(), "");
  }
  ScenarioSummary& summary() { return summary_; }

 private:
  void launch() {
    const std::string dir = Children::executable_dir();
    std::vector<std::string> common{"--run-id", run_id_, "--case", "0"};
    if (!options_.dds_config.empty()) {
      common.push_back("--dds-config");
      common.push_back(fs::absolute(options_.dds_config).string());
    }
    if (scenario_.services().dem().mode() == ServiceLaunch::LOCAL) {
      std::vector<std::string> args = common;
      args.insert(args.end(), {"--service", cosim::kDemService, "--backend", options_.backend});
      const Child& c = children_.start(cosim::kDemService, dir + "/pdsim-dem-serve", args);
      std::printf("started %s (pid %d)\n", c.service.c_str(), static_cast<int>(c.pid));
    }
    if (scenario_.services().structure().mode() == ServiceLaunch::LOCAL) {
      std::vector<std::string> args = common;
      args.insert(args.end(), {"--service", structure_service_});
      const Child& c = children_.start(structure_service_, dir + "/pdsim-adapter", args);
      std::printf("started %s (pid %d)\n", c.service.c_str(), static_cast<int>(c.pid));
    }
    std::fflush(stdout);
  }

  // The run's own state, for `pdsim monitor`: DONE or FAILED here ends the run for it.
  void status(wire::ServiceStatus::State state, uint64_t step, const std::string& message) {
    wire::ServiceStatus s;
    *s.mutable_header() = participant_.header(0, step);
    s.set_role(wire::ORCHESTRATOR);
    s.set_state(state);
    s.set_message(message);
    status_.write(s);
  }

  void assign(const std::string& service, wire::Role role) {
    wire::CaseAssignment a;
    *a.mutable_header() = participant_.header(0, 0);
    a.set_role(role);
    a.set_service(service);
    a.set_scene_path(scenario_path_);
    assignments_.write(a);
  }

  void command(wire::WindowCommand::Action action, uint64_t step, uint32_t window, const Excitation& e) {
    wire::WindowCommand c;
    *c.mutable_header() = participant_.header(0, step, window);
    c.set_action(action);
    c.set_amplitude(e.amplitude);
    c.set_frequency(e.frequency);
    commands_.write(c);
  }

  // Ends the run if a child died or a service reported FAILED (naming it and its step).
  void watch() {
    if (g_signal != 0) throw RunFailed("interrupted by signal " + std::to_string(g_signal.load()), 1);
    for (const wire::ServiceStatus& s : statuses_.take()) last_status_[s.header().sender()] = s;
    for (const auto& [service, s] : last_status_)
      if (s.state() == wire::ServiceStatus::FAILED) {
        const bool guard = s.message().rfind("guard:", 0) == 0;
        throw RunFailed(service + " failed at step " + std::to_string(s.header().step()) + ": " + s.message(), guard ? 3 : 1);
      }
    if (std::optional<Child> dead = children_.reap()) {
      std::string why = dead->service + " (pid " + std::to_string(dead->pid) + ") " + describe_exit(dead->status);
      const auto it = last_status_.find(dead->service);
      if (it != last_status_.end()) why += "; its last reported step: " + std::to_string(it->second.header().step());
      // The surviving peer sees the loss within a liveliness lease and says which step it was
      // waiting for: give it two leases to say so.
      const auto until = std::chrono::steady_clock::now() + 2 * transport::kLivelinessLease;
      while (std::chrono::steady_clock::now() < until) {
        for (const wire::ServiceStatus& s : statuses_.take()) last_status_[s.header().sender()] = s;
        for (const auto& [service, s] : last_status_)
          if (service != dead->service && s.state() == wire::ServiceStatus::FAILED)
            throw RunFailed(why + "; " + service + " at step " + std::to_string(s.header().step()) + ": " + s.message(), 1);
        statuses_.wait_until(std::chrono::steady_clock::now() + 50ms);
      }
      throw RunFailed(why, 1);
    }
  }

  template <class Msg>
  Msg await(transport::Reader<Msg>& reader, const std::string& peer, uint64_t step,
            std::chrono::seconds timeout, const std::string& what) {
    bool stopped = false;
    std::optional<Msg> m = cosim::await_step(reader, run_id_, peer, 0, step, timeout, [&] {
      watch();  // throws on a failure
      return stopped;
    });
    if (!m) throw RunFailed("stopped while waiting for " + what, 1);
    return *m;
  }

  Scenario scenario_;
  RunOptions options_;
  std::string scenario_path_;
  std::string run_id_;
  std::string structure_service_;
  transport::Participant participant_;
  transport::Writer<wire::CaseAssignment> assignments_;
  transport::Writer<wire::WindowCommand> commands_;
  transport::Writer<wire::ServiceStatus> status_;
  transport::Reader<wire::ServiceStatus> statuses_;
  transport::Reader<cosim::CouplingSetup> setups_;
  transport::Reader<cosim::WindowResult> results_;
  transport::Reader<wire::WindowReport> reports_;  // the protocol's report; the result carries more
  Children children_;
  std::map<std::string, wire::ServiceStatus> last_status_;
  ScenarioSummary summary_;
};

}  // namespace

int run_scenario(const RunOptions& options) {
  // Validation first: a bad scenario starts nothing.
  Scenario scenario;
  try {
    scenario = load_scenario_file(options.scenario_path);
    (void)parse_backend(options.backend);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  const std::string out = !options.out_dir.empty() ? options.out_dir
                          : !scenario.outputs().directory().empty() ? scenario.outputs().directory()
                                                                     : "runs/" + scenario.name();
  try {
    transport::configure_dds(options.dds_config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "--dds-config: %s\n", e.what());
    return 2;
  }
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_ptr<ResultsFiles> files;
  std::unique_ptr<Orchestrator> orchestrator;
  try {
    files = std::make_unique<ResultsFiles>(out);
    orchestrator = std::make_unique<Orchestrator>(scenario, options, fs::absolute(options.scenario_path).string());
    const int rc = orchestrator->run(*files);
    orchestrator->complete(*files, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::printf("done: %d windows in %.3g s wall; results in %s\n", orchestrator->summary().window_size(),
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), out.c_str());
    return rc;
  } catch (const RunFailed& e) {
    std::fprintf(stderr, "pdsim: run failed: %s\n", e.what());
    if (orchestrator) orchestrator->fail(files.get(), e.what());
    std::fprintf(stderr, "pdsim: %d finished windows kept in %s\n",
                 orchestrator ? orchestrator->summary().window_size() : 0, out.c_str());
    return e.code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdsim: run failed: %s\n", e.what());
    if (orchestrator) orchestrator->fail(files.get(), e.what());
    return 1;
  }
}

}  // namespace pdsim::orchestrator
