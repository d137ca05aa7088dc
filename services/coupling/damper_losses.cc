#include "coupling/damper_losses.h"

#include "dem/core/ledger_check.h"

namespace pdsim {

void add_losses(EnergyLedger* sum, const EnergyLedger& l) {
  sum->set_wall_work(sum->wall_work() + l.wall_work());
  sum->set_normal_damping(sum->normal_damping() + l.normal_damping());
  sum->set_tangential_damping(sum->tangential_damping() + l.tangential_damping());
  sum->set_sliding_friction(sum->sliding_friction() + l.sliding_friction());
  sum->set_rolling(sum->rolling() + l.rolling());
  sum->set_tangential_stiffness(sum->tangential_stiffness() + l.tangential_stiffness());
}

DamperDissipation dissipation(const EnergyLedger& l) {
  DamperDissipation d;
  d.set_normal_damping(l.normal_damping());
  d.set_tangential_damping(l.tangential_damping());
  d.set_sliding_friction(l.sliding_friction());
  d.set_rolling(l.rolling());
  d.set_tangential_stiffness(l.tangential_stiffness());
  d.set_total(total_dissipation(l));
  return d;
}

}  // namespace pdsim
