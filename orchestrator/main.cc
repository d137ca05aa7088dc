// pdsim: the co-simulation orchestrator's command line.
//   pdsim run SCENARIO.pbtxt [--out DIR] [--force] [--dds-config FILE] [--backend auto|cpu|cuda] [--devices LIST|auto|none]
//             [--batch N]
//   pdsim run --resume DIR [--dds-config FILE] [--devices LIST|auto|none] [--batch N]
//   pdsim monitor [--run RUN_ID] [--csv FILE] [--timeout S] [--dds-config FILE]
//   pdsim validate SCENARIO.pbtxt|SCENE.pbtxt [--backend auto|cpu|cuda]
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "children.h"
#include "monitor/monitor_command.h"
#include "transport/peer_check.h"
#include "run_command.h"
#include "validate_command.h"

namespace {

constexpr const char* kUsage =
    "usage: pdsim run SCENARIO.pbtxt [--out DIR] [--force] [--dds-config FILE] [--backend auto|cpu|cuda]\n"
    "                [--devices 0,1,...|0-3|auto|none] [--batch N]\n"
    "       pdsim run --resume DIR [--dds-config FILE] [--devices ...] [--batch N]\n"
    "       pdsim monitor [--run RUN_ID] [--csv FILE] [--timeout S] [--dds-config FILE]\n"
    "       pdsim validate SCENARIO.pbtxt|SCENE.pbtxt [--backend auto|cpu|cuda]\n";

int usage_error(const std::string& what) {
  std::fprintf(stderr, "pdsim: %s\n%s", what.c_str(), kUsage);
  return 2;
}

// pdsim monitor's flags; without --run it watches every run.
int monitor_main(int argc, char** argv) {
  pdsim::monitor::MonitorOptions opt;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a != "--run" && a != "--csv" && a != "--timeout" && a != "--dds-config")
      return usage_error("unknown monitor argument `" + a + "`");
    if (i + 1 >= argc) return usage_error(a + " needs a value");
    const std::string v = argv[++i];
    if (v.empty()) return usage_error(a + " \"\": an empty value would be ignored; give a value, or drop " + a + " for its default");
    if (a == "--run") opt.run_id = v;
    else if (a == "--csv") opt.csv_path = v;
    else if (a == "--dds-config") opt.dds_config = v;
    else {
      char* end = nullptr;
      opt.timeout = std::strtod(v.c_str(), &end);
      if (end == v.c_str() || *end != '\0' || !(opt.timeout > 0)) return usage_error("--timeout needs seconds > 0");
    }
  }
  // The run id becomes the subscriber's partition, where '*' and '?' would be patterns.
  if (opt.run_id.find_first_of("*?[]\\") != std::string::npos) return usage_error("--run takes one run id, not a pattern");
  return pdsim::monitor::run_monitor(opt);
}

// pdsim validate's arguments: the scenario and an optional backend.
int validate_main(int argc, char** argv) {
  std::string path, backend = "auto";
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--backend") {
      if (i + 1 >= argc || argv[i + 1][0] == '\0') return usage_error("--backend needs a value: auto, cpu or cuda");
      backend = argv[++i];
    } else if (!a.empty() && a[0] != '-' && path.empty()) {
      path = a;
    } else {
      return usage_error("unknown validate argument `" + a + "`");
    }
  }
  if (path.empty()) return usage_error("validate needs a scenario or scene file");
  return pdsim::orchestrator::validate_scenario(path, backend);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::strcmp(argv[1], "--help") == 0 || std::strcmp(argv[1], "-h") == 0) {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  if (std::strcmp(argv[1], "monitor") == 0) return monitor_main(argc, argv);
  if (std::strcmp(argv[1], "validate") == 0) return validate_main(argc, argv);
  if (std::strcmp(argv[1], "run") != 0) return usage_error(std::string("unknown command `") + argv[1] + "`");
  // A child's lapsed lease is load, not death, while waitpid has not reported it.
  pdsim::transport::set_peer_running_check(pdsim::orchestrator::child_running);
  pdsim::orchestrator::RunOptions opt;
  bool backend_given = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" || a == "--dds-config" || a == "--backend" || a == "--resume" || a == "--devices") {
      if (i + 1 >= argc) return usage_error(a + " needs a value");
      // An empty value would silently mean the default (--out "" wrote to runs/<name>).
      if (argv[i + 1][0] == '\0' && a != "--devices")
        return usage_error(a + " \"\": an empty value would be ignored; give a value, or drop " + a + " for its default");
      (a == "--out"          ? opt.out_dir
       : a == "--dds-config" ? opt.dds_config
       : a == "--backend"    ? opt.backend
       : a == "--devices"    ? opt.devices
                             : opt.resume_dir) = argv[++i];
      if (a == "--devices" && opt.devices.empty()) return usage_error("--devices needs a value: 0,1,... or 0-3, auto or none");
      if (a == "--backend") backend_given = true;
    } else if (a == "--batch") {
      const std::string v = i + 1 < argc ? argv[++i] : "";
      if (v.empty() || v.size() > 6 || v.find_first_not_of("0123456789") != std::string::npos || std::stoi(v) < 1)
        return usage_error("--batch " + v + ": give the number of cases one particle solver hosts, a whole number >= 1 "
                           "(e.g. --batch 4; 1: each case its own)");
      opt.batch = std::stoi(v);
    } else if (a == "--force") {
      opt.force = true;
    } else if (!a.empty() && a[0] == '-') {
      return usage_error("unknown flag `" + a + "`");
    } else if (opt.scenario_path.empty()) {
      opt.scenario_path = a;
    } else {
      return usage_error("unexpected argument `" + a + "`");
    }
  }
  if (!opt.resume_dir.empty()) {
    // The run directory says what ran: another scenario, directory or backend would not
    // continue the same numbers.
    if (!opt.scenario_path.empty() || !opt.out_dir.empty() || backend_given || opt.force)
      return usage_error("--resume DIR takes the scenario, --out and --backend from DIR/run.json (and continues, never "
                         "replaces: no --force); give only --dds-config (and --devices, --batch)");
    return pdsim::orchestrator::resume_run(opt);
  }
  if (opt.scenario_path.empty()) return usage_error("missing the scenario file");
  return pdsim::orchestrator::run_scenario(opt);
}
