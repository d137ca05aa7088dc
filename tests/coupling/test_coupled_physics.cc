// The coupled run against references: a damper that is only an added mass against the closed
// form of the SDOF with m + m_p, the energy ledger of a real (impacting) damper, and the
// PARALLEL-SERIAL difference shrinking with the exchange interval.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "adapters/sdof/oscillator.h"
#include "coupling/coupled_run.h"
#include "scenario_builders.h"

namespace pdsim {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;
constexpr double kRadius = 0.01, kDensity = 7850, kMass = 2, kFn = 20, kZeta = 0.01, kG = 9.81;
constexpr double kForce = 0.3, kFreq = 0.97 * kFn;  // below resonance, peak accel < 0.6 g

double ball_mass() { return kDensity * 4.0 / 3.0 * M_PI * kRadius * kRadius * kRadius; }

std::string seated_sdof(const std::string& coupling, int windows) {
  return test::seated_ball_scenario(
      kRadius,
      strf("sdof { body: \"mass\" mass: %g natural_frequency: %g damping_ratio: %g force { amplitude: %g "
           "frequency: %.17g } output: DISPLACEMENT }",
           kMass, kFn, kZeta, kForce, kFreq),
      strf("coupling { %s } control { windows: %d }", coupling.c_str(), windows));
}

// q(t) of every exchange of a coupled run.
struct Trace {
  std::vector<double> t, q;
};

Trace run_trace(const std::string& text) {
  CoupledRun run(test::scenario_from_text(text));
  Trace tr;
  run.on_exchange([&tr](const ExchangeRecord& r) {
    tr.t.push_back(r.time);
    tr.q.push_back(r.measured[0]);
  });
  while (!run.finished()) run.run_window();
  return tr;
}

// From the static equilibrium under the ball's weight, q = -m_p g / k + y with
// (m + m_p) y'' + c y' + k y = F sin(W t), y(0) = y'(0) = 0: the closed form (steady state plus
// the start transient) of DampedOscillator. The ball never leaves the cap (peak acceleration
// about 0.5 g) and its contact (k_n = 1e7 N/m, 2.8 kHz) is quasi-static at 19 Hz, so the only
// departures are the coupling's: the wrench lags one exchange interval, an apparent damping
// of -m_p w^2 dt_c, 0.4% of c at the automatic interval. Tolerance: 1% of the peak response.
TEST(CoupledSdof, SeatedBallIsAnAddedMass) {
  const Trace tr = run_trace(seated_sdof("", 8));
  const double k = kMass * std::pow(kTwoPi * kFn, 2), c = 2 * kZeta * std::sqrt(k * kMass);
  const double mp = ball_mass();
  const DampedOscillator with_ball(kMass + mp, k, c), bare(kMass, k, c);
  const HarmonicLoad load{0, kForce, kTwoPi * kFreq, 0};
  double err = 0, err_bare = 0, peak = 0;
  for (size_t i = 0; i < tr.t.size(); ++i) {
    const double y = tr.q[i] + mp * kG / k;
    err = std::max(err, std::fabs(y - with_ball.propagate({0, 0}, load, 0, tr.t[i]).q));
    err_bare = std::max(err_bare, std::fabs(y - bare.propagate({0, 0}, load, 0, tr.t[i]).q));
    peak = std::max(peak, std::fabs(y));
  }
  std::printf("added mass: peak %.4g m, max error vs m+m_p %.3g (%.3g%%), vs m alone %.3g (%.3g%%)\n",
              peak, err, 100 * err / peak, err_bare, 100 * err_bare / peak);
  EXPECT_LT(err, 0.01 * peak);
  EXPECT_GT(err_bare, 5 * 0.01 * peak);  // the test tells the ball's mass apart
}

// PARALLEL runs the DEM on the acceleration of t_k held constant where SERIAL interpolates to
// t_k+1: the interval-mean wrench differs by O(dt_c), so the responses' difference should fall
// at first order as the exchange interval halves. Reference: the SERIAL run at the same n.
TEST(CoupledSdof, ParallelApproachesSerialAsTheIntervalShrinks) {
  std::vector<double> diffs;
  const int ns[] = {64, 32, 16, 8};
  for (int n : ns) {
    const Trace s = run_trace(seated_sdof(strf("dem_steps_per_exchange: %d scheme: SERIAL", n), 3));
    const Trace p = run_trace(seated_sdof(strf("dem_steps_per_exchange: %d scheme: PARALLEL", n), 3));
    double d = 0, peak = 0;
    for (size_t i = 0; i < s.q.size() && i < p.q.size(); ++i) {
      d = std::max(d, std::fabs(s.q[i] - p.q[i]));
      peak = std::max(peak, std::fabs(s.q[i]));
    }
    diffs.push_back(d / peak);
  }
  for (size_t i = 0; i < diffs.size(); ++i) {
    std::printf("n = %d: max |q_parallel - q_serial| / peak = %.3g", ns[i], diffs[i]);
    if (i > 0) std::printf("  observed order %.2f", std::log2(diffs[i - 1] / diffs[i]));
    std::printf("\n");
  }
  for (size_t i = 1; i < diffs.size(); ++i) EXPECT_LT(diffs[i], 0.7 * diffs[i - 1]) << "n = " << ns[i];
}

// A bed of 40 balls thrown against both caps (about 2 g): the bookkeeping of a window,
// energy in - structural damping - damper dissipation = change of the structure's and the
// particles' energy, must close. What does not close: the DEM ledger's own residual (about
// 1e-3 of the wall work at 32 steps per contact, as pmb-cylinder's note measures) and the
// interface: the structure books the interval-mean wrench on its own path, the DEM the
// instantaneous forces on the interpolated path (their difference is the "damper work + wall
// work" printed). The residual is compared with the damper's dissipation, the smallest term
// it could hide in (the energy put in is 100x larger while the structure rings up).
// Tolerance: 1% of the dissipation (measured 0.2%, the interface term 0.45%).
TEST(CoupledSdof, EnergyBookkeepingOfAnImpactingDamper) {
  const std::string text = R"(name: "bed"
scene {
  name: "bed"
  material { name: "steel" density: 7850 youngs_modulus: 210e9 poisson_ratio: 0.3 }
  interaction { material_a: "steel" material_b: "steel" restitution: 0.6 friction: 0.3 }
  interaction { material_a: "steel" material_b: "wall" restitution: 0.6 friction: 0.3 }
  contact { normal: LSD tangential: COULOMB lsd_stiffness: 1e5 coulomb_viscosity: 2.0 }
  gravity { z: -9.81 }
  body { name: "mass" motion { at_rest: true }
         cavity { name: "cup" cylinder { axis { z: 1 } radius: 0.008 length: 0.03 } } }
  particles { name: "balls" cavity: "cup" material: "steel" radius: 0.0015 count: 40
              packing { seed: 3 settle: true settle_time: 0.05 } }
  time_step { fraction_of_contact: 0.03125 }
  guards { max_overlap_fraction: 0.2 }
  duration: 0.1
}
structure { sdof { body: "mass" mass: 2 natural_frequency: 20 damping_ratio: 0.01
                   force { amplitude: 8 frequency: 20 } } }
control { windows: 4 }
)";
  CoupledRun run(test::scenario_from_text(text));
  double in = 0, residual = 0, damper = 0, interface = 0;
  while (!run.finished()) {
    const WindowSummary w = run.run_window();
    in += w.energy_in();
    residual += w.balance_residual();
    damper += w.damper().total();
    interface += w.damper_work() + w.wall_work();
    std::printf("window %u: in %.4g J, structural damping %.4g J, damper %.4g J, dE_s %.4g J, dE_p %.4g J, residual %.3g J, rms %.3g m/s^2\n",
                w.index(), w.energy_in(), w.structural_damping(), w.damper().total(),
                w.structure_energy_change(), w.particle_energy_change(), w.balance_residual(), w.response_rms());
  }
  std::printf("total: in %.4g J, damper %.4g J, residual %.3g J (%.3g%% of in), damper work + wall work %.3g J\n",
              in, damper, residual, 100 * residual / in, interface);
  EXPECT_GT(damper, 5e-4);  // the bed flies (about 3 g at the end), not a bed at rest
  EXPECT_LT(std::fabs(residual), 0.01 * damper);
  EXPECT_LT(std::fabs(interface), 0.02 * damper);
}

}  // namespace
}  // namespace pdsim
