#include "case_runner.h"

#include <atomic>
#include <cctype>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>
#include <thread>

#include "structure/registry.h"
#include "control/case_driver.h"
#include "control/case_results.h"
#include "coupling/coupled_run.h"
#include "cosim/await.h"
#include "cosim/checkpoint_io.h"
#include "cosim/service_args.h"
#include "files/run_directory.h"
#include "process/spawn.h"

namespace pdsim::orchestrator {
namespace {

// A window line's progress of its case: "  [3/10, ETA 12 s]" after `done` of `total` windows,
// this run having run those from `first` on in `elapsed` s; "" while the count is open (amplitude
// control and sweeps end when their points settle).
std::string window_progress(uint32_t done, uint32_t total, uint32_t first, double elapsed) {
  if (total == 0 || done <= first) return "";
  const double eta = elapsed * (total > done ? total - done : 0) / (done - first);
  char text[64];
  std::snprintf(text, sizeof text, "  [%u/%u, ETA %.0f s]", done, total, eta);
  return text;
}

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
  // the interrupted run would otherwise pass for one the new services wrote. Either way only
  // files of pdsim's checkpoint names go.
  if (!context.resume) {
    remove_checkpoints();
  } else {
    committed_ = static_cast<uint32_t>(context.resume->summary.window_size());
    remove_checkpoints_except(*committed_);
  }
  // A resumed case's files hold the windows its checkpoint holds, from the start: a resume that
  // fails before its first window keeps them (and both files agree).
  if (context.resume) summary_ = context.resume->summary;
  for (const WindowRecord& w : summary_.window()) files_.add_window(w);
  summary_.set_case_label(spec.label);
  summary_.set_case_index(spec.index);
  if (context.device >= 0) placement_.set_device(context.device);
  if (context.resume) write_summary();
}

ScenarioSummary CaseRunner::summary() const {
  ScenarioSummary s = summary_;
  s.MergeFrom(placement_);
  s.set_wall_time(std::chrono::duration<double>(std::chrono::steady_clock::now() - started_).count());
  return s;
}

void CaseRunner::write_summary() { files_.write_summary(summary()); }

// A finished window goes into both files at this one point, windows.csv first: a failure in
// between leaves its row in windows.csv alone, never the window in summary.json alone.
void CaseRunner::record_pending() {
  if (!pending_) return;
  files_.add_window(pending_->window(pending_->window_size() - 1));
  summary_ = std::move(*pending_);
  pending_.reset();
  write_summary();
}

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
  const cosim::CouplingSetup setup = await_setup();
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
    // The windows before the checkpoint (in the files since the start): the driver replayed
    // through them (deterministic) must give back the controller state the summary recorded.
    const ScenarioSummary& before = context_.resume->summary;
    if (before.dem_steps_per_exchange() != plan.dem_steps_per_exchange || before.exchange_interval() != plan.interval)
      throw RunFailed("resume: the checkpoint was made with another coupling plan (" +
                      std::to_string(before.dem_steps_per_exchange()) + " DEM steps per exchange, now " +
                      std::to_string(plan.dem_steps_per_exchange) + ")", 2);
    for (const WindowRecord& w : before.window()) driver.record(w);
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
  if (!driver.done()) start_window(window, step, driver.next(), summary_);
  const bool counted = !scenario_.control().has_amplitude_control() && !scenario_.control().has_sweep();
  const uint32_t first_window = window;
  const auto windows_start = std::chrono::steady_clock::now();
  while (!driver.done()) {
    const WindowRequest request = driver.next();
    const cosim::WindowResult result =
        await(results_, structure_service_, step + request.exchanges, 3600s, "the end of window " + std::to_string(window));
    const WindowRecord& w = result.record();
    if (const std::string wrong = excitation_mismatch(w, request); !wrong.empty()) throw RunFailed(wrong, 1);
    driver.record(w);
    pending_ = summary_;
    *pending_->add_window() = w;
    pending_->set_exchanges(result.header().step());
    record_case_results(driver, spec_, excitation_unit, output_unit, &*pending_);
    step += request.exchanges;
    ++window;
    // The next window (and its checkpoint, committed with this window in its summary) before
    // this window goes into the files: a recorded window always has the checkpoint after it.
    // A failure or an interrupt meanwhile records it in fail().
    if (!driver.done()) start_window(window, step, driver.next(), *pending_);
    record_pending();
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - windows_start;
    std::snprintf(line, sizeof line, "window %2u  t %.4f-%.4f s  f %.4g Hz  excitation %.4g %s  rms %.5g  in %.4g J  damper %.4g J  residual %.2g J%s%s",
                  w.index(), w.t_start(), w.t_end(), w.frequency(), w.excitation_amplitude(), excitation_unit.c_str(),
                  w.response_rms(), w.energy_in(), w.damper().total(), w.balance_residual(),
                  summary_.control_size() > 0 && summary_.control(summary_.control_size() - 1).action() == "ACCEPT" ? "  accepted" : "",
                  window_progress(window, counted ? plan.windows : 0, first_window, elapsed.count()).c_str());
    say(line);
  }
  command(wire::WindowCommand::STOP, step, window, WindowRequest{});
  for (const std::string& s : children_.stop(10s)) say(s + " did not stop by itself; signalled");
  for (int i = 0; i < summary_.point_size(); ++i) say(point_line(summary_.point(i), static_cast<size_t>(i)));
  if (!summary_.ledger_warning().empty()) say("warning: " + summary_.ledger_warning());
  // The case has ended (as it would again): its checkpoints are of no more use.
  remove_checkpoints();
  if (!driver.failure().empty()) {
    summary_.set_completed(false);
    write_summary();
    throw RunFailed("amplitude control: " + driver.failure(), 1);
  }
  summary_.set_completed(true);
  write_summary();
}

