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
#include <mutex>
#include <random>
#include <thread>

#include "case_runner.h"
#include "control/case_list.h"
#include "coupling/scenario_io.h"
#include "coupling/window_files.h"
#include "cosim/service_args.h"
#include "cosim/topics.h"
#include "dem/scene/scene_io.h"
#include "report/run_report.h"

namespace pdsim::orchestrator {
namespace {

namespace fs = std::filesystem;

void on_signal(int signal) { note_interrupt(signal); }

std::string make_run_id(const std::string& scenario_name) {
  std::string id;
  for (char c : scenario_name) id += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  std::random_device random;
  char suffix[32];
  std::snprintf(suffix, sizeof suffix, "-%d-%08x", static_cast<int>(getpid()), random());
  return id + suffix;
}

unsigned concurrency(const Scenario& s, size_t cases) {
  const unsigned want = s.control().concurrent_cases() > 0 ? s.control().concurrent_cases()
                                                           : std::max(1u, std::thread::hardware_concurrency());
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

struct CaseOutcome {
  ScenarioSummary summary;
  int code = 0;  // 0 finished, else the case's exit code
};

class Run {
 public:
  Run(const Scenario& scenario, const RunOptions& options, const std::string& out)
      : scenario_(scenario),
        options_(options),
        out_(out),
        cases_(case_specs(scenario)),
        run_id_(make_run_id(scenario.name())),
        participant_(run_id_, cosim::kOrchestratorService),
        status_(participant_),
        outcomes_(cases_.size()) {}

  int run() {
    const auto t0 = std::chrono::steady_clock::now();
    fs::create_directories(out_);
    const unsigned workers = concurrency(scenario_, cases_.size());
    std::printf("run %s: scenario %s, %zu case(s), %u at once, results in %s\n", run_id_.c_str(),
                options_.scenario_path.c_str(), cases_.size(), workers, out_.c_str());
    std::fflush(stdout);
    status_.publish(wire::ServiceStatus::RUNNING, 0, "");
    std::vector<std::thread> pool;
    for (unsigned w = 0; w < workers; ++w) pool.emplace_back([this] { work(); });
    for (std::thread& t : pool) t.join();
    wall_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return finish();
  }

 private:
  void work() {
    for (size_t k = next_++; k < cases_.size(); k = next_++) {
      if (interrupted()) {
        outcomes_[k].code = 1;
        outcomes_[k].summary.set_stopped_because("not started: interrupted");
        continue;
      }
      run_case(cases_[k]);
    }
  }

  void run_case(const CaseSpec& spec) {
    CaseContext c;
    c.options = &options_;
    c.scenario_path = fs::absolute(options_.scenario_path).string();
    c.run_id = run_id_;
    c.dir = several() ? case_directory(out_, spec.index) : out_;
    c.tag_lines = several();
    CaseOutcome& outcome = outcomes_[spec.index];
    std::unique_ptr<CaseRunner> runner;
    try {
      runner = std::make_unique<CaseRunner>(case_scenario(scenario_, spec.index), spec, c, participant_);
      runner->run();
      outcome.summary = runner->summary();
    } catch (const RunFailed& e) {
      report_failure(spec, runner.get(), e.what(), e.code, &outcome);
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
    all.set_wall_time(wall_);
    for (const CaseOutcome& o : outcomes_) {
      *all.add_cases() = o.summary;
      if (o.code != 0) ++failed, code = code == 0 ? o.code : code;
    }
    all.set_completed(!interrupted());
    if (several()) write_cases_summary_json(out_ + "/summary.json", all);
    try {
      write_run_report(all, out_, several());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pdsim: report not written: %s\n", e.what());
    }
    print_damping_table(all, stdout);
    if (failed > 0) {
      status_.publish(wire::ServiceStatus::FAILED, 0, std::to_string(failed) + " of " + std::to_string(cases_.size()) + " case(s) failed");
      std::fprintf(stderr, "pdsim: %d of %zu case(s) failed; results in %s\n", failed, cases_.size(), out_.c_str());
      return code;
    }
    status_.publish(wire::ServiceStatus::DONE, 0, "");
    std::printf("done: %zu case(s) in %.3g s wall; results in %s\n", cases_.size(), wall_, out_.c_str());
    return 0;
  }

  Scenario scenario_;
  RunOptions options_;
  std::string out_;
  std::vector<CaseSpec> cases_;
  std::string run_id_;
  transport::Participant participant_;
  RunStatus status_;
  std::vector<CaseOutcome> outcomes_;
  std::atomic<size_t> next_{0};
  double wall_ = 0;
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
  try {
    Run run(scenario, options, out);
    return run.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdsim: run failed: %s\n", e.what());
    return 1;
  }
}

}  // namespace pdsim::orchestrator
