// The orchestrator of a run: validate, expand the cases (levels x study values), run up to
// control.concurrent_cases of them at once (each a CaseRunner with its own pair of services),
// write each case's results as they come and the run's summary and report at the end. A case
// that fails (a service died, amplitude control gave up) ends alone; the others go on.
#include "run_command.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <set>
#include <thread>

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include "case_runner.h"
#include "device_choice.h"
#include "structure/registry.h"
#include "control/case_driver.h"
#include "control/case_list.h"
#include "control/case_results.h"
#include "control/device_placement.h"
#include "control/output_results.h"
#include "coupling/case_preflight.h"
#include "coupling/coupled_run.h"
#include "coupling/scenario_io.h"
#include "coupling/window_files.h"
#include "cosim/checkpoint_io.h"
#include "cosim/service_args.h"
#include "cosim/topics.h"
#include "dem/scene/scene_io.h"
#include "files/atomic_file.h"
#include "files/run_directory.h"
#include "report/run_report.h"
#include "run_id.h"

namespace pdsim::orchestrator {
namespace {

namespace fs = std::filesystem;

void on_signal(int signal) { note_interrupt(signal); }

// The scenario file's bytes (FNV-1a 64): --resume refuses a scenario edited since the run began.
std::string file_checksum(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read `" + path + "`");
  uint64_t h = 1469598103934665603ull;
  for (char c; in.get(c);) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  char text[24];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

constexpr const char* kRunFile = "run.json";
// What `pdsim run` writes into its directory (and pdsim-dem's main files): a fresh run refuses
// a directory holding any of them unless --force.
const std::vector<std::string> kResults = {kRunFile, "summary.json", "windows.csv", "cases", "report.md",
                                           "checkpoints", "checkpoint.bin", "energy.csv", "wrench.csv"};

// DIR/run.json: what `pdsim run --resume DIR` needs to run the same again.
void write_run_file(const std::string& out, const RunOptions& o, const std::string& run_id, size_t cases) {
  google::protobuf::Struct run;
  auto& f = *run.mutable_fields();
  const std::string scenario = fs::absolute(o.scenario_path).string();
  f["scenario"].set_string_value(scenario);
  f["scenario_checksum"].set_string_value(file_checksum(scenario));
  f["backend"].set_string_value(o.backend);
  f["devices"].set_string_value(o.devices);
  f["dds_config"].set_string_value(o.dds_config.empty() ? "" : fs::absolute(o.dds_config).string());
  f["run_id"].set_string_value(run_id);
  f["cases"].set_number_value(static_cast<double>(cases));
  std::string text;
  google::protobuf::util::JsonPrintOptions print;
  print.add_whitespace = true;
  (void)google::protobuf::util::MessageToJsonString(run, &text, print);
  write_file_atomically(out + "/" + kRunFile, text);
}

bool read_json(const std::string& path, google::protobuf::Message* m) {
  std::ifstream in(path);
  if (!in) return false;
  std::stringstream text;
  text << in.rdbuf();
  google::protobuf::util::JsonParseOptions parse;
  parse.ignore_unknown_fields = true;
  return google::protobuf::util::JsonStringToMessage(text.str(), m, parse).ok();
}

// The case's latest committed checkpoint: its orchestrator file and both services' files, each
// checked whole (frame and checksum) before anything starts; a file that fails is refused with
// what is wrong and how to go on (BadFileError, exit 2).
std::optional<CaseResume> latest_checkpoint(const std::string& case_dir, const std::vector<std::string>& services) {
  std::vector<uint32_t> windows;
  std::error_code ec;
  const std::string commit = std::string(".") + kCheckpointCommit + ".ckpt";
  for (const fs::directory_entry& e : fs::directory_iterator(fs::path(case_dir) / "checkpoints", ec)) {
    const std::string name = e.path().filename().string();
    uint32_t w = 0;
    if (is_checkpoint_name(name, &w) && !is_aside_name(name) && name.size() > commit.size() &&
        name.compare(name.size() - commit.size(), commit.size(), commit) == 0)
      windows.push_back(w);
  }
  std::sort(windows.rbegin(), windows.rend());
  const std::string fix = "; remove " + (fs::path(case_dir) / "checkpoints").string() + " to run the case from its start";
  for (uint32_t w : windows) {
    CaseResume r;
    r.prefix = checkpoint_prefix(case_dir, w);
    bool complete = true;
    for (const std::string& s : services) complete = complete && fs::exists(cosim::checkpoint_path(r.prefix, s));
    if (!complete) continue;  // the commit comes after both files: not the case for a commit of pdsim's
    try {
      cosim::CheckpointFile file(cosim::checkpoint_path(r.prefix, kCheckpointCommit));
      file.read([&](std::istream& in) {
        const cosim::CheckpointHead head = cosim::get_head(in, kCheckpointCommit);
        cosim::get_proto(in, &r.summary);
        if (head.window != w || static_cast<uint32_t>(r.summary.window_size()) != w)
          cosim::refuse("the commit of window " + std::to_string(head.window) + " with " +
                        std::to_string(r.summary.window_size()) + " windows, in the file of window " + std::to_string(w));
      });
      for (const std::string& s : services) cosim::CheckpointFile check(cosim::checkpoint_path(r.prefix, s));
    } catch (const BadFileError& e) {
      throw BadFileError(e.file(), e.detail() + fix);
    }
    return r;
  }
  return std::nullopt;
}

// Cases one particle solver process hosts: --batch, else control.batch_cases (0 and 1: each case
// its own). Throws std::invalid_argument for a batch the run cannot start.
unsigned batch_size(const Scenario& s, const RunOptions& options) {
  const bool flag = options.batch > 0;
  const unsigned batch = flag ? static_cast<unsigned>(options.batch) : std::max(1u, s.control().batch_cases());
  if (batch > 1 && s.services().dem().mode() == ServiceLaunch::EXTERNAL)
    throw std::invalid_argument(
        (flag ? "--batch " + std::to_string(batch) : "field `control.batch_cases` = " + std::to_string(batch)) +
        ": a batch is one particle solver process that this run starts, and services.dem.mode is EXTERNAL; "
        "give " + (flag ? "--batch 1" : "batch_cases: 0") + ", or mode LOCAL");
  return batch;
}

// The cases in batches of `batch`, in case order: those finished before (--resume) are not run,
// one resumed from a checkpoint runs alone (its particle solver restores its own clock).
std::vector<std::vector<size_t>> case_batches(size_t cases, unsigned batch, const std::vector<bool>& kept,
                                              const std::vector<std::optional<CaseResume>>& resumes) {
  std::vector<std::vector<size_t>> out;
  std::vector<size_t> open;
  for (size_t k = 0; k < cases; ++k) {
    if (kept[k]) continue;
    if (resumes[k]) {
      out.push_back({k});
      continue;
    }
    open.push_back(k);
    if (open.size() == batch) out.push_back(std::move(open)), open.clear();
  }
  if (!open.empty()) out.push_back(std::move(open));
  return out;
}

// control.concurrent_cases, else one case per placed device (one particle solver per GPU: two
// processes on one GPU time-slice it), else one per core. With batches, a batch counts as one.
unsigned concurrency(const Scenario& s, size_t cases, size_t devices) {
  unsigned want = s.control().concurrent_cases();
  if (want == 0) want = devices > 0 ? static_cast<unsigned>(devices) : std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::min<size_t>(want, cases));
}

// The run's own state, for `pdsim monitor`: DONE or FAILED here ends the run for it.
class RunStatus {
 public:
  explicit RunStatus(transport::Participant& p) : p_(p), writer_(p) {}
  void publish(wire::ServiceStatus::State state, uint64_t step, const std::string& message) {
    wire::ServiceStatus s;
    *s.mutable_header() = p_.header(0, step);
    s.set_role(wire::ORCHESTRATOR);
    s.set_state(state);
    s.set_message(message);
    writer_.write(s);
  }