// Never throws: it runs in the failure path (a full disk fails these writes too).
void CaseRunner::fail(const std::string& why) {
  children_.stop(0ms);
  // Files of a checkpoint never committed are of no use (and on a full disk their space is what
  // the summary needs now).
  if (committed_)
    remove_checkpoints_except(*committed_);
  else
    remove_checkpoints();
  try {
    record_pending();  // the window that finished while its successor's checkpoint was awaited
  } catch (const FileWriteError& e) {
    std::fprintf(stderr, "pdsim: %s\n", e.what());
  }
  summary_.set_completed(false);
  summary_.set_stopped_because(why);
  try {
    write_summary();
  } catch (const FileWriteError& e) {
    std::fprintf(stderr, "pdsim: %s (the last summary written stays)\n", e.what());
  }
}

void CaseRunner::launch() {
  const std::string dir = Children::executable_dir();
  std::vector<std::string> common{"--run-id", context_.run_id, "--case", std::to_string(spec_.index)};
  if (!context_.options->dds_config.empty()) {
    common.push_back("--dds-config");
    common.push_back(fs::absolute(context_.options->dds_config).string());
  }
  if (scenario_.services().dem().mode() == ServiceLaunch::LOCAL) launch_particle_solver(common);
  if (scenario_.services().structure().mode() == ServiceLaunch::LOCAL) {
    std::vector<std::string> args = common;
    args.insert(args.end(), {"--service", structure_service_});
    if (context_.resume) args.insert(args.end(), {"--restore", context_.resume->prefix});
    const Child& c = start_service(children_, structure_service_, dir + "/pdsim-adapter", args);
    say("started " + c.service + " (pid " + std::to_string(c.pid) + ")");
  }
}

// The case's own pdsim-dem-serve, or the batch's one (started by whichever case comes first).
void CaseRunner::launch_particle_solver(const std::vector<std::string>& common) {
  std::vector<std::string> args = common;
  args.insert(args.end(), {"--service", cosim::kDemService, "--backend", context_.options->backend});
  if (context_.resume) args.insert(args.end(), {"--restore", context_.resume->prefix});
  std::vector<std::pair<std::string, std::string>> env;
  if (context_.device >= 0) env.emplace_back("CUDA_VISIBLE_DEVICES", context_.visible_devices);
  const std::string program = Children::executable_dir() + "/pdsim-dem-serve";
  const std::string where = context_.device >= 0 ? " on device " + std::to_string(context_.device) +
                                                       " (CUDA_VISIBLE_DEVICES=" + context_.visible_devices + ")"
                                                 : "";
  if (!context_.shared_dem) {
    const Child& c = start_service(children_, cosim::kDemService, program, args, env);
    say("started " + c.service + " (pid " + std::to_string(c.pid) + ")" + where);
    return;
  }
  SharedParticleSolver& shared = *context_.shared_dem;
  *(std::find(args.begin(), args.end(), "--case") + 1) = shared.case_list();  // one process for the batch
  const auto [c, started] = shared.start_once(
      [&](Children& children) -> const Child& { return start_service(children, cosim::kDemService, program, args, env); });
  say((started ? "started " : "shares ") + c.service + " (pid " + std::to_string(c.pid) + ") for cases " +
      shared.case_list() + where + ", batched where they advance in step");
}

