// The built-in structural models on their own (no particles): the SDOF against the damped
// oscillator's closed form, Newmark's order, energy bookkeeping, checkpoints, the registry.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "adapters/prescribed/prescribed_structure.h"
#include "adapters/sdof/oscillator.h"
#include "adapters/sdof/sdof_structure.h"
#include "model_restore.h"
#include "scenario_builders.h"
#include "structure/binary_io.h"
#include "structure/registry.h"

namespace pdsim {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;
constexpr double kMass = 2, kFn = 20;

std::string sdof_text(const std::string& excitation, double zeta, const std::string& more = "") {
  return strf("sdof { body: \"mass\" mass: %g natural_frequency: %g damping_ratio: %g %s %s }",
              kMass, kFn, zeta, excitation.c_str(), more.c_str());
}

SdofStructure make_sdof(const std::string& excitation, double zeta, const std::string& more = "") {
  return SdofStructure(test::scenario_from_text(test::seated_ball_scenario(0.005, sdof_text(excitation, zeta, more))));
}

const std::vector<BodyWrench> kNoWrench(1);

// Runs to time `t_end` in steps of h; returns the model's state.
OscillatorState run(SdofStructure* s, double h, double t_end, const std::vector<BodyWrench>& w = kNoWrench) {
  const long n = std::lround(t_end / h);
  for (long i = 0; i < n; ++i) s->advance(h, w);
  return s->state();
}

// Free vibration from q0: q = exp(-zeta wn t) (q0 cos wd t + q0 zeta wn / wd sin wd t), written
// out here rather than taken from DampedOscillator. EXACT is exact for any step: round-off only.
TEST(Sdof, ExactFreeVibrationMatchesClosedForm) {
  const double zeta = 0.02, q0 = 1e-3, wn = kTwoPi * kFn, wd = wn * std::sqrt(1 - zeta * zeta);
  SdofStructure s = make_sdof("force { amplitude: 0 frequency: 20 }", zeta);
  s.set_state({q0, 0});
  for (double t : {0.013, 0.25, 1.0}) {
    SdofStructure m = s;
    const OscillatorState got = run(&m, 1e-3, t);
    const double tt = static_cast<double>(std::lround(t / 1e-3)) * 1e-3;
    const double expect = std::exp(-zeta * wn * tt) * (q0 * std::cos(wd * tt) + q0 * zeta * wn / wd * std::sin(wd * tt));
    EXPECT_NEAR(got.q, expect, 1e-12 * q0) << "t = " << tt;
  }
}

// Steady state under F sin(Omega t): amplitude F / sqrt((k - m Omega^2)^2 + (c Omega)^2). After
// 25 time constants 1/(zeta wn) the start transient is e^-25 = 1e-11 of its size.
TEST(Sdof, ExactForcedSteadyStateMatchesClosedForm) {
  const double zeta = 0.05, f = 18, F = 2, wn = kTwoPi * kFn, w = kTwoPi * f;
  const double k = kMass * wn * wn, c = 2 * zeta * std::sqrt(k * kMass);
  const double expect = F / std::hypot(k - kMass * w * w, c * w);
  SdofStructure s = make_sdof(strf("force { amplitude: %g frequency: %g }", F, f), zeta, "output: DISPLACEMENT");
  run(&s, 1e-3, 25 / (zeta * wn));
  double peak = 0;
  for (int i = 0; i < 2000; ++i) {  // two periods at 1e-4 / 1/18
    s.advance(1e-4, kNoWrench);
    peak = std::max(peak, std::fabs(s.measured()[0]));
  }
  // Sampling at 1e-4 s catches the crest to cos(w 5e-5) = 1 - 3e-5.
  EXPECT_NEAR(peak, expect, 5e-5 * expect);
}

// Base excitation: the absolute acceleration's steady amplitude is the transmissibility
// A sqrt(k^2 + (c w)^2) / sqrt((k - m w^2)^2 + (c w)^2).
TEST(Sdof, ExactBaseExcitationTransmissibility) {
  const double zeta = 0.05, f = 22, A = 3, wn = kTwoPi * kFn, w = kTwoPi * f;
  const double k = kMass * wn * wn, c = 2 * zeta * std::sqrt(k * kMass);
  const double expect = A * std::hypot(k, c * w) / std::hypot(k - kMass * w * w, c * w);
  SdofStructure s = make_sdof(strf("base { acceleration: %g frequency: %g }", A, f), zeta);
  run(&s, 1e-3, 25 / (zeta * wn));
  double peak = 0;
  for (int i = 0; i < 2000; ++i) {
    s.advance(1e-4, kNoWrench);
    peak = std::max(peak, std::fabs(s.measured()[0]));
  }
  EXPECT_NEAR(peak, expect, 1e-4 * expect);
}

// Undamped and forced at its natural frequency (F cos(w t), from rest) the mass rings up as
// x = F / (2 m w) t sin(w t), the secular solution; from F sin(w t) it is
// F / (2 m w^2) (sin(w t) - w t cos(w t)). EXACT must follow it: round-off only, so 1e-9 of the
// envelope F t / (2 m w) after 2000 steps (each step's error is ~1e-16 of it).
TEST(Sdof, ExactUndampedAtResonanceFollowsTheSecularSolution) {
  const double F = 2, w = kTwoPi * kFn, h = 2.5e-4;
  for (const double phase : {kTwoPi / 4, 0.0}) {
    const std::string force = strf("force { amplitude: %g frequency: %g phase: %.17g }", F, kFn, phase);
    SdofStructure s = make_sdof(force, 0, "output: DISPLACEMENT");
    for (int i = 1; i <= 2000; ++i) {
      s.advance(h, kNoWrench);
      if (i % 250 != 0) continue;
      const double t = i * h, envelope = F * t / (2 * kMass * w);
      const double expect =
          phase != 0 ? envelope * std::sin(w * t)
                     : F / (2 * kMass * w * w) * (std::sin(w * t) - w * t * std::cos(w * t));
      ASSERT_TRUE(std::isfinite(s.state().q)) << "t = " << t << ", phase " << phase;
      EXPECT_NEAR(s.state().q, expect, 1e-9 * envelope) << "t = " << t << ", phase " << phase;
    }
  }
}

// Forced within 1e-9 (and 1e-12) of resonance, undamped: x = F / (m (w^2 - W^2)) (sin W t - (W/w)
// sin w t), written without cancellation as 2 cos((W+w)t/2) sin((W-w)t/2) - ((W-w)/w) sin w t
// over -(W-w)(W+w) (W - w is exact in floating point). A steady state F/(k - m W^2) some 10^9
// times the response, cancelled by a free vibration as large, would leave ~1e-7 of it in error;
// the response stays within 1e-9 of the envelope F t / (2 m w) over 10^4 steps.
TEST(Oscillator, NearResonanceKeepsItsPrecision) {
  const double m = kMass, k = kMass * std::pow(kTwoPi * kFn, 2), F = 2, h = 5e-5;
  const double w = std::sqrt(k / m);  // as DampedOscillator computes omega_n
  const DampedOscillator osc(m, k, 0);
  for (const double detuning : {1e-9, 1e-12}) {
    const double W = w * (1 + detuning), d = W - w;
    const HarmonicLoad load{0, F, W, 0};
    OscillatorState x;
    double worst = 0;
    for (int i = 0; i < 10000; ++i) {
      x = osc.propagate(x, load, i * h, h);
      const double t = (i + 1) * h;
      const double beat = 2 * std::cos(0.5 * (W + w) * t) * std::sin(0.5 * d * t);
      const double expect = F / (m * -(d * (W + w))) * (beat - d / w * std::sin(w * t));
      worst = std::max(worst, std::fabs(x.q - expect) / (F * t / (2 * m * w)));
    }
    EXPECT_LT(worst, 1e-9) << "detuning " << detuning;
  }
}

// Average acceleration is second order: halving h quarters the error against EXACT (which is
// exact here). Observed order within 0.1 of 2.
TEST(Sdof, NewmarkConvergesAtSecondOrder) {
  const std::string force = "force { amplitude: 2 frequency: 18 }";
  SdofStructure exact = make_sdof(force, 0.02);
  const double t_end = 0.2, q_ref = run(&exact, 1e-3, t_end).q;
  double previous = 0;
  for (double h : {1e-3, 5e-4, 2.5e-4}) {
    SdofStructure nm = make_sdof(force, 0.02, "integrator: NEWMARK");
    const double error = std::fabs(run(&nm, h, t_end).q - q_ref);
    if (previous > 0) {
      const double order = std::log2(previous / error);
      EXPECT_NEAR(order, 2.0, 0.1) << "h = " << h;
    }
    previous = error;
  }
}

// stored - stored(0) = input - damping + damper_work. EXACT integrates the terms by 5-point
// Gauss over the exact path (error ~ (w h)^10), Newmark's midpoint terms close its discrete
// balance exactly: both to 1e-9 of the energy put in.
TEST(Sdof, EnergyBalanceCloses) {
  std::vector<BodyWrench> w(1);
  w[0].force = {0, 0, -3};
  for (const char* integrator : {"EXACT", "NEWMARK"}) {
    SdofStructure s = make_sdof("force { amplitude: 2 frequency: 19 }", 0.01, std::string("integrator: ") + integrator);
    const double e0 = s.energy().stored;
    run(&s, 2e-4, 0.3, w);
    const StructureEnergy e = s.energy();
    EXPECT_GT(e.input, 0);
    EXPECT_NEAR(e.stored - e0, e.input - e.damping + e.damper_work, 1e-9 * e.input) << integrator;
  }
}

// A checkpoint taken mid-run continues bit for bit in a fresh model.
TEST(Sdof, CheckpointRestoreRoundTrip) {
  SdofStructure a = make_sdof("base { displacement: 1e-4 frequency: 19 }", 0.01);
  run(&a, 1e-4, 0.01);
  std::stringstream saved;
  a.checkpoint(saved);
  run(&a, 1e-4, 0.01);
  SdofStructure b = make_sdof("base { displacement: 1e-4 frequency: 19 }", 0.01);
  b.restore(saved);
  run(&b, 1e-4, 0.01);
  EXPECT_EQ(a.state().q, b.state().q);
  EXPECT_EQ(a.state().v, b.state().v);
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.energy().input, b.energy().input);
  std::stringstream foreign("not a checkpoint at all");
  EXPECT_THROW(b.restore(foreign), std::runtime_error);
}