 private:
  transport::Participant& p_;
  transport::Writer<wire::ServiceStatus> writer_;
};

// A service started by hand (mode EXTERNAL) gets the run's secret from DIR/run.secret (mode
// 0600), written for the run's length and removed at its end; the orchestrator says how to start it.
class ExternalSecret {
 public:
  ExternalSecret(const Scenario& s, const std::string& out, const transport::RunSecret& secret,
                 const std::string& run_id, size_t cases) {
    std::vector<std::string> external;
    if (s.services().dem().mode() == ServiceLaunch::EXTERNAL) external.push_back("pdsim-dem-serve --service " + std::string(cosim::kDemService));
    if (s.services().structure().mode() == ServiceLaunch::EXTERNAL)
      external.push_back("pdsim-adapter --service " + cosim::structure_service_name(s));
    if (external.empty()) return;
    path_ = fs::absolute(fs::path(out) / "run.secret").string();
    transport::write_run_secret_file(path_, secret);
    const std::string each = cases == 1 ? "" : " once for each case N from 0 to " + std::to_string(cases - 1);
    for (const std::string& command : external)
      std::printf("waiting for an external service: start `%s --run-id %s --case %s --secret-file %s`%s\n",
                  command.c_str(), run_id.c_str(), cases == 1 ? "0" : "N", path_.c_str(), each.c_str());
  }
  ~ExternalSecret() {
    std::error_code ec;
    if (!path_.empty()) fs::remove(path_, ec);
  }
  ExternalSecret(const ExternalSecret&) = delete;
  ExternalSecret& operator=(const ExternalSecret&) = delete;

