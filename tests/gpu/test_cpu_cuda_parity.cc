// CPU against CUDA on scenarios/pmb-cylinder.pbtxt (1000 balls, LSD + Coulomb, 15 Hz / 8.2 g).
// Double: from one settled state, the trajectories agree to 1e-9 relative over 1000 steps (the
// backends differ only in summation order, so the gap is rounding amplified by the collisions).
// Float: from one settled bed, after 2 periods of spin-up, the wrench and dissipated power
// averaged over 16 periods agree within 1% (chaos decorrelates float trajectories within a few
// periods, so only averages can agree; the per-period scatter is printed to show what 1% is
// against the noise: its standard error over 16 periods is a few tenths of a percent).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

#include "dem/core/motion.h"
#include "dem/core/settling.h"
#include "dem/scene/scene_io.h"
#include "test_backend.h"

namespace pdsim {
namespace {

Scene pmb(const char* precision) {
  Scene s = load_scene_file(PDSIM_SOURCE_DIR "/scenarios/pmb-cylinder.pbtxt");
  s.set_precision(std::string(precision) == "FLOAT" ? FLOAT : DOUBLE);
  return s;
}

std::unique_ptr<ParticleSolver> make(const Scene& s, Backend b) {
  SolverOptions o;
  o.backend = b;
  return ParticleSolver::create(s, o);
}

// Both backends from one bed settled on the CPU (history-free scene: the CPU's checkpoint
// restarts on CUDA), so they differ only from the first step on.
std::pair<std::unique_ptr<ParticleSolver>, std::unique_ptr<ParticleSolver>> settled_pair(const Scene& scene) {
  auto cpu = make(scene, Backend::kCpu);
  settle_packing(*cpu, scene);
  std::stringstream settled;
  cpu->checkpoint(settled);
  auto gpu = make(scene, Backend::kCuda);
  gpu->restore(settled);
  return {std::move(cpu), std::move(gpu)};
}

class Parity : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string why;
    if (!cuda_device_present(&why)) GTEST_SKIP() << "CPU-vs-CUDA parity skipped: " << why;
  }
};

TEST_F(Parity, DoubleTrajectoriesAgreeOverThousandSteps) {
  const Scene scene = pmb("DOUBLE");
  auto [cpu, gpu] = settled_pair(scene);
  const PrescribedMotion motion(scene);
  const double interval = 100 * cpu->dt();
  double worst_x = 0, worst_v = 0, worst_f = 0;
  for (int k = 0; k < 10; ++k) {
    const IntervalResult rc = cpu->advance(interval, motion);
    const IntervalResult rg = gpu->advance(interval, motion);
    const ParticleSnapshot a = cpu->snapshot(), b = gpu->snapshot();
    double scale_x = 0, scale_v = 0;
    for (size_t i = 0; i < a.position.size(); ++i) {
      scale_x = std::max(scale_x, norm(a.position[i]));
      scale_v = std::max(scale_v, norm(a.velocity[i]));
    }
    for (size_t i = 0; i < a.position.size(); ++i) {
      worst_x = std::max(worst_x, norm(a.position[i] - b.position[i]) / scale_x);
      worst_v = std::max(worst_v, norm(a.velocity[i] - b.velocity[i]) / scale_v);
    }
    worst_f = std::max(worst_f, norm(rc.mean[0].force - rg.mean[0].force) / norm(rc.mean[0].force));
  }
  std::printf("double, 1000 steps: max |dx|/max|x| = %.3g, max |dv|/max|v| = %.3g, "
              "mean wrench %.3g relative\n", worst_x, worst_v, worst_f);
  EXPECT_LT(worst_x, 1e-9);
  EXPECT_LT(worst_v, 1e-9);
  EXPECT_LT(worst_f, 1e-9);
}

struct Averages {
  double power = 0;     // W, dissipated
  double force = 0;     // N, mean wall force along the axis
  double power_se = 0;  // W, standard error of the mean over the periods
};

double dissipated(const EnergyLedger& l) {
  return l.normal_damping() + l.tangential_damping() + l.sliding_friction() + l.rolling() +
         l.tangential_stiffness();
}

Averages shake(ParticleSolver& solver, const Scene& scene, double period, int spin_up, int periods) {
  const PrescribedMotion motion(scene);
  solver.advance(spin_up * period, motion);
  std::vector<double> power;
  Averages a;
  for (int k = 0; k < periods; ++k) {
    const IntervalResult r = solver.advance(period, motion);
    power.push_back(dissipated(r.losses) / period);
    a.power += power.back() / periods;
    a.force += r.mean[0].force.z / periods;
  }
  double var = 0;
  for (double p : power) var += (p - a.power) * (p - a.power) / (periods - 1);
  a.power_se = std::sqrt(var / periods);
  return a;
}

TEST_F(Parity, FloatAveragesAgreeWithinOnePercent) {
  const Scene scene = pmb("FLOAT");
  auto [cpu, gpu] = settled_pair(scene);
  const double period = std::round(1 / 15.0 / cpu->dt()) * cpu->dt();  // whole steps
  const int spin_up = 2, periods = 16;
  const Averages c = shake(*cpu, scene, period, spin_up, periods);
  const Averages g = shake(*gpu, scene, period, spin_up, periods);
  std::printf("float, %d periods after %d: power cpu %.5g +- %.2g W cuda %.5g +- %.2g W (%+.3g%%); "
              "mean Fz cpu %.5g N cuda %.5g N (%+.3g%%)\n", periods, spin_up, c.power, c.power_se, g.power,
              g.power_se, 100 * (g.power / c.power - 1), c.force, g.force, 100 * (g.force / c.force - 1));
  EXPECT_NEAR(g.power / c.power, 1.0, 0.01);
  EXPECT_NEAR(g.force / c.force, 1.0, 0.01);
}

}  // namespace
}  // namespace pdsim