// The checkpoint layout restart files already hold: the header (magic and its NUL), then t, q,
// q', the wrench, amplitude, frequency, phase, energy input, damping, damper work, stored.
// Written by hand, it restores, and the restored model writes the same bytes back.
TEST(Sdof, CheckpointLayoutRestoresAndIsWrittenBackUnchanged) {
  std::stringstream file;
  file.write("pdsim-sdof-checkpoint-1", 24);
  for (double v : {0.125, 1e-4, -2e-3, 0.75, 2e-4, 19.5, 0.3, 1.5, 0.25, -0.125, 1.0}) put(file, v);
  const std::string bytes = file.str();
  SdofStructure s = make_sdof("base { displacement: 1e-4 frequency: 19 }", 0.01);
  s.restore(file);
  EXPECT_EQ(s.time(), 0.125);
  EXPECT_EQ(s.state().q, 1e-4);
  EXPECT_EQ(s.state().v, -2e-3);
  const Excitation e = s.excitation();
  EXPECT_EQ(e.amplitude, 2e-4);
  EXPECT_EQ(e.frequency, 19.5);
  EXPECT_EQ(e.phase, 0.3);
  EXPECT_EQ(e.unit, "m");
  EXPECT_EQ(s.energy().input, 1.5);
  EXPECT_EQ(s.energy().damper_work, -0.125);
  std::stringstream again;
  s.checkpoint(again);
  EXPECT_EQ(again.str(), bytes);
}

