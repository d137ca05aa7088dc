// The monitor keeps the latest Telemetry of each (run, case, service) and the latest
// ServiceStatus of each (run, service). A run has ended when its orchestrator reported DONE or
// FAILED, or when every service seen of it did (a run driven by another orchestrator). Only
// reads: it publishes nothing, so attaching or leaving never disturbs a run.
#include "monitor/monitor_command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <tuple>

#include "cosim/service_args.h"
#include "monitor/run_tap.h"
#include "transport/transport.h"

namespace pdsim::monitor {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::chrono::milliseconds kRefresh{1000};  // table redraw; telemetry comes every 0.5 s

using RowKey = std::tuple<std::string, uint32_t, std::string>;  // run, case, service

bool final_state(wire::ServiceStatus::State s) {
  return s == wire::ServiceStatus::DONE || s == wire::ServiceStatus::FAILED;
}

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
    if (t.status) {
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

  // The run's end state: DONE, FAILED, or STATE_UNSPECIFIED while it goes on.
  wire::ServiceStatus::State ended(const std::string& run) const {
    const auto orchestrator = statuses_.find({run, cosim::kOrchestratorService});
    if (orchestrator != statuses_.end() && final_state(orchestrator->second.state()))
      return orchestrator->second.state();
    bool any = false, failed = false;
    for (const auto& [key, s] : statuses_) {
      if (key.first != run || key.second == cosim::kOrchestratorService) continue;
      if (!final_state(s.state())) return wire::ServiceStatus::STATE_UNSPECIFIED;
      any = true;
      failed |= s.state() == wire::ServiceStatus::FAILED;
    }
    if (!any) return wire::ServiceStatus::STATE_UNSPECIFIED;
    return failed ? wire::ServiceStatus::FAILED : wire::ServiceStatus::DONE;
  }

  // Every run seen has ended (with --run: that one); nullopt while one goes on.
  std::optional<int> exit_code() const {
    if (runs_.empty()) return std::nullopt;
    int code = 0;
    for (const std::string& run : runs_) {
      const wire::ServiceStatus::State s = ended(run);
      if (s == wire::ServiceStatus::STATE_UNSPECIFIED) return std::nullopt;
      if (s == wire::ServiceStatus::FAILED) code = 1;
    }
    return code;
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
  bool changed_ = false;
};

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
    for (;;) {
      for (const Tapped& t : tap.poll(std::chrono::milliseconds(100))) monitor.add(t);
      if (const std::optional<int> code = monitor.exit_code()) {
        monitor.draw(true);
        for (const std::string& run : monitor.runs())
          std::printf("run %s: %s\n", run.c_str(), wire::ServiceStatus::State_Name(monitor.ended(run)).c_str());
        return *code;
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