 private:
  std::string path_;
};

struct CaseOutcome {
  ScenarioSummary summary;
  int code = 0;  // 0 finished, else the case's exit code
};

class Run {
 public:
  Run(const Scenario& scenario, const RunOptions& options, const std::string& out, bool resume, Placement placement)
      : scenario_(scenario),
        options_(options),
        placement_(std::move(placement)),
        out_(out),
        cases_(case_specs(scenario)),
        run_id_(make_run_id(scenario.name())),
        secret_(transport::generate_run_secret()),
        participant_(run_id_, cosim::kOrchestratorService, secret_),
        status_(participant_),
        writers_(participant_),
        outcomes_(cases_.size()),
        kept_(cases_.size(), false),
        resumes_(cases_.size()) {
    if (resume) plan_resume();
    batches_ = case_batches(cases_.size(), batch_size(scenario_, options_), kept_, resumes_);
    if (placement_.on()) pool_.emplace(placement_.devices);
  }

  int run() {
    const auto t0 = std::chrono::steady_clock::now();
    fs::create_directories(out_);
    if (!options_.resume_dir.empty()) {
      std::printf("resuming %s: %zu case(s) finished before, %zu from a checkpoint, %zu from the start\n",
                  out_.c_str(), static_cast<size_t>(std::count(kept_.begin(), kept_.end(), true)),
                  static_cast<size_t>(std::count_if(resumes_.begin(), resumes_.end(), [](const auto& r) { return r.has_value(); })),
                  static_cast<size_t>(cases_.size() - std::count(kept_.begin(), kept_.end(), true) -
                                      std::count_if(resumes_.begin(), resumes_.end(), [](const auto& r) { return r.has_value(); })));
    } else {
      write_run_file(out_, options_, run_id_, cases_.size());
    }
    const unsigned workers = batches_.empty() ? 0 : concurrency(scenario_, batches_.size(), placement_.devices.size());
    const bool batched = batches_.size() < static_cast<size_t>(std::count(kept_.begin(), kept_.end(), false));
    const std::string in_batches = batched ? " in " + std::to_string(batches_.size()) +
                                                 (batches_.size() == 1 ? " batch" : " batches") + " of up to " +
                                                 std::to_string(batch_size(scenario_, options_))
                                           : "";
    std::printf("run %s: scenario %s, %zu case(s)%s, %u at once, results in %s\n", run_id_.c_str(),
                options_.scenario_path.c_str(), cases_.size(), in_batches.c_str(), workers, out_.c_str());
    if (!placement_.note.empty()) std::printf("%s\n", placement_.note.c_str());
    const ExternalSecret external(scenario_, out_, secret_, run_id_, cases_.size());
    std::fflush(stdout);
    status_.publish(wire::ServiceStatus::RUNNING, 0, "");
    std::vector<std::thread> pool;
    for (unsigned w = 0; w < workers; ++w) pool.emplace_back([this] { work(); });
    for (std::thread& t : pool) t.join();
    wall_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return finish();
  }

