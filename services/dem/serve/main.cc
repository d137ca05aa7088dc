// pdsim-dem-serve --run-id R --case N (--secret-fd N | --secret-file FILE) [--service dem-0]
// [--dds-config FILE] [--backend B]: the particle solver as a DDS service; the orchestrator
// starts it (docs/cosim.md).
#include <cstdio>
#include <exception>

#include "dem/serve/dem_service.h"

int main(int argc, char** argv) {
  pdsim::cosim::ServiceArgs args;
  try {
    args = pdsim::cosim::parse_service_args(argc, argv, pdsim::cosim::kDemService);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pdsim-dem-serve: %s\nusage: pdsim-dem-serve --run-id R --case N "
                 "(--secret-fd N | --secret-file FILE) [--service NAME] [--dds-config FILE] [--backend auto|cpu|cuda]\n", e.what());
    return 2;
  }
  return pdsim::cosim::serve_dem(args);
}
