#include "case_runner.h"

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "adapters/sdk/registry.h"
#include "control/case_driver.h"
#include "control/case_results.h"
#include "coupling/coupled_run.h"
#include "cosim/await.h"
#include "cosim/checkpoint_io.h"
#include "cosim/service_args.h"

namespace pdsim::orchestrator {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// How long a child's exit waits for the FAILED status it may have sent just before.
constexpr auto kExitReportGrace = 300ms;

std::atomic<int> g_signal{0};
std::mutex g_console;

transport::ReaderOptions only(uint32_t case_id) {
  transport::ReaderOptions o;
  o.case_id = case_id;
  return o;
}

}  // namespace

bool interrupted() { return g_signal != 0; }
void note_interrupt(int signal) { g_signal = signal; }

CaseRunner::CaseRunner(const Scenario& case_scenario, const CaseSpec& spec, const CaseContext& context,
                       transport::Participant& participant, RunWriters& writers)
    : scenario_(case_scenario),
      spec_(spec),
      context_(context),
      structure_service_(cosim::structure_service_name(case_scenario)),
      participant_(participant),
      assignments_(writers.assignments),
      commands_(writers.commands),
      write_mutex_(writers.write_mutex),
      statuses_(participant, only(spec.index)),
      setups_(participant, only(spec.index)),
      results_(participant, only(spec.index)),
      files_(context.dir) {
  checkpoint_every_ = std::max(1u, case_scenario.control().checkpoint_every());
  // A fresh case starts without checkpoints (an old run's in this directory would not match).
  // A resumed one keeps only the checkpoint it starts from: a file of a later window left by
  // the interrupted run would otherwise pass for one the new services wrote.
  if (!context.resume) {
    std::error_code ec;
    fs::remove_all(fs::path(context.dir) / "checkpoints", ec);
  } else {
    remove_checkpoints_except(static_cast<uint32_t>(context.resume->summary.window_size()));
  }
  summary_.set_case_label(spec.label);
  summary_.set_case_index(spec.index);
  if (context.device >= 0) placement_.set_device(context.device);
}

ScenarioSummary CaseRunner::summary() const {
  ScenarioSummary s = summary_;
  s.MergeFrom(placement_);
  s.set_wall_time(std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count());
  return s;
}

void CaseRunner::write_summary() { files_.write_summary(summary()); }

// Where the particle solver says it runs: the run's records of the placement; and its start-up
// warning that float does not resolve the scene, said once and kept in the summary.
void CaseRunner::record_setup(const cosim::CouplingSetup& setup) {
  placement_.set_dem_backend(setup.backend());
  placement_.set_dem_visible_devices(setup.visible_devices());
  placement_.set_dem_card(setup.card());
  placement_.set_precision_warning(setup.precision_warning());
  if (!setup.precision_warning().empty()) say("warning: " + setup.precision_warning());
}

void CaseRunner::say(const std::string& line) const {
  const std::lock_guard<std::mutex> lock(g_console);
  std::printf("%s%s\n", context_.tag_lines ? ("[case " + std::to_string(spec_.index) + "] ").c_str() : "", line.c_str());
  std::fflush(stdout);
}

