#include "cosim/service_args.h"

#include <stdexcept>

#include "structure/registry.h"
#include "transport/errors.h"

namespace pdsim::cosim {

namespace {

// The secret from the one source named (read now: --secret-fd's pipe is then closed).
transport::RunSecret read_secret(const std::string& fd, const std::string& file) {
  if (!fd.empty() && !file.empty()) throw std::invalid_argument("give --secret-fd or --secret-file, not both");
  if (fd.empty() && file.empty())
    throw std::invalid_argument(
        "missing --secret-fd N or --secret-file FILE: the run's secret (`pdsim run` passes --secret-fd to the "
        "services it starts; for a service you start yourself, give the --secret-file it printed, docs/cosim.md)");
  try {
    if (!file.empty()) return transport::read_run_secret_file(file);
    size_t end = 0;
    const int number = std::stoi(fd, &end);
    if (end != fd.size() || number < 3) throw std::invalid_argument("");
    return transport::read_run_secret_fd(number);
  } catch (const transport::TransportError& e) {
    throw std::invalid_argument(e.what());
  } catch (const std::logic_error&) {
    throw std::invalid_argument("--secret-fd " + fd + ": not a descriptor number above 2");
  }
}

// "3" or "0,1,2": case numbers, each once.
std::vector<uint32_t> parse_cases(const std::string& v) {
  std::vector<uint32_t> cases;
  size_t start = 0;
  for (;;) {
    const size_t end = v.find(',', start);
    const std::string item = v.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (item.empty() || item.size() > 9 || item.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument("--case " + v + ": `" + item +
                                  "` is not a case number; give one (--case 3) or a list (--case 0,1,2)");
    const auto c = static_cast<uint32_t>(std::stoul(item));
    for (uint32_t seen : cases)
      if (seen == c) throw std::invalid_argument("--case " + v + ": case " + item + " is named twice; name each case once");
    cases.push_back(c);
    if (end == std::string::npos) return cases;
    start = end + 1;
  }
}

}  // namespace

ServiceArgs parse_service_args(int argc, char** argv, const std::string& default_service) {
  ServiceArgs a;
  a.service = default_service;
  std::string secret_fd, secret_file;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (i + 1 >= argc) throw std::invalid_argument(flag + " needs a value");
    const std::string v = argv[++i];
    if (flag == "--run-id") a.run_id = v;
    else if (flag == "--case") {
      a.cases = parse_cases(v);
      a.case_id = a.cases.front();
    }
    else if (flag == "--service") a.service = v;
    else if (flag == "--dds-config") a.dds_config = v;
    else if (flag == "--backend") a.backend = v;
    else if (flag == "--assignment-timeout") a.assignment_timeout = std::stod(v);
    else if (flag == "--restore") a.restore = v;
    else if (flag == "--secret-fd") secret_fd = v;
    else if (flag == "--secret-file") secret_file = v;
    else throw std::invalid_argument("unknown flag `" + flag + "`");
  }
  if (a.run_id.empty()) throw std::invalid_argument("missing --run-id (the orchestrator's run)");
  a.secret = read_secret(secret_fd, secret_file);
  return a;
}

std::string structure_service_name(const Scenario& scenario) {
  return "adapter-" + structural_model_name(scenario);
}

std::chrono::nanoseconds step_timeout(const Scenario& scenario) {
  const double s = scenario.coupling().step_timeout() > 0 ? scenario.coupling().step_timeout() : 30;
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(s));
}

}  // namespace pdsim::cosim
