// The monitor keeps the latest Telemetry of each (run, case, service) and the latest
// ServiceStatus of each (run, service). A run has ended when its orchestrator reported DONE or
// FAILED, or when every service seen of it did (a run driven by another orchestrator), or is
// gone when every process of it lost liveliness without saying so (killed). Only reads: it
// publishes nothing, so attaching or leaving never disturbs a run.
#include "monitor/monitor_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <tuple>

#include "cosim/service_args.h"
#include "monitor/run_tap.h"
#include "run_id.h"
#include "transport/transport.h"

namespace pdsim::monitor {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::chrono::milliseconds kRefresh{1000};  // table redraw; telemetry comes every 0.5 s

using RowKey = std::tuple<std::string, uint32_t, std::string>;  // run, case, service

// A run whose every process lost liveliness is gone once its orchestrator (the pid in its run
// id) does not run on this host, two leases on; a run of another host after 30 s.
constexpr std::chrono::seconds kGoneAfter{2};
constexpr std::chrono::seconds kGoneElsewhereAfter{30};
// With --run: nothing of the run heard in this long, and its orchestrator not running here.
constexpr std::chrono::seconds kNotFoundAfter{5};

enum class RunEnd { kRunning, kDone, kFailed, kGone };

bool final_state(wire::ServiceStatus::State s) {
  return s == wire::ServiceStatus::DONE || s == wire::ServiceStatus::FAILED;
}

const char* end_name(RunEnd e) {
  switch (e) {
    case RunEnd::kDone: return "DONE";
    case RunEnd::kFailed: return "FAILED";
    case RunEnd::kGone: return "GONE";
    case RunEnd::kRunning: break;
  }
  return "RUNNING";
}

// The liveliness of a run's status writers (one per process).
struct RunLife {
  std::map<uint64_t, bool> alive;  // writer -> alive
  std::optional<Clock::time_point> all_lost_since;
};

double progress_pct(const wire::Telemetry& t) {
  return t.total_steps() > 0 ? 100.0 * static_cast<double>(t.header().step()) / static_cast<double>(t.total_steps()) : 0;
}

class Monitor {
 public:
  explicit Monitor(const MonitorOptions& options) : options_(options), tty_(isatty(STDOUT_FILENO) != 0) {
    if (options_.csv_path.empty()) return;
    const bool fresh = !std::filesystem::exists(options_.csv_path) || std::filesystem::file_size(options_.csv_path) == 0;
    csv_.open(options_.csv_path, std::ios::app);
    if (!csv_) throw std::runtime_error("cannot append to " + options_.csv_path);
    if (fresh)
      csv_ << "wall_s,run,case,service,step,total_steps,progress_pct,sim_time,steps_per_second,"
              "response_rms,force_amplitude,dissipated_energy\n";
  }

  void add(const Tapped& t) {
    if (t.liveliness) {
      RunLife& life = lives_[t.run_id];
      life.alive[t.liveliness->writer] = t.liveliness->alive;
      const bool any = std::any_of(life.alive.begin(), life.alive.end(), [](const auto& w) { return w.second; });
      if (any) life.all_lost_since.reset();
      else if (!life.all_lost_since) life.all_lost_since = Clock::now();
      runs_.insert(t.run_id);
    } else if (t.status) {
      statuses_[{t.run_id, t.status->header().sender()}] = *t.status;
      runs_.insert(t.run_id);
    } else if (t.telemetry) {
      const wire::Telemetry& m = *t.telemetry;
      rows_[{t.run_id, m.header().case_id(), m.header().sender()}] = m;
      runs_.insert(t.run_id);
      changed_ = true;
      if (csv_.is_open()) {
        char line[512];
        std::snprintf(line, sizeof line, "%.3f,%s,%u,%s,%llu,%llu,%.3f,%.9g,%.6g,%.9g,%.9g,%.9g\n", wall(),
                      t.run_id.c_str(), m.header().case_id(), m.header().sender().c_str(),
                      static_cast<unsigned long long>(m.header().step()),
                      static_cast<unsigned long long>(m.total_steps()), progress_pct(m), m.header().time(),
                      m.steps_per_second(), m.response_rms(), m.force_amplitude(), m.dissipated_energy());
        csv_ << line;
        csv_.flush();  // a reader (a test, tail -f) sees the rows as they come
      }
    }
  }

  // How the run ended, or kRunning while it goes on.
  RunEnd ended(const std::string& run) const {
    const auto orchestrator = statuses_.find({run, cosim::kOrchestratorService});
    if (orchestrator != statuses_.end() && final_state(orchestrator->second.state()))
      return orchestrator->second.state() == wire::ServiceStatus::DONE ? RunEnd::kDone : RunEnd::kFailed;
    bool any = false, failed = false, open = false;
    for (const auto& [key, s] : statuses_) {
      if (key.first != run || key.second == cosim::kOrchestratorService) continue;
      open |= !final_state(s.state());
      any = true;
      failed |= s.state() == wire::ServiceStatus::FAILED;
    }
    if (any && !open) return failed ? RunEnd::kFailed : RunEnd::kDone;
    return gone(run) ? RunEnd::kGone : RunEnd::kRunning;
  }

  // Every process of the run lost liveliness and none said the run ended.
  bool gone(const std::string& run) const {
    const auto life = lives_.find(run);
    if (life == lives_.end() || !life->second.all_lost_since) return false;
    const auto lost = Clock::now() - *life->second.all_lost_since;
    if (lost >= kGoneAfter && !orchestrator::process_running(orchestrator::orchestrator_pid_of(run))) return true;
    return lost >= kGoneElsewhereAfter;
  }