void CaseRunner::run() {
  launch();
  assign(cosim::kDemService, wire::PARTICLE_SOLVER);
  assign(structure_service_, wire::STRUCTURE);
  const cosim::CouplingSetup setup = await(setups_, cosim::kDemService, 0, 600s, "the particle solver's setup");
  record_setup(setup);
  std::unique_ptr<StructuralModel> model = create_structural_model(scenario_);
  const CouplingPlan plan = plan_coupling(scenario_, *model, setup.dem_time_step());
  summary_.set_scenario(scenario_.name());
  summary_.set_structure_model(structural_model_name(scenario_));
  summary_.set_scheme(scheme_name(plan.scheme));
  summary_.set_dem_steps_per_exchange(plan.dem_steps_per_exchange);
  summary_.set_exchange_interval(plan.interval);
  summary_.set_dem_time_step(setup.dem_time_step());
  summary_.set_particles(setup.particles());
  char line[512];
  std::snprintf(line, sizeof line, "%s: %llu particles, dt %.4g s, %u DEM steps per exchange (%s), %llu exchanges per window%s",
                spec_.label.c_str(), static_cast<unsigned long long>(setup.particles()), setup.dem_time_step(),
                plan.dem_steps_per_exchange, scheme_name(plan.scheme).c_str(),
                static_cast<unsigned long long>(plan.exchanges_per_window),
                scenario_.control().has_amplitude_control() || scenario_.control().has_sweep()
                    ? " (first frequency)" : (", " + std::to_string(plan.windows) + " windows").c_str());
  say(line);
  write_summary();

  // Both services read commands (the DEM for each window's length, its checkpoint and STOP):
  // a volatile command written before they subscribed would reach no one. The writer is the
  // run's: count this case's readers only, since the other cases' come and go meanwhile.
  await_ready(structure_service_);
  if (!commands_.wait_for_readers(2, 60s, spec_.index))
    throw RunFailed("the services never subscribed to WindowCommand", 1);
  CaseDriver driver(case_settings(scenario_, *model, plan.interval, plan.windows));
  const std::string excitation_unit = model->excitation().unit, output_unit = model->outputs().at(0).unit;
  uint64_t step = 0;
  uint32_t window = 0;
  if (context_.resume) {
    // The windows before the checkpoint: their rows again, and the driver replayed through
    // them (deterministic), which must give back the controller state the summary recorded.
    const ScenarioSummary& before = context_.resume->summary;
    if (before.dem_steps_per_exchange() != plan.dem_steps_per_exchange || before.exchange_interval() != plan.interval)
      throw RunFailed("resume: the checkpoint was made with another coupling plan (" +
                      std::to_string(before.dem_steps_per_exchange()) + " DEM steps per exchange, now " +
                      std::to_string(plan.dem_steps_per_exchange) + ")", 2);
    for (const WindowRecord& w : before.window()) {
      driver.record(w);
      files_.add_window(w);
    }
    ScenarioSummary replayed = summary_;
    *replayed.mutable_window() = before.window();
    replayed.set_exchanges(before.exchanges());
    record_case_results(driver, spec_, excitation_unit, output_unit, &replayed);
    if (replayed.SerializeAsString() != before.SerializeAsString())
      throw RunFailed("resume: replaying the " + std::to_string(before.window_size()) +
                      " recorded windows does not give the controller state of the checkpoint", 1);
    summary_ = replayed;
    step = before.exchanges();
    window = static_cast<uint32_t>(before.window_size());
    write_summary();
    say("resumed at window " + std::to_string(window) + " (step " + std::to_string(step) + ") from " + context_.resume->prefix);
  }
  if (!driver.done()) start_window(window, step, driver.next());
  while (!driver.done()) {
    const WindowRequest request = driver.next();
    const cosim::WindowResult result =
        await(results_, structure_service_, step + request.exchanges, 3600s, "the end of window " + std::to_string(window));
    const WindowRecord& w = result.record();
    driver.record(w);
    *summary_.add_window() = w;
    summary_.set_exchanges(result.header().step());
    record_case_results(driver, spec_, excitation_unit, output_unit, &summary_);
    step += request.exchanges;
    ++window;
    // The next window (and its checkpoint, committed with this window's record) before this
    // window's files: a window in summary.json always has the checkpoint after it.
    if (!driver.done()) start_window(window, step, driver.next());
    files_.add_window(w);
    write_summary();
    std::snprintf(line, sizeof line, "window %2u  t %.4f-%.4f s  f %.4g Hz  excitation %.4g %s  rms %.5g  in %.4g J  damper %.4g J  residual %.2g J%s",
                  w.index(), w.t_start(), w.t_end(), w.frequency(), w.excitation_amplitude(), excitation_unit.c_str(),
                  w.response_rms(), w.energy_in(), w.damper().total(), w.balance_residual(),
                  summary_.control_size() > 0 && summary_.control(summary_.control_size() - 1).action() == "ACCEPT" ? "  accepted" : "");
    say(line);
  }
  command(wire::WindowCommand::STOP, step, window, WindowRequest{});
  for (const std::string& s : children_.stop(10s)) say(s + " did not stop by itself; signalled");
  for (int i = 0; i < summary_.point_size(); ++i) say(point_line(summary_.point(i), static_cast<size_t>(i)));
  if (!summary_.ledger_warning().empty()) say("warning: " + summary_.ledger_warning());
  // The case has ended (as it would again): its checkpoints are of no more use.
  std::error_code ec;
  fs::remove_all(fs::path(context_.dir) / "checkpoints", ec);
  if (!driver.failure().empty()) {
    summary_.set_completed(false);
    write_summary();
    throw RunFailed("amplitude control: " + driver.failure(), 1);
  }
  summary_.set_completed(true);
  write_summary();
}