 private:
  // --resume: a case whose summary says it ended (completed, or failed by amplitude control,
  // which would fail the same again) is kept as it is; the others continue from their latest
  // committed checkpoint, or start again without one.
  // --resume: a case that ended before is not run again; its summary stands.
  void keep(const CaseSpec& spec, const ScenarioSummary& before, const std::string& why) {
    kept_[spec.index] = true;
    outcomes_[spec.index].summary = before;
    outcomes_[spec.index].code = before.completed() ? 0 : 1;
    std::printf("%s%s: %s, kept\n", several() ? "case " : "run", several() ? std::to_string(spec.index).c_str() : "",
                why.c_str());
  }

  void plan_resume() {
    CasesSummary run_before;  // the wall time adds up over the interrupted run and its resumes
    if (several() && read_json(out_ + "/summary.json", &run_before)) wall_before_ = run_before.wall_time();
    for (const CaseSpec& spec : cases_) {
      const std::string dir = several() ? case_directory(out_, spec.index) : out_;
      ScenarioSummary before;
      if (read_json(dir + "/summary.json", &before) &&
          (before.completed() || before.stopped_because().rfind("amplitude control:", 0) == 0)) {
        keep(spec, before, "finished before (" + std::to_string(before.window_size()) + " windows)");
        continue;
      }
      const Scenario cs = case_scenario(scenario_, spec.index);
      if (before.window_size() > 0 && all_windows_done(cs, spec, dir, &before)) {
        keep(spec, before, "all " + std::to_string(before.window_size()) + " windows were finished");
        continue;
      }
      resumes_[spec.index] = latest_checkpoint(dir, {cosim::kDemService, cosim::structure_service_name(cs)});
      if (!resumes_[spec.index])
        std::printf("%s%s: no checkpoint, runs from the start\n", several() ? "case " : "run",
                    several() ? std::to_string(spec.index).c_str() : "");
    }
  }

  // A case interrupted after its last window but before its summary said so (the services were
  // being stopped): the recorded windows, replayed through the case driver, end the case. Then
  // the summary is completed here and nothing runs again.
  bool all_windows_done(const Scenario& cs, const CaseSpec& spec, const std::string& dir, ScenarioSummary* s) {
    const std::unique_ptr<StructuralModel> model = create_structural_model(cs);
    const CouplingPlan plan = plan_coupling(cs, *model, s->dem_time_step());
    CaseDriver driver(case_settings(cs, *model, plan.interval, plan.windows));
    for (const WindowRecord& w : s->window()) {
      if (driver.done()) return false;  // more windows than the case has: not this run's
      driver.record(w);
    }
    if (!driver.done()) return false;
    record_case_results(driver, spec, model->excitation().unit, model->outputs().at(0).unit, s);
    s->set_completed(driver.failure().empty());
    remove_own_files((fs::path(dir) / "checkpoints").string(),
                     [](const std::string& name) { return is_checkpoint_name(name, nullptr); });
    ResultsFiles files(dir);  // windows.csv again, whole
    for (const WindowRecord& w : s->window()) files.add_window(w);
    files.write_summary(*s);
    return true;
  }