const Child& CaseRunner::start_service(Children& children, const std::string& service, const std::string& program,
                                      std::vector<std::string> args,
                                      const std::vector<std::pair<std::string, std::string>>& env) {
  // The child reads the secret at start-up and closes its end; this end closes on return.
  const process::UniqueFd secret(transport::secret_pipe(*context_.secret));
  args.insert(args.end(), {"--secret-fd", std::to_string(secret.get())});
  return children.start(service, program, args, env, {secret.get()});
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

void CaseRunner::start_window(uint32_t window, uint64_t step, const WindowRequest& request,
                              const ScenarioSummary& so_far) {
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
  transport::WaitBudget budget(cosim::kStartupTimeout);
  for (;;) {
    watch();  // throws when a service died or failed
    bool all = true;
    for (const std::string& f : files) all = all && fs::exists(f);
    if (all) break;
    budget.count(5ms);
    if (budget.spent()) throw RunFailed("the services never wrote the checkpoint " + prefix, 1);
    std::this_thread::sleep_for(5ms);
  }
  ScenarioSummary before = so_far;
  before.set_exchanges(step);
  cosim::write_checkpoint_file(cosim::checkpoint_path(prefix, kCheckpointCommit), [&](std::ostream& out) {
    cosim::put_head(out, cosim::CheckpointHead{kCheckpointCommit, step, window});
    cosim::put_proto(out, before);
  });
  committed_ = window;
  remove_checkpoints_except(window);
}

// Keeps one checkpoint (window `keep`'s); the older ones and any half-written file go.
void CaseRunner::remove_checkpoints_except(uint32_t keep) const {
  remove_own_files((fs::path(context_.dir) / "checkpoints").string(), [keep](const std::string& name) {
    uint32_t window = 0;
    return is_checkpoint_name(name, &window) && (window != keep || is_aside_name(name));
  });
}

void CaseRunner::remove_checkpoints() const {
  remove_own_files((fs::path(context_.dir) / "checkpoints").string(),
                   [](const std::string& name) { return is_checkpoint_name(name, nullptr); });
}

std::string checkpoint_prefix(const std::string& case_dir, uint32_t window) {
  char name[32];
  std::snprintf(name, sizeof name, "w%05u", window);
  return (fs::absolute(case_dir) / "checkpoints" / name).string();
}

bool is_checkpoint_name(const std::string& name, uint32_t* window) {
  const std::string base = is_aside_name(name) ? name.substr(0, name.rfind(".part")) : name;
  const std::string suffix = ".ckpt";
  if (base.size() < 7 + 1 + suffix.size() || base[0] != 'w' || base[6] != '.' ||
      base.compare(base.size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;
  for (size_t i = 1; i < 6; ++i)
    if (!std::isdigit(static_cast<unsigned char>(base[i]))) return false;
  for (size_t i = 7; i + suffix.size() < base.size(); ++i) {
    const char c = base[i];
    if (!(std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '-')) return false;
  }
  if (window) *window = static_cast<uint32_t>(std::stoul(base.substr(1, 5)));
  return true;
}

namespace {

// How long a service may take to be there and set up (an EXTERNAL one started by hand, a long
// pour): its `wait_timeout`, 0 for the start-up default.
std::chrono::seconds launch_wait(const ServiceLaunch& launch) {
  if (!(launch.wait_timeout() > 0)) return cosim::kStartupTimeout;
  return std::chrono::seconds(static_cast<int64_t>(std::ceil(launch.wait_timeout())));
}

std::string waited(std::chrono::seconds wait, const char* field) {
  return "waited " + std::to_string(wait.count()) + " s (" + field +
         ": give more seconds for a slow start or an external service, 0 for the default " +
         std::to_string(cosim::kStartupTimeout.count()) + " s)";
}

}  // namespace

cosim::CouplingSetup CaseRunner::await_setup() {
  const std::chrono::seconds wait = launch_wait(scenario_.services().dem());
  try {
    return await(setups_, cosim::kDemService, 0, wait, "the particle solver's setup");
  } catch (const transport::TimeoutError& e) {
    throw RunFailed(std::string(e.what()) + "; " + waited(wait, "services.dem.wait_timeout"), 1);
  }
}

void CaseRunner::await_ready(const std::string& service) {
  const std::chrono::seconds wait = launch_wait(scenario_.services().structure());
  transport::WaitBudget budget(wait);
  while (!budget.spent()) {
    watch();
    const auto it = last_status_.find(service);
    if (it != last_status_.end() && it->second.state() == wire::ServiceStatus::READY) return;
    statuses_.wait_until(std::chrono::steady_clock::now() + 50ms);
    budget.count(50ms);
  }
  throw RunFailed(service + " never reported READY; " + waited(wait, "services.structure.wait_timeout"), 1);
}

// Throws for the first FAILED status on record (naming the service and its step), prefixed
// with `context` when there is one.
void CaseRunner::throw_if_failed(const std::string& context) const {
  for (const auto& [service, s] : last_status_)
    if (s.state() == wire::ServiceStatus::FAILED) {
      // The service says what its failure means (a guard 3, a file 2); older ones said nothing.
      const bool guard = s.message().rfind("guard:", 0) == 0;
      const int code = s.exit_code() != 0 ? static_cast<int>(s.exit_code()) : guard ? 3 : 1;
      const std::string what = service + " failed at coupling step " + std::to_string(s.header().step()) + ": " + s.message();
      throw RunFailed(context.empty() ? what : context + "; " + what, code);
    }
}

// Ends the case if a child died or a service reported FAILED (naming it and its step).
void CaseRunner::watch() {
  if (interrupted()) throw RunFailed("interrupted by signal " + std::to_string(g_signal.load()), 1);
  repeat_command();
  for (const wire::ServiceStatus& s : statuses_.take()) last_status_[s.header().sender()] = s;
  throw_if_failed("");
  if (std::optional<Child> dead = children_.reap()) fail_for_exit(*dead);
  if (context_.shared_dem)
    if (std::optional<Child> dead = context_.shared_dem->exited()) fail_for_exit(*dead);
}

void CaseRunner::fail_for_exit(const Child& dead) {
  std::string why = dead.service + " (pid " + std::to_string(dead.pid) + ") " + process::describe_exit(dead.status);
  const auto it = last_status_.find(dead.service);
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