  // Every run seen has ended (with --run: that one); nullopt while one goes on.
  std::optional<int> exit_code() const {
    if (runs_.empty()) return std::nullopt;
    int code = 0;
    for (const std::string& run : runs_) {
      const RunEnd e = ended(run);
      if (e == RunEnd::kRunning) return std::nullopt;
      if (e != RunEnd::kDone) code = 1;
    }
    return code;
  }

  // "run R: DONE", or why it failed or is gone: the FAILED statuses' words, the last states.
  std::string end_line(const std::string& run) const {
    const RunEnd e = ended(run);
    std::string line = "run " + run + ": " + end_name(e);
    if (e == RunEnd::kDone) return line;
    if (e == RunEnd::kGone) {
      const pid_t pid = orchestrator::orchestrator_pid_of(run);
      line += ": every process of the run lost liveliness without reporting an end (killed?)";
      if (pid > 0 && !orchestrator::process_running(pid))
        line += "; its orchestrator (pid " + std::to_string(pid) + ") does not run on this host";
    }
    std::string states;
    for (const auto& [key, s] : statuses_) {
      if (key.first != run) continue;
      states += (states.empty() ? "" : ", ") + key.second + " " + wire::ServiceStatus::State_Name(s.state()) +
                " at step " + std::to_string(s.header().step());
      if (!s.message().empty() && (e == RunEnd::kGone || s.state() == wire::ServiceStatus::FAILED))
        states += " (" + s.message() + ")";
    }
    return line + (states.empty() ? "" : "; last states: " + states);
  }

  void draw(bool force) {
    if (!changed_ && !force) return;
    changed_ = false;
    if (tty_) std::fputs("\033[H\033[J", stdout);  // redraw in place on a terminal; append in a log
    std::printf("pdsim monitor  %s  wall %.1f s\n", options_.run_id.empty() ? "all runs" : options_.run_id.c_str(), wall());
    std::printf("%-36s %4s %-14s %-8s %7s %10s %10s %11s %9s %11s\n", "RUN", "CASE", "SERVICE", "STATE",
                "PROG%", "SIM_T[s]", "STEPS/s", "RMS", "FORCE[N]", "DISSIP[J]");
    for (const auto& [key, t] : rows_) {
      const auto& [run, case_id, service] = key;
      const auto s = statuses_.find({run, service});
      const std::string state = s == statuses_.end() ? "?" : wire::ServiceStatus::State_Name(s->second.state());
      std::printf("%-36s %4u %-14s %-8s %7.1f %10.4f %10.4g %11.4g %9.4g %11.4g\n", run.c_str(), case_id,
                  service.c_str(), state.c_str(), progress_pct(t), t.header().time(), t.steps_per_second(),
                  t.response_rms(), t.force_amplitude(), t.dissipated_energy());
    }
    std::fflush(stdout);
  }

  double wall() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  const std::set<std::string>& runs() const { return runs_; }

 private:
  MonitorOptions options_;
  bool tty_;
  Clock::time_point start_ = Clock::now();
  std::ofstream csv_;
  std::map<RowKey, wire::Telemetry> rows_;
  std::map<std::pair<std::string, std::string>, wire::ServiceStatus> statuses_;  // (run, service)
  std::set<std::string> runs_;
  std::map<std::string, RunLife> lives_;
  bool changed_ = false;
};

// With --run: nothing of the run was heard, and the orchestrator its id names does not run on
// this host: the run has ended, or was killed, before the monitor attached.
bool run_not_found(const MonitorOptions& options, const Monitor& monitor) {
  if (options.run_id.empty() || !monitor.runs().empty() || monitor.wall() < kNotFoundAfter.count()) return false;
  return !orchestrator::process_running(orchestrator::orchestrator_pid_of(options.run_id));
}

}  // namespace

int run_monitor(const MonitorOptions& options) {
  try {
    transport::configure_dds(options.dds_config);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdsim monitor: --dds-config: %s\n", e.what());
    return 2;
  }
  try {
    Monitor monitor(options);
    RunTap tap(options.run_id.empty() ? "*" : options.run_id);
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(options.timeout));
    auto next_draw = Clock::now() + kRefresh;
    bool noted = false;  // "nothing seen yet", once
    for (;;) {
      for (const Tapped& t : tap.poll(std::chrono::milliseconds(100))) monitor.add(t);
      if (const std::optional<int> code = monitor.exit_code()) {
        monitor.draw(true);
        for (const std::string& run : monitor.runs()) std::printf("%s\n", monitor.end_line(run).c_str());
        return *code;
      }
      if (run_not_found(options, monitor)) {
        std::fprintf(stderr,
                     "pdsim monitor: run %s not found: nothing of it was heard in %lld s and its orchestrator "
                     "(pid %d) does not run on this host; it has ended or was killed (its results directory's "
                     "summary.json says how it ended)\n",
                     options.run_id.c_str(), static_cast<long long>(kNotFoundAfter.count()),
                     static_cast<int>(orchestrator::orchestrator_pid_of(options.run_id)));
        return 1;
      }
      if (!noted && monitor.runs().empty() && monitor.wall() >= kNotFoundAfter.count()) {
        noted = true;
        std::fprintf(stderr, "pdsim monitor: %s seen yet; waiting up to --timeout (%g s)\n",
                     options.run_id.empty() ? "no run" : ("nothing of run " + options.run_id).c_str(), options.timeout);
      }
      if (Clock::now() >= deadline) {
        monitor.draw(true);
        std::fprintf(stderr, "pdsim monitor: timeout after %g s; %zu run(s) seen, not all ended\n", options.timeout,
                     monitor.runs().size());
        return 124;
      }
      if (Clock::now() >= next_draw) {
        monitor.draw(false);
        next_draw = Clock::now() + kRefresh;
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdsim monitor: %s\n", e.what());
    return 2;
  }
}

}  // namespace pdsim::monitor
