// pdsim-adapter --run-id R --case N (--secret-fd N | --secret-file FILE) --service adapter-<model>
// [--dds-config FILE]: hosts the scenario's registered StructuralModel (sdof, prescribed, ...) as
// a DDS service (docs/cosim.md).
#include <cstdio>
#include <exception>

#include "adapters/host/structure_service.h"

int main(int argc, char** argv) {
  pdsim::cosim::ServiceArgs args;
  try {
    args = pdsim::cosim::parse_service_args(argc, argv, "");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdsim-adapter: %s\nusage: pdsim-adapter --run-id R --case N "
                 "(--secret-fd N | --secret-file FILE) --service adapter-<model> [--dds-config FILE]\n", e.what());
    return 2;
  }
  if (args.cases.size() > 1) {
    std::fprintf(stderr, "pdsim-adapter: --case names %zu cases: an adapter serves one case; start one "
                 "for each (only the particle solver hosts several)\n", args.cases.size());
    return 2;
  }
  if (args.service.empty()) {
    std::fprintf(stderr, "pdsim-adapter: missing --service adapter-<model> (the orchestrator passes it)\n");
    return 2;
  }
  return pdsim::cosim::serve_structure(args);
}
