#include "cosim/service_args.h"

#include <stdexcept>

#include "adapters/sdk/registry.h"

namespace pdsim::cosim {

ServiceArgs parse_service_args(int argc, char** argv, const std::string& default_service) {
  ServiceArgs a;
  a.service = default_service;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
    const std::string v = argv[++i];
    if (flag == "--run-id") a.run_id = v;
    else if (flag == "--case") a.case_id = static_cast<uint32_t>(std::stoul(v));
    else if (flag == "--service") a.service = v;
    else if (flag == "--dds-config") a.dds_config = v;
    else if (flag == "--backend") a.backend = v;
    else if (flag == "--assignment-timeout") a.assignment_timeout = std::stod(v);
    else if (flag == "--restore") a.restore = v;
    else throw std::invalid_argument("unknown flag `" + flag + "`");
  }
  if (a.run_id.empty()) throw std::invalid_argument("missing --run-id (the orchestrator's run)");
  return a;
}

std::string structure_service_name(const Scenario& scenario) {
  return "adapter-" + structural_model_name(scenario);
}

}  // namespace pdsim::cosim