void CaseRunner::fail(const std::string& why) {
  children_.stop(0ms);
  summary_.set_completed(false);
  summary_.set_stopped_because(why);
  write_summary();
}

void CaseRunner::launch() {
  const std::string dir = Children::executable_dir();
  std::vector<std::string> common{"--run-id", context_.run_id, "--case", std::to_string(spec_.index)};
  if (!context_.options->dds_config.empty()) {
    common.push_back("--dds-config");
    common.push_back(fs::absolute(context_.options->dds_config).string());
  }
  if (scenario_.services().dem().mode() == ServiceLaunch::LOCAL) {
    std::vector<std::string> args = common;
    args.insert(args.end(), {"--service", cosim::kDemService, "--backend", context_.options->backend});
    if (context_.resume) args.insert(args.end(), {"--restore", context_.resume->prefix});
    std::vector<std::pair<std::string, std::string>> env;
    if (context_.device >= 0) env.emplace_back("CUDA_VISIBLE_DEVICES", context_.visible_devices);
    const Child& c = children_.start(cosim::kDemService, dir + "/pdsim-dem-serve", args, env);
    say("started " + c.service + " (pid " + std::to_string(c.pid) + ")" +
        (context_.device >= 0 ? " on device " + std::to_string(context_.device) + " (CUDA_VISIBLE_DEVICES=" +
                                    context_.visible_devices + ")"
                              : ""));
  }
  if (scenario_.services().structure().mode() == ServiceLaunch::LOCAL) {
    std::vector<std::string> args = common;
    args.insert(args.end(), {"--service", structure_service_});
    if (context_.resume) args.insert(args.end(), {"--restore", context_.resume->prefix});
    const Child& c = children_.start(structure_service_, dir + "/pdsim-adapter", args);
    say("started " + c.service + " (pid " + std::to_string(c.pid) + ")");
  }
}

void CaseRunner::assign(const std::string& service, wire::Role role) {
  wire::CaseAssignment a;
  *a.mutable_header() = participant_.header(spec_.index, 0);
  a.set_role(role);
  a.set_service(service);
  a.set_scene_path(context_.scenario_path);
  a.set_results_dir(context_.dir);
  const std::lock_guard<std::mutex> lock(write_mutex_);
  assignments_.write(a);
}

void CaseRunner::command(wire::WindowCommand::Action action, uint64_t step, uint32_t window, const WindowRequest& r,
                         const std::string& checkpoint) {
  wire::WindowCommand c;
  *c.mutable_header() = participant_.header(spec_.index, step, window);
  c.set_action(action);
  c.set_amplitude(r.amplitude);
  c.set_frequency(r.frequency);
  c.set_exchanges(r.exchanges);
  c.set_checkpoint(checkpoint);
  const std::lock_guard<std::mutex> lock(write_mutex_);
  commands_.write(c);
  last_command_ = c;
  last_sent_ = std::chrono::steady_clock::now();
}

// Commands are volatile: one written in the instant before this case's services matched the
// (shared) writer reaches neither. Until the window's result arrives the command is written
// again every second; the services take one command per step and drop the repeats.
void CaseRunner::repeat_command() {
  if (!last_command_ || last_command_->action() != wire::WindowCommand::CONTINUE) return;
  if (std::chrono::steady_clock::now() - last_sent_ < 1s) return;
  const std::lock_guard<std::mutex> lock(write_mutex_);
  commands_.write(*last_command_);
  last_sent_ = std::chrono::steady_clock::now();
}

// Checkpoints need both services' files on this host: only for services this run launched.
bool CaseRunner::checkpoints_enabled() const {
  return scenario_.services().dem().mode() == ServiceLaunch::LOCAL &&
         scenario_.services().structure().mode() == ServiceLaunch::LOCAL;
}

