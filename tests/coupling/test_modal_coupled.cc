// The modal structure in a coupled run: one mode against the sdof model with the same damper,
// and the energy bookkeeping of a bed that flies in a box which also turns with the beam's slope.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "coupling/coupled_run.h"
#include "modal_builders.h"

namespace pdsim {
namespace {

std::vector<double> measured_trace(const std::string& text) {
  CoupledRun run(test::scenario_from_text(text));
  std::vector<double> trace;
  run.on_exchange([&trace](const ExchangeRecord& r) { trace.push_back(r.measured[0]); });
  while (!run.finished()) run.run_window();
  return trace;
}

// The seated ball of test_coupled_physics on an sdof and on the same system written as one
// mode: the structure is the same bit for bit, so the particle solver sees the same motion and
// the runs agree to round-off (asked: 1e-9 of the peak).
TEST(CoupledModal, OneModeWithTheSeatedBallIsTheSdofRun) {
  const std::string control = "control { windows: 2 }";
  const std::vector<double> sdof = measured_trace(
      test::seated_ball_scenario(0.01,
                                 "sdof { body: \"mass\" mass: 2 natural_frequency: 20 "
                                 "damping_ratio: 0.01 force { amplitude: 0.3 frequency: 19.4 } }",
                                 control));
  const std::vector<double> modal = measured_trace(test::seated_ball_scenario(
      0.01,
      "modal { body: \"mass\" modes { mode { frequency: 20 damping_ratio: 0.01 modal_mass: 2 "
      "attachment { translation { z: 1 } } "
      "drive: 1 measurement: 1 } } force { amplitude: 0.3 frequency: 19.4 } }",
      control));
  ASSERT_EQ(sdof.size(), modal.size());
  double peak = 0, diff = 0;
  for (size_t i = 0; i < sdof.size(); ++i) {
    peak = std::max(peak, std::fabs(sdof[i]));
    diff = std::max(diff, std::fabs(sdof[i] - modal[i]));
  }
  std::printf("%zu exchanges: peak %.4g m/s^2, max |modal - sdof| %.3g\n", sdof.size(), peak, diff);
  EXPECT_LE(diff, 1e-9 * peak);
}

// 40 balls in a box on a bracket 20 mm beyond the tip of a horizontal cantilever (3 modes,
// bending along y, gravity -z), driven at the first mode until the bed flies (about 2 g): the
// particles' force along y has a moment about z on the tip, which does work on the slope, and
// the box turns. The window balance (energy in - structural damping - damper dissipation =
// change of the structure's and the particles' energy) must close as the sdof one does
// (test_coupled_physics): the residual within 1% of the damper's dissipation (measured 0.24%;
// leaving the moment out of the generalised force makes it 5%).
TEST(CoupledModal, EnergyBookkeepingOfAFlyingBedThatTurns) {
  const std::string text = R"(name: "beam-bed"
scene {
  name: "beam-bed"
  material { name: "steel" density: 7850 youngs_modulus: 210e9 poisson_ratio: 0.3 }
  interaction { material_a: "steel" material_b: "steel" restitution: 0.6 friction: 0.3 }
  interaction { material_a: "steel" material_b: "wall" restitution: 0.6 friction: 0.3 }
  contact { normal: LSD tangential: COULOMB lsd_stiffness: 1e5 coulomb_viscosity: 2.0 }
  gravity { z: -9.81 }
  body { name: "tip" motion { at_rest: true }
         cavity { name: "box" box { center { x: 0.02 z: 0.012 } half_extents { x: 0.008 y: 0.008 z: 0.01 } } } }
  particles { name: "balls" cavity: "box" material: "steel" radius: 0.0015 count: 40
              packing { seed: 3 settle: true settle_time: 0.05 } }
  time_step { fraction_of_contact: 0.03125 }
  guards { max_overlap_fraction: 0.2 }
  duration: 0.1
}
structure { modal { body: "tip"
  cantilever { length: 0.6 bending_stiffness: 12 mass_per_length: 0.47 modes: 3 damping_ratio: 0.02
               axis { x: 1 } deflection { y: 1 } }
  force { amplitude: 0.25 frequency: 7.6 } } }
coupling { dem_steps_per_exchange: 8 }
control { windows: 4 }
)";
  CoupledRun run(test::scenario_from_text(text));
  double in = 0, residual = 0, damper = 0, interface = 0, peak_turn = 0;
  run.on_exchange([&](const ExchangeRecord& r) {
    peak_turn = std::max(peak_turn, std::fabs(r.body.rotation.m[1][0]));
  });
  while (!run.finished()) {
    const WindowSummary w = run.run_window();
    in += w.energy_in();
    residual += w.balance_residual();
    damper += w.damper().total();
    interface += w.damper_work() + w.wall_work();
    std::printf(
        "window %u: in %.4g J, structural damping %.4g J, damper %.4g J, dE_s %.4g J, dE_p %.4g J, "
        "residual %.3g J, rms %.3g m/s^2\n",
        w.index(), w.energy_in(), w.structural_damping(), w.damper().total(),
        w.structure_energy_change(), w.particle_energy_change(), w.balance_residual(),
        w.response_rms());
  }
  std::printf(
      "total: in %.4g J, damper %.4g J, residual %.3g J (%.3g%% of the damper's), damper work + "
      "wall work "
      "%.3g J; peak turn of the box %.3g mrad\n",
      in, damper, residual, 100 * residual / damper, interface, 1e3 * std::asin(peak_turn));
  EXPECT_GT(damper, 1e-4);     // the bed flies, not a bed at rest
  EXPECT_GT(peak_turn, 1e-3);  // and the box turns
  EXPECT_LT(std::fabs(residual), 0.01 * damper);
  EXPECT_LT(std::fabs(interface), 0.02 * damper);
}

}  // namespace
}  // namespace pdsim