  struct Slot {
    std::vector<size_t> batch;  // the cases: one, or a batch sharing a particle solver
    int device;                 // -1: no placement
  };
  // The next batch to run and its device, taken under one lock: batches start on the devices in
  // list order, and a device freed by a batch that ended is the next one taken.
  std::optional<Slot> take_case() {
    const std::lock_guard<std::mutex> lock(take_mutex_);
    if (next_ >= batches_.size()) return std::nullopt;
    return Slot{batches_[next_++], pool_ ? pool_->acquire() : -1};
  }

  void release(int device) {
    const std::lock_guard<std::mutex> lock(take_mutex_);
    if (pool_) pool_->release(device);
  }

  void work() {
    while (const std::optional<Slot> slot = take_case()) {
      if (interrupted()) {
        for (size_t k : slot->batch) {
          outcomes_[k].code = 1;
          outcomes_[k].summary.set_stopped_because("not started: interrupted");
        }
      } else if (slot->batch.size() == 1) {
        run_case(cases_[slot->batch.front()], slot->device, nullptr);
      } else {
        run_batch(slot->batch, slot->device);
      }
      release(slot->device);
    }
  }

  // The batch's cases at once, each in its thread with its own structure service, all with one
  // particle solver process; it ends by itself once every case has sent it STOP.
  void run_batch(const std::vector<size_t>& batch, int device) {
    std::vector<uint32_t> ids;
    for (size_t k : batch) ids.push_back(static_cast<uint32_t>(k));
    const auto shared = std::make_shared<SharedParticleSolver>(ids);
    std::vector<std::thread> threads;
    for (size_t k : batch) threads.emplace_back([&, k] { run_case(cases_[k], device, shared); });
    for (std::thread& t : threads) t.join();
    for (const std::string& s : shared->stop(std::chrono::seconds(10)))
      std::printf("%s (cases %s) did not stop by itself; signalled\n", s.c_str(), shared->case_list().c_str());
  }

  void run_case(const CaseSpec& spec, int device, std::shared_ptr<SharedParticleSolver> shared) {
    CaseContext c;
    c.options = &options_;
    c.scenario_path = fs::absolute(options_.scenario_path).string();
    c.run_id = run_id_;
    c.dir = several() ? case_directory(out_, spec.index) : out_;
    c.tag_lines = several();
    c.resume = resumes_[spec.index];
    c.secret = &secret_;
    c.shared_dem = std::move(shared);
    // Only a particle solver this run launches can be placed (not one started elsewhere).
    if (device >= 0 && scenario_.services().dem().mode() == ServiceLaunch::LOCAL) {
      c.device = device;
      c.visible_devices = placement_.visible_for(device);
    }
    CaseOutcome& outcome = outcomes_[spec.index];
    std::unique_ptr<CaseRunner> runner;
    try {
      runner = std::make_unique<CaseRunner>(case_scenario(scenario_, spec.index), spec, c, participant_, writers_);
      runner->run();
      outcome.summary = runner->summary();
    } catch (const RunFailed& e) {
      report_failure(spec, runner.get(), e.what(), e.code, &outcome);
    } catch (const FileWriteError& e) {  // a full disk, no permission: exit 2
      report_failure(spec, runner.get(), e.what(), 2, &outcome);
    } catch (const std::exception& e) {
      report_failure(spec, runner.get(), e.what(), 1, &outcome);
    }
  }

  void report_failure(const CaseSpec& spec, CaseRunner* runner, const std::string& why, int code, CaseOutcome* out) {
    std::fprintf(stderr, "pdsim: %s%s failed: %s\n", several() ? "case " : "", several() ? std::to_string(spec.index).c_str() : "run", why.c_str());
    if (runner) {
      runner->fail(why);
      out->summary = runner->summary();
      std::fprintf(stderr, "pdsim: %d finished windows kept in %s\n", out->summary.window_size(),
                   several() ? case_directory(out_, spec.index).c_str() : out_.c_str());
    }
    out->summary.set_stopped_because(why);
    out->code = code;
  }