void CaseRunner::start_window(uint32_t window, uint64_t step, const WindowRequest& request) {
  const bool resumed_here = context_.resume && window == static_cast<uint32_t>(context_.resume->summary.window_size());
  if (!checkpoints_enabled() || window % checkpoint_every_ != 0 || resumed_here) {
    command(wire::WindowCommand::CONTINUE, step, window, request);
    return;
  }
  const std::string prefix = checkpoint_prefix(context_.dir, window);
  command(wire::WindowCommand::CONTINUE, step, window, request, prefix);
  // Each service writes its file aside and renames it: a file of that name is whole. The
  // commit (the summary so far) is what makes the checkpoint count for --resume.
  const std::string files[] = {cosim::checkpoint_path(prefix, cosim::kDemService),
                               cosim::checkpoint_path(prefix, structure_service_)};
  const auto until = std::chrono::steady_clock::now() + cosim::kStartupTimeout;
  for (;;) {
    watch();  // throws when a service died or failed
    bool all = true;
    for (const std::string& f : files) all = all && fs::exists(f);
    if (all) break;
    if (std::chrono::steady_clock::now() > until) throw RunFailed("the services never wrote the checkpoint " + prefix, 1);
    std::this_thread::sleep_for(5ms);
  }
  ScenarioSummary before = summary_;
  before.set_exchanges(step);
  cosim::write_checkpoint_file(cosim::checkpoint_path(prefix, kCheckpointCommit), [&](std::ostream& out) {
    cosim::put_head(out, cosim::CheckpointHead{kCheckpointCommit, step, window});
    cosim::put_proto(out, before);
  });
  remove_checkpoints_except(window);
}

// Keeps one checkpoint (window `keep`'s); the older ones and any half-written file go.
void CaseRunner::remove_checkpoints_except(uint32_t keep) const {
  const fs::path dir = fs::path(context_.dir) / "checkpoints";
  const std::string mine = fs::path(checkpoint_prefix(context_.dir, keep)).filename().string() + ".";
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(mine, 0) == 0 && name.find(".part") == std::string::npos) continue;
    fs::remove(e.path(), ec);
  }
}

std::string checkpoint_prefix(const std::string& case_dir, uint32_t window) {
  char name[32];
  std::snprintf(name, sizeof name, "w%05u", window);
  return (fs::absolute(case_dir) / "checkpoints" / name).string();
}

void CaseRunner::await_ready(const std::string& service) {
  const auto until = std::chrono::steady_clock::now() + cosim::kStartupTimeout;
  while (std::chrono::steady_clock::now() < until) {
    watch();
    const auto it = last_status_.find(service);
    if (it != last_status_.end() && it->second.state() == wire::ServiceStatus::READY) return;
    statuses_.wait_until(std::chrono::steady_clock::now() + 50ms);
  }
  throw RunFailed(service + " never reported READY", 1);
}

// Throws for the first FAILED status on record (naming the service and its step), prefixed
// with `context` when there is one.
void CaseRunner::throw_if_failed(const std::string& context) const {
  for (const auto& [service, s] : last_status_)
    if (s.state() == wire::ServiceStatus::FAILED) {
      const bool guard = s.message().rfind("guard:", 0) == 0;
      const std::string what = service + " failed at coupling step " + std::to_string(s.header().step()) + ": " + s.message();
      throw RunFailed(context.empty() ? what : context + "; " + what, guard ? 3 : 1);
    }
}

// Ends the case if a child died or a service reported FAILED (naming it and its step).
void CaseRunner::watch() {
  if (interrupted()) throw RunFailed("interrupted by signal " + std::to_string(g_signal.load()), 1);
  repeat_command();
  for (const wire::ServiceStatus& s : statuses_.take()) last_status_[s.header().sender()] = s;
  throw_if_failed("");
  if (std::optional<Child> dead = children_.reap()) {
    std::string why = dead->service + " (pid " + std::to_string(dead->pid) + ") " + describe_exit(dead->status);
    const auto it = last_status_.find(dead->service);
    if (it != last_status_.end()) why += "; its last reported coupling step: " + std::to_string(it->second.header().step());
    // A service that fails says why (FAILED) just before it exits, and that status can land a
    // moment after waitpid has seen the exit. Nothing else is worth waiting for: the surviving
    // peers trust a silent peer while this process lives (transport/peer_check.h).
    const auto until = std::chrono::steady_clock::now() + kExitReportGrace;
    while (std::chrono::steady_clock::now() < until) {
      for (const wire::ServiceStatus& s : statuses_.take()) last_status_[s.header().sender()] = s;
      throw_if_failed(why);
      statuses_.wait_until(std::chrono::steady_clock::now() + 20ms);
    }
    throw RunFailed(why, 1);
  }
}

template <class Msg>
Msg CaseRunner::await(transport::Reader<Msg>& reader, const std::string& peer, uint64_t step,
                      std::chrono::seconds timeout, const std::string& what) {
  std::optional<Msg> m = cosim::await_step(reader, context_.run_id, peer, spec_.index, step, timeout, [&] {
    watch();  // throws on a failure
    return false;
  });
  if (!m) throw RunFailed("stopped while waiting for " + what, 1);
  return *m;
}

}  // namespace pdsim::orchestrator