TEST(Sdof, AForeignCheckpointIsRefusedNamingTheHeader) {
  SdofStructure s = make_sdof("force { amplitude: 1 frequency: 20 }", 0.01);
  const std::string message =
      "sdof restore: not an sdof checkpoint (expected header `pdsim-sdof-checkpoint-1`)";
  EXPECT_EQ(test::restore_error(&s, "not a checkpoint at all"), message);
  EXPECT_EQ(test::restore_error(&s, std::string("pdsim-modal-checkpoint-1", 25)), message);
  EXPECT_EQ(test::restore_error(&s, ""), message);
}

// preload: the mass starts in equilibrium under the damper's weight, so a constant wrench
// leaves it still (q = p/k) instead of starting a free vibration.
TEST(Sdof, PreloadStartsInEquilibrium) {
  std::vector<BodyWrench> w(1);
  w[0].force = {0, 0, -1.5};
  SdofStructure s = make_sdof("force { amplitude: 0 frequency: 20 }", 0.01);
  s.preload(w);
  const double k = kMass * std::pow(kTwoPi * kFn, 2);
  run(&s, 1e-3, 0.1, w);
  EXPECT_NEAR(s.state().q, -1.5 / k, 1e-12);
  EXPECT_NEAR(s.state().v, 0, 1e-12);
}

