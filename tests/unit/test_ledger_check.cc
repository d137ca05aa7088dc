// The energy ledger's own check (dem/core/ledger_check.h): the residual's share of what the
// ledger books, and the warning a run gives past kLedgerResidualLimit, word for word where it
// carries the numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "dem/core/ledger_check.h"

namespace pdsim {
namespace {

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(LedgerCheck, SumsEveryLossAndTheSignedStiffnessTerm) {
  EnergyLedger l;
  l.set_normal_damping(1);
  l.set_tangential_damping(0.25);
  l.set_sliding_friction(0.5);
  l.set_rolling(0.125);
  l.set_tangential_stiffness(-0.0625);
  l.set_wall_work(7);  // not a loss
  EXPECT_EQ(total_dissipation(l), 1.8125);
  l.set_kinetic_translation(2);
  l.set_kinetic_rotation(0.5);
  l.set_potential_gravity(-4);
  l.set_elastic(0.25);
  EXPECT_EQ(mechanical_energy(l), -1.25);
  // In play: the grains' own motion (not the bodies'), what they store, and how much their
  // energy changed either way.
  l.set_kinetic_relative(0.125);
  EXPECT_EQ(energy_in_play(l, -0.5), 0.875);
  EXPECT_EQ(energy_in_play(l, 0.5), 0.875);
}

TEST(LedgerCheck, ShareIsOfTheDissipationOrOfTheEnergyInPlay) {
  EXPECT_DOUBLE_EQ(ledger_residual_share(-2e-3, 1.0, 0.1), 2e-3);    // the losses dominate
  EXPECT_DOUBLE_EQ(ledger_residual_share(2e-3, 0.0, 4.0), 5e-4);     // an elastic run
  EXPECT_EQ(ledger_residual_share(0, 0, 0), 0);                     // nothing happened
  EXPECT_TRUE(std::isinf(ledger_residual_share(1e-9, 0, 0)));        // energy from nothing
  EXPECT_TRUE(std::isnan(ledger_residual_share(std::numeric_limits<double>::quiet_NaN(), 1, 1)));
  EXPECT_TRUE(std::isnan(ledger_residual_share(std::numeric_limits<double>::infinity(), 1, 1)));
}

TEST(LedgerCheck, NoWarningWithinTheLimit) {
  EXPECT_EQ(ledger_residual_warning("the run's energy ledger", 0.99e-3, 1.0, 0.5), "");
  EXPECT_EQ(ledger_residual_warning("the run's energy ledger", -1e-3, 1.0, 0.5), "");
  EXPECT_EQ(ledger_residual_warning("the run's energy ledger", 5e-6, 0.0, 0.01), "");
}

TEST(LedgerCheck, WarningGivesTheNumbersAndWhatToTry) {
  const std::string w = ledger_residual_warning("the run's energy ledger", -0.0123, 2.5, 0.1);
  EXPECT_EQ(w,
            "the run's energy ledger: the energy balance misses by -0.0123 J, 0.492% of the 2.5 J "
            "dissipated (more than 0.1%): its losses and energies are uncertain to that order; "
            "halve the time step (time_step.fraction_of_contact) and compare; in float, try "
            "precision: DOUBLE");
  // Judged against the energy in play when the run loses less than it moves.
  const std::string elastic = ledger_residual_warning("window 3's particle ledger", 3e-6, 0, 1e-3);
  EXPECT_TRUE(contains(elastic, "window 3's particle ledger: the energy balance misses by 3e-06 J, "
                                "0.3% of the 0.001 J in play (kinetic relative to the bodies, "
                                "elastic, and the change)"))
      << elastic;
}

TEST(LedgerCheck, NotANumberIsAlwaysAWarning) {
  const std::string w = ledger_residual_warning(
      "the run's energy ledger", std::numeric_limits<double>::quiet_NaN(), 1.0, 1.0);
  EXPECT_TRUE(contains(w, "the run's energy ledger: the energy balance's residual is nan: some "
                          "energy booked was not finite"))
      << w;
  EXPECT_TRUE(contains(w, "precision: DOUBLE")) << w;
}

}  // namespace
}  // namespace pdsim
