// Any registered StructuralModel as a DDS service: the structure's half of the step handshake
// and the adapter's half of the window handshake (docs/cosim.md).
#pragma once

#include "cosim/service_base.h"

namespace pdsim::cosim {

// Runs the assigned case to STOP; 0 done, 1 failed (FAILED status says why).
int serve_structure(const ServiceArgs& args);

}  // namespace pdsim::cosim