  bool several() const { return cases_.size() > 1; }

  int finish() {
    int code = 0, failed = 0;
    CasesSummary all;
    all.set_scenario(scenario_.name());
    all.set_level_unit(level_unit_name(scenario_));
    all.set_study_parameter(study_parameter_name(scenario_.control().study().parameter()));
    all.set_wall_time(wall_before_ + wall_);
    for (int d : placement_.devices) all.add_devices(d);
    for (const CaseOutcome& o : outcomes_) {
      *all.add_cases() = o.summary;
      if (o.code != 0) ++failed, code = code == 0 ? o.code : code;
    }
    all.set_completed(!interrupted());
    record_gear_results(scenario_, &all);  // a gear pair's figures and its reductions by particles
    try {
      if (several()) write_cases_summary_json(out_ + "/summary.json", all);
    } catch (const FileWriteError& e) {
      std::fprintf(stderr, "pdsim: %s\n", e.what());
      if (code == 0) code = 2;
    }
    try {
      write_run_report(all, out_, several());
    } catch (const FileWriteError& e) {  // a full disk: the cases' results are whole, the report is not
      std::fprintf(stderr, "pdsim: report not written: %s\n", e.what());
      if (code == 0) code = 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pdsim: report not written: %s\n", e.what());
    }
    print_damping_table(all, stdout);
    for (const ScenarioSummary& c : all.cases())
      if (c.output_size() > 0) std::printf("%s: %s\n", c.case_label().c_str(), reduction_line(c).c_str());
    if (failed > 0) {
      status_.publish(wire::ServiceStatus::FAILED, 0, std::to_string(failed) + " of " + std::to_string(cases_.size()) + " case(s) failed");
      std::fprintf(stderr, "pdsim: %d of %zu case(s) failed; results in %s\n", failed, cases_.size(), out_.c_str());
      return code;
    }
    if (code != 0) {  // every case ended, a file of the run's could not be written
      status_.publish(wire::ServiceStatus::FAILED, 0, "a results file could not be written");
      std::fprintf(stderr, "pdsim: the cases ended but a results file could not be written; results in %s\n", out_.c_str());
      return code;
    }
    status_.publish(wire::ServiceStatus::DONE, 0, "");
    std::printf("done: %zu case(s) in %.3g s wall; results in %s\n", cases_.size(), wall_, out_.c_str());
    return 0;
  }

