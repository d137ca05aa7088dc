// pdsim-dem-serve --run-id R --case N[,M,...] (--secret-fd N | --secret-file FILE) [--service dem-0]
// [--dds-config FILE] [--backend B]: the particle solver as a DDS service; the orchestrator
// starts it (docs/cosim.md). With several cases (pdsim run --batch), each runs in a thread of
// its own and their scenes advance together where they can (dem/core/batch_host.h).
#include <algorithm>
#include <cstdio>
#include <exception>
#include <thread>
#include <vector>

#include "dem/core/batch_host.h"
#include "dem/serve/dem_service.h"

namespace {

// Every case's service in its own thread; the exit code is the worst of theirs (a guard 3, bad
// input 2, a failure 1).
int serve_cases(const pdsim::cosim::ServiceArgs& args) {
  pdsim::SolverOptions options;
  options.backend = pdsim::parse_backend(args.backend);
  pdsim::BatchHost host(args.cases, options);
  std::vector<int> codes(args.cases.size(), 0);
  std::vector<std::thread> threads;
  for (size_t k = 0; k < args.cases.size(); ++k)
    threads.emplace_back([&, k] {
      pdsim::cosim::ServiceArgs one = args;
      one.case_id = args.cases[k];
      one.cases = {args.cases[k]};
      codes[k] = pdsim::cosim::serve_dem(one, &host);
    });
  for (std::thread& t : threads) t.join();
  return *std::max_element(codes.begin(), codes.end());
}

}  // namespace

int main(int argc, char** argv) {
  pdsim::cosim::ServiceArgs args;
  try {
    args = pdsim::cosim::parse_service_args(argc, argv, pdsim::cosim::kDemService);
    if (args.cases.size() > 1 && !args.restore.empty())
      throw std::invalid_argument("--restore with --case " + std::to_string(args.cases.size()) +
                                  " cases: a resumed case runs in a process of its own; give one case");
    pdsim::parse_backend(args.backend);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdsim-dem-serve: %s\nusage: pdsim-dem-serve --run-id R --case N[,M,...] "
                 "(--secret-fd N | --secret-file FILE) [--service NAME] [--dds-config FILE] [--backend auto|cpu|cuda]\n", e.what());
    return 2;
  }
  if (args.cases.size() > 1) return serve_cases(args);
  return pdsim::cosim::serve_dem(args);
}
