#include "dem/core/ledger_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "dem/core/format.h"

namespace pdsim {

double total_dissipation(const EnergyLedger& l) {
  return l.normal_damping() + l.tangential_damping() + l.sliding_friction() + l.rolling() +
         l.tangential_stiffness();
}

double mechanical_energy(const EnergyLedger& l) {
  return l.kinetic_translation() + l.kinetic_rotation() + l.potential_gravity() + l.elastic();
}

double energy_in_play(const EnergyLedger& state, double energy_change) {
  return state.kinetic_relative() + state.elastic() + std::fabs(energy_change);
}

double ledger_residual_share(double residual, double dissipated, double in_play) {
  if (!std::isfinite(residual)) return std::numeric_limits<double>::quiet_NaN();
  const double scale = std::max(dissipated, in_play);
  if (!(scale > 0)) return residual == 0 ? 0 : std::numeric_limits<double>::infinity();
  return std::fabs(residual) / scale;
}

std::string ledger_residual_warning(const std::string& what, double residual, double dissipated,
                                    double in_play) {
  const double share = ledger_residual_share(residual, dissipated, in_play);
  if (share <= kLedgerResidualLimit) return "";
  const std::string advice =
      "halve the time step (time_step.fraction_of_contact) and compare; in float, try "
      "precision: DOUBLE";
  if (std::isnan(share))
    return strf("%s: the energy balance's residual is %g: some energy booked was not finite, "
                "and neither the losses nor the energies can be trusted; %s",
                what.c_str(), residual, advice.c_str());
  const bool by_losses = dissipated >= in_play;
  return strf("%s: the energy balance misses by %.3g J, %.3g%% of the %.4g J %s (more than %g%%): "
              "its losses and energies are uncertain to that order; %s",
              what.c_str(), residual, 100 * share, by_losses ? dissipated : in_play,
              by_losses ? "dissipated"
                        : "in play (kinetic relative to the bodies, elastic, and the change)",
              100 * kLedgerResidualLimit, advice.c_str());
}

}  // namespace pdsim