  Scenario scenario_;
  RunOptions options_;
  Placement placement_;
  std::string out_;
  std::vector<CaseSpec> cases_;
  std::string run_id_;
  transport::RunSecret secret_;  // every envelope of the run is signed with it
  transport::Participant participant_;
  RunStatus status_;
  RunWriters writers_;
  std::vector<CaseOutcome> outcomes_;
  std::vector<bool> kept_;                        // --resume: finished before
  std::vector<std::optional<CaseResume>> resumes_;  // --resume: the checkpoint to start from
  std::optional<DevicePool> pool_;  // with placement: the devices' loads
  std::vector<std::vector<size_t>> batches_;  // the cases to run, each batch with one particle solver
  std::mutex take_mutex_;           // next_ and pool_
  size_t next_ = 0;                 // the next of batches_
  double wall_ = 0;
  double wall_before_ = 0;  // --resume: the wall time the run had spent before
};

}  // namespace

void check_cases_can_start(const Scenario& scenario, const std::string& path) {
  const size_t cases = case_specs(scenario).size();
  std::set<std::string> checked;  // cases that differ only in their level are set up once
  for (uint32_t k = 0; k < cases; ++k) {
    Scenario cs = load_case_scenario(path, k);
    cs.mutable_control()->clear_amplitude_control();
    if (!checked.insert(cs.SerializeAsString()).second) continue;
    try {
      check_case_can_start(load_case_scenario(path, k));
    } catch (const std::exception& e) {
      throw std::runtime_error(path + (cases > 1 ? " (case " + std::to_string(k) + ")" : "") + ": " + e.what());
    }
  }
}

namespace {

int start(const RunOptions& options, bool resume) {
  // Validation first: a bad scenario starts nothing.
  Scenario scenario;
  Placement placement;
  try {
    scenario = load_scenario_file(options.scenario_path);
    (void)parse_backend(options.backend);
    placement = choose_devices(options.devices, scenario, options.scenario_path, options.backend);
    (void)batch_size(scenario, options);
    check_cases_can_start(scenario, options.scenario_path);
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
  try {
    // One run at a time in a results directory, held to the end; a fresh run does not write
    // over another's results unless --force (docs/cosim.md, Results directory).
    const RunDirectoryLock lock(out);
    if (!resume)
      refuse_previous_results(out, kResults, options.force,
                              "give another --out, `pdsim run --resume " + out + "` to continue it, or --force to replace its results");
    Run run(scenario, options, out, resume, std::move(placement));
    return run.run();
  } catch (const RunDirectoryError& e) {
    std::fprintf(stderr, "pdsim run: %s\n", e.what());
    return 2;
  } catch (const BadFileError& e) {
    std::fprintf(stderr, "pdsim run --resume: %s\n", e.what());
    return 2;
  } catch (const FileWriteError& e) {
    std::fprintf(stderr, "pdsim: run failed: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdsim: run failed: %s\n", e.what());
    return 1;
  }
}

}  // namespace

int run_scenario(const RunOptions& options) {
  RunOptions o = options;
  o.resume_dir.clear();
  return start(o, false);
}

int resume_run(const RunOptions& options) {
  const std::string dir = options.resume_dir;
  const auto bad = [](const std::string& why) {
    std::fprintf(stderr, "pdsim run --resume: %s\n", why.c_str());
    return 2;
  };
  if (!fs::is_directory(dir)) return bad("`" + dir + "` does not exist (or is not a directory); give the results directory of an interrupted `pdsim run`");
  const std::string run_file = dir + "/" + kRunFile;
  if (!fs::exists(run_file))
    return bad("`" + run_file + "` not found: `" + dir + "` is not the results directory of a `pdsim run` (it writes run.json when it starts)");
  google::protobuf::Struct run;
  if (!read_json(run_file, &run)) return bad("`" + run_file + "` is not valid JSON; it is what `pdsim run` wrote when the run started");
  const auto field = [&](const std::string& name) {
    const auto it = run.fields().find(name);
    return it == run.fields().end() ? std::string() : it->second.string_value();
  };
  RunOptions o;
  o.scenario_path = field("scenario");
  o.backend = field("backend").empty() ? "auto" : field("backend");
  // The devices may change (another host, fewer free GPUs): they place, they do not compute.
  o.devices = !options.devices.empty() ? options.devices : field("devices");
  o.dds_config = !options.dds_config.empty() ? options.dds_config : field("dds_config");
  o.out_dir = dir;
  o.resume_dir = dir;
  o.batch = options.batch;  // batches place cases, they do not change a number
  if (o.scenario_path.empty()) return bad("`" + run_file + "` names no scenario");
  if (!fs::exists(o.scenario_path))
    return bad("the run's scenario `" + o.scenario_path + "` (named in " + run_file + ") does not exist any more");
  if (file_checksum(o.scenario_path) != field("scenario_checksum"))
    return bad("the scenario `" + o.scenario_path + "` changed since the run started (" + run_file +
               " has another checksum): its checkpoints would not continue the same run; start it afresh with `pdsim run`");
  return start(o, true);
}

}  // namespace pdsim::orchestrator
