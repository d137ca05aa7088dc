// The damper's losses over a window: interval ledgers summed in exchange order, and the split by
// mechanism a window record carries. One place, so the in-process and DDS runs sum alike.
#pragma once

#include "results.pb.h"
#include "scenario.pb.h"

namespace pdsim {

// sum += l for the wall work and every loss (the state fields are left alone).
void add_losses(EnergyLedger* sum, const EnergyLedger& l);
// The losses of `l` by mechanism, with their total.
DamperDissipation dissipation(const EnergyLedger& l);

}  // namespace pdsim