TEST(Registry, KnowsTheBuiltInModelsAndBuildsFromTheScenario) {
  const std::vector<std::string> names = StructuralModelRegistry::instance().names();
  EXPECT_EQ(names, (std::vector<std::string>{"gear", "mbdyn", "modal", "prescribed", "sdof"}));
  const Scenario s = test::scenario_from_text(test::seated_ball_scenario(0.005, sdof_text("force { amplitude: 1 frequency: 20 }", 0.01)));
  EXPECT_EQ(structural_model_name(s), "sdof");
  std::unique_ptr<StructuralModel> m = create_structural_model(s);
  EXPECT_NE(dynamic_cast<SdofStructure*>(m.get()), nullptr);
  EXPECT_EQ(m->bodies().at(0).name, "mass");
  EXPECT_EQ(m->excitation().unit, "N");
}

// Prescribed: the scene's own motion (motion.h), and its excitation can be rescaled.
TEST(Prescribed, FollowsTheSceneMotionAndRestores) {
  std::string text = test::seated_ball_scenario(0.005, "prescribed { }");
  const std::string rest = "motion { at_rest: true }";
  text.replace(text.find(rest), rest.size(),
               "motion { translation { axis { z: 1 } amplitude: 1e-3 frequency: 15 } }");
  const Scenario s = test::scenario_from_text(text);
  PrescribedStructure p(s);
  const PrescribedMotion motion(s.scene());
  for (int i = 0; i < 7; ++i) p.advance(1e-3, kNoWrench);
  EXPECT_EQ(p.kinematics()[0].position.z, motion.at(0, p.time()).position.z);
  EXPECT_EQ(p.excitation().frequency, 15);
  std::stringstream saved;
  p.set_excitation(2e-3, 16);
  p.checkpoint(saved);
  PrescribedStructure q(s);
  q.restore(saved);
  EXPECT_EQ(q.time(), p.time());
  EXPECT_EQ(q.excitation().amplitude, 2e-3);
  EXPECT_EQ(q.kinematics()[0].position.z, p.kinematics()[0].position.z);
}

// Its checkpoint layout: the header, then t, amplitude, frequency, energy input, damper work;
// written by hand it restores and is written back byte for byte. A foreign one is refused.
TEST(Prescribed, CheckpointLayoutRestoresAndForeignIsRefused) {
  std::string text = test::seated_ball_scenario(0.005, "prescribed { }");
  const std::string rest = "motion { at_rest: true }";
  text.replace(text.find(rest), rest.size(),
               "motion { translation { axis { z: 1 } amplitude: 1e-3 frequency: 15 } }");
  PrescribedStructure p(test::scenario_from_text(text));
  std::stringstream file;
  file.write("pdsim-prescribed-checkpoint-1", 30);
  for (double v : {0.25, 2e-3, 16.0, 0.5, -0.25}) put(file, v);
  const std::string bytes = file.str();
  p.restore(file);
  EXPECT_EQ(p.time(), 0.25);
  EXPECT_EQ(p.excitation().amplitude, 2e-3);
  EXPECT_EQ(p.excitation().frequency, 16);
  EXPECT_EQ(p.energy().input, 0.5);
  EXPECT_EQ(p.energy().damper_work, -0.25);
  std::stringstream again;
  p.checkpoint(again);
  EXPECT_EQ(again.str(), bytes);
  EXPECT_EQ(test::restore_error(&p, std::string("pdsim-sdof-checkpoint-1", 24)),
            "prescribed restore: not a prescribed checkpoint (expected header "
            "`pdsim-prescribed-checkpoint-1`)");
}

}  // namespace
}  // namespace pdsim
