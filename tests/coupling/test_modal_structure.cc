// The `modal` structural model on its own (no particles): the cantilever's modes against the
// Euler-Bernoulli closed forms, the static modal sum against P L^3 / 3EI, a one-mode model
// against `sdof`, the forced steady state, energy bookkeeping, checkpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <cstdint>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "adapters/modal/cantilever.h"
#include "adapters/modal/modal_structure.h"
#include "adapters/sdof/sdof_structure.h"
#include "modal_builders.h"
#include "model_restore.h"
#include "structure/binary_io.h"

namespace pdsim {
namespace {

constexpr double kTwoPi = 6.283185307179586476925;
constexpr double kL = 0.6, kEI = 12, kM = 0.47;  // modal_builders.h's beam

// beta_n L of the clamped-free beam, as tabulated (Blevins, Formulas for natural frequency and
// mode shape, table 8-1), written out rather than taken from cantilever_root.
constexpr double kBetaL[] = {1.875104068711961, 4.694091132974175, 7.854757438237613,
                             10.99554073487547, 14.13716839104647, 17.27875953208824};

ModalStructure beam(const std::string& more,
                    const std::string& force = "force { amplitude: 1 frequency: 8 }",
                    const std::string& model_more = "") {
  return ModalStructure(test::modal_scenario(test::beam_text(more, force, model_more)));
}

std::vector<BodyWrench> wrench(const V3d& force, const V3d& moment = {}) {
  return {{force, moment}};
}

void run(StructuralModel* s, double h, double t_end,
         const std::vector<BodyWrench>& w = std::vector<BodyWrench>(1)) {
  const long n = std::lround(t_end / h);
  for (long i = 0; i < n; ++i) s->advance(h, w);
}

TEST(Cantilever, RootsSolveTheFrequencyEquation) {
  for (int n = 1; n <= 6; ++n) {
    const double bl = cantilever_root(n);
    EXPECT_NEAR(bl, kBetaL[n - 1], 1e-12 * bl) << "n = " << n;
    EXPECT_NEAR(std::cos(bl) * std::cosh(bl), -1, 1e-12 * std::cosh(bl)) << "n = " << n;
  }
  // Far out the roots approach (2n - 1) pi / 2.
  EXPECT_NEAR(cantilever_root(40), 79 * M_PI / 2, 1e-12);
}

// f_n = (beta_n L)^2 / (2 pi L^2) sqrt(EI / m); the shortest period is the highest mode's.
TEST(Cantilever, NaturalFrequenciesMatchEulerBernoulli) {
  const ModalStructure s = beam("modes: 6");
  ASSERT_EQ(s.modes().size(), 6u);
  for (int n = 0; n < 6; ++n) {
    const double expect = kBetaL[n] * kBetaL[n] / (kTwoPi * kL * kL) * std::sqrt(kEI / kM);
    const double got = s.modes()[n].omega / kTwoPi;
    std::printf("mode %d: f = %.9g Hz (Euler-Bernoulli %.9g Hz, relative difference %.2g)\n", n + 1,
                got, expect, got / expect - 1);
    EXPECT_NEAR(got, expect, 1e-6 * expect) << "mode " << n + 1;
  }
  EXPECT_NEAR(s.shortest_period(), kTwoPi / s.modes()[5].omega, 1e-15);
  EXPECT_EQ(beam("").modes().size(), 3u);  // modes: 0 means 3
}

// Composite Simpson over the beam of f(x), 4000 panels.
template <class F>
double over_beam(const F& f) {
  const int n = 4000;
  const double h = kL / n;
  double sum = f(0) + f(kL);
  for (int i = 1; i < n; ++i) sum += (i % 2 ? 4 : 2) * f(i * h);
  return sum * h / 3;
}

// Mass-normalised and orthogonal (integral of m w_i w_j = delta_ij), clamped (w = w' = 0 at 0),
// |w(L)| = 2 / sqrt(m L), w' the derivative of w — up to mode 20, where the hyperbolic terms
// reach e^61 and a naive cosh - s sinh keeps no digit.
TEST(Cantilever, ShapesAreMassNormalisedOrthogonalAndClamped) {
  for (int i : {1, 2, 3, 8, 20}) {
    const CantileverMode a(i, kL, kEI, kM);
    EXPECT_NEAR(over_beam([&](double x) { return kM * a.shape(x) * a.shape(x); }), 1, 1e-9)
        << "mode " << i;
    EXPECT_NEAR(a.shape(0), 0, 1e-12);
    EXPECT_NEAR(a.slope(0), 0, 1e-10);
    EXPECT_NEAR(std::fabs(a.shape(kL)), 2 / std::sqrt(kM * kL), 1e-9);
    const double x0 = 0.37 * kL, dx = 1e-6;
    EXPECT_NEAR(a.slope(x0), (a.shape(x0 + dx) - a.shape(x0 - dx)) / (2 * dx),
                1e-6 * std::fabs(a.slope(kL)));
    for (int j : {1, 2, 3, 8, 20}) {
      if (j == i) continue;
      const CantileverMode b(j, kL, kEI, kM);
      EXPECT_NEAR(over_beam([&](double x) { return kM * a.shape(x) * b.shape(x); }), 0, 1e-9)
          << i << ", " << j;
    }
  }
}

// The relative shortfall of the N-mode sum against the exact static deflection: the tip
// deflection's series is sum 4 P L^3 / (EI (beta_n L)^4) = P L^3 / 3EI, so N modes miss
// 12 sum_{n>N} (beta_n L)^-4 of it; the tip slope's terms fall as (beta_n L)^-3 (slower).
double deflection_tail(int modes) {
  double tail = 0;
  for (int n = modes + 1; n <= 200000; ++n) {
    const double bl = n <= 60 ? cantilever_root(n) : (2 * n - 1) * M_PI / 2;  // equal to e^-bL
    tail += 12 / (bl * bl * bl * bl);
  }
  return tail;
}

// Static deflection under a tip load P: the modal sum (q_n = P w_n(L) / w_n^2 from preload)
// against P L^3 / 3EI, slope P L^2 / 2EI; under a tip moment M: M L^2 / 2EI.
TEST(Cantilever, StaticTipDeflectionFromTheModalSum) {
  const double p = 2.0, exact = p * kL * kL * kL / (3 * kEI), slope_exact = p * kL * kL / (2 * kEI);
  for (int modes : {3, 10, 30}) {
    ModalStructure s = beam(strf("modes: %d", modes), "force { amplitude: 0 frequency: 8 }",
                            "output: DISPLACEMENT");
    s.preload(wrench({0, p, 0}));
    const double tip = s.measured()[0];
    const double slope = s.kinematics()[0].rotation.m[1][0];  // sin of the turn about z = x cross y
    const double tail = deflection_tail(modes);
    std::printf(
        "%2d modes: tip deflection %.10g m, P L^3/3EI %.10g m, shortfall %.3g (truncation estimate "
        "%.3g); "
        "slope shortfall %.3g\n",
        modes, tip, exact, 1 - tip / exact, tail, 1 - std::asin(slope) / slope_exact);
    // Exactly the truncation (the series is exact): to 1e-9 plus the tail's own float error.
    EXPECT_NEAR(1 - tip / exact, tail, 1e-9) << modes << " modes";
    // The slope series converges more slowly: its shortfall is about 0.13 / N^2 (printed).
    EXPECT_NEAR(std::asin(slope), slope_exact, 0.15 / (modes * modes) * slope_exact);
    EXPECT_NEAR(s.kinematics()[0].position.y, tip, 1e-15);  // the body sits at the tip
  }
  // A tip moment about z bends the tip along +y by M L^2 / 2EI.
  ModalStructure m =
      beam("modes: 30", "force { amplitude: 0 frequency: 8 }", "output: DISPLACEMENT");
  m.preload(wrench({}, {0, 0, 0.5}));
  const double expect = 0.5 * kL * kL / (2 * kEI);
  EXPECT_NEAR(m.measured()[0], expect, 2e-3 * expect);
}

const char* kOneModeSdof =
    "sdof { body: \"mass\" mass: 2 natural_frequency: 20 damping_ratio: 0.01 force { amplitude: 3 "
    "frequency: 19 "
    "phase: 0.3 } }";
// The same system as one mode: modal mass 2 kg with a unit shape, or mass-normalised (shape 1/sqrt
// 2).
std::string one_mode(bool mass_normalised) {
  const double shape = mass_normalised ? 1 / std::sqrt(2.0) : 1;
  return strf(
      "modal { body: \"mass\" modes { mode { frequency: 20 damping_ratio: 0.01 modal_mass: %g "
      "attachment { translation { z: %.17g } } drive: %.17g measurement: %.17g } } "
      "force { amplitude: 3 frequency: 19 phase: 0.3 } }",
      mass_normalised ? 0.0 : 2.0, shape, shape, shape);
}

// A one-mode modal model is the sdof model: same response under the same forcing and the
// same (changing) wrench, to 1e-9 of the peak (the unit-shape form is bit for bit the same).
TEST(Modal, OneModeIsTheSdofModel) {
  for (bool normalised : {false, true}) {
    SdofStructure sdof(test::modal_scenario(kOneModeSdof));
    ModalStructure modal(test::modal_scenario(one_mode(normalised)));
    sdof.preload(wrench({0, 0, -1}));
    modal.preload(wrench({0, 0, -1}));
    double peak = 0, err = 0, err_x = 0, err_e = 0;
    for (int i = 0; i < 3000; ++i) {
      const std::vector<BodyWrench> w = wrench({0.1, 0, -1 + 0.5 * std::sin(0.01 * i)});
      sdof.advance(1e-4, w);
      modal.advance(1e-4, w);
      peak = std::max(peak, std::fabs(sdof.measured()[0]));
      err = std::max(err, std::fabs(sdof.measured()[0] - modal.measured()[0]));
      err_x = std::max(err_x, norm(sdof.kinematics()[0].position - modal.kinematics()[0].position));
      err_e =
          std::max(err_e, std::fabs(sdof.energy().input - modal.energy().input) +
                              std::fabs(sdof.energy().damping - modal.energy().damping) +
                              std::fabs(sdof.energy().damper_work - modal.energy().damper_work));
    }
    std::printf(
        "%s: peak acceleration %.4g m/s^2, max difference %.3g (relative %.3g); position %.3g m; "
        "energies %.3g J\n",
        normalised ? "mass-normalised shape" : "unit shape, modal mass 2 kg", peak, err, err / peak,
        err_x, err_e);
    EXPECT_LE(err, 1e-9 * peak);
    EXPECT_LE(err_x, 1e-9 * norm(sdof.kinematics()[0].position) + 1e-15);
    EXPECT_LE(err_e, 1e-9 * sdof.energy().input);
    if (!normalised) {
      EXPECT_EQ(err, 0.0);
    }
    EXPECT_EQ(modal.shortest_period(), sdof.shortest_period());
  }
}

// Peak of |measured| over two periods sampled at 1e-4 s, after `settle` s at 1e-3 s.
double steady_peak(ModalStructure* s, double settle, double f) {
  run(s, 1e-3, settle);
  double peak = 0;
  for (int i = 0; i < std::lround(2 / f / 1e-4); ++i) {
    s->advance(1e-4, std::vector<BodyWrench>(1));
    peak = std::max(peak, std::fabs(s->measured()[0]));
  }
  return peak;
}

// One mode, driven at the tip: steady tip amplitude F w(L)^2 / sqrt((w^2 - W^2)^2 + (2 zeta w W)^2)
// with w(L)^2 = 4 / (m L); after 25 time constants the start transient is e^-25 of its size.
// Sampling at 1e-4 s catches the crest to 1 - (W 5e-5)^2 / 2.
TEST(Modal, SingleModeSteadyStateMatchesTheClosedForm) {
  const double f = 7.5, F = 1.5, zeta = 0.02;
  ModalStructure s =
      beam("modes: 1", strf("force { amplitude: %g frequency: %g }", F, f), "output: DISPLACEMENT");
  const double w = s.modes()[0].omega, W = kTwoPi * f;
  const double expect = F * 4 / (kM * kL) / std::hypot(w * w - W * W, 2 * zeta * w * W);
  const double got = steady_peak(&s, 25 / (zeta * w), f);
  std::printf(
      "one mode at %.3g Hz (f_1 %.4g Hz): tip amplitude %.8g m, closed form %.8g m (relative "
      "%.2g)\n",
      f, w / kTwoPi, got, expect, got / expect - 1);
  EXPECT_NEAR(got, expect, 5e-5 * expect);
}

// Three modes, driven at the tip, acceleration at mid-span: |W^2 sum w_n(d) w_n(m) / (w_n^2 - W^2 +
// 2i zeta w_n W)|.
TEST(Modal, ThreeModeSteadyStateIsTheModalSum) {
  const double f = 30, F = 1, zeta = 0.02;
  ModalStructure s =
      beam("modes: 3 measurement: 0.3", strf("force { amplitude: %g frequency: %g }", F, f));
  const double W = kTwoPi * f;
  std::complex<double> h = 0;
  for (int n = 1; n <= 3; ++n) {
    const CantileverMode m(n, kL, kEI, kM);
    const double w = m.omega();
    h += m.shape(kL) * m.shape(0.3) / std::complex<double>(w * w - W * W, 2 * zeta * w * W);
  }
  const double expect = F * W * W * std::abs(h);
  const double got = steady_peak(&s, 25 / (zeta * s.modes()[0].omega), f);
  std::printf(
      "three modes at %g Hz: mid-span acceleration %.8g m/s^2, modal sum %.8g (relative %.2g)\n", f,
      got, expect, got / expect - 1);
  EXPECT_NEAR(got, expect, 1e-4 * expect);
}

// stored - stored(0) = input - damping + damper_work, with a force and a moment on two bodies
// at different stations: to 1e-9 of the energy put in (Gauss on the exact path).
TEST(Modal, EnergyBalanceCloses) {
  std::string text = test::seated_ball_scenario(0.005, test::beam_text("attachment: [0.6, 0.4]"));
  text.replace(text.find("body: \"mass\""), 12, "body: [\"mass\", \"second\"]");
  text.replace(text.find("  particles"), 0,
               "  body { name: \"second\" motion { at_rest: true } }\n");
  ModalStructure s(test::scenario_from_text(text));
  const std::vector<BodyWrench> w = {{{0.05, -0.2, -1}, {0, 0, 0.03}},
                                     {{0, 0.1, 0}, {0.01, 0, -0.02}}};
  s.preload(w);
  const double e0 = s.energy().stored;
  for (int i = 0; i < 2000; ++i) s.advance(2e-4, w);
  const StructureEnergy e = s.energy();
  std::printf(
      "energy: in %.6g J, damping %.6g J, damper work %.6g J, stored change %.6g J, residual %.3g "
      "J\n",
      e.input, e.damping, e.damper_work, e.stored - e0,
      e.stored - e0 - (e.input - e.damping + e.damper_work));
  EXPECT_GT(e.input, 0);
  EXPECT_NEAR(e.stored - e0, e.input - e.damping + e.damper_work, 1e-9 * e.input);
  // The second body moves with the shapes at x = 0.4 (less than the tip) and turns about z.
  const std::vector<BodyKinematics> k = s.kinematics();
  EXPECT_NE(k[1].position.y, 0);
  EXPECT_NE(k[1].omega.z, 0);
  EXPECT_EQ(k[1].omega.x, 0);
}

// preload: start in equilibrium, so a constant wrench leaves the beam still.
TEST(Modal, PreloadStartsInEquilibrium) {
  ModalStructure s = beam("", "force { amplitude: 0 frequency: 8 }", "output: DISPLACEMENT");
  const std::vector<BodyWrench> w = wrench({0, -0.5, 0}, {0, 0, 0.01});
  s.preload(w);
  const double x0 = s.measured()[0];
  run(&s, 1e-3, 0.2, w);
  EXPECT_NEAR(s.measured()[0], x0, 1e-15);
  for (const OscillatorState& m : s.state()) EXPECT_NEAR(m.v, 0, 1e-13);
}

// A checkpoint taken mid-run continues bit for bit in a fresh model; a foreign one is refused.
TEST(Modal, CheckpointRestoreRoundTrip) {
  const std::vector<BodyWrench> w = wrench({0, 0.2, -1}, {0, 0, 0.01});
  ModalStructure a = beam("attachment: 0.5");
  run(&a, 1e-4, 0.013, w);
  a.set_excitation(2.5, 8.5);
  std::stringstream saved;
  a.checkpoint(saved);
  run(&a, 1e-4, 0.02, w);
  ModalStructure b = beam("attachment: 0.5");
  b.restore(saved);
  run(&b, 1e-4, 0.02, w);
  for (size_t n = 0; n < a.state().size(); ++n) {
    EXPECT_EQ(a.state()[n].q, b.state()[n].q);
    EXPECT_EQ(a.state()[n].v, b.state()[n].v);
  }
  EXPECT_EQ(a.time(), b.time());
  EXPECT_EQ(a.measured()[0], b.measured()[0]);
  EXPECT_EQ(a.kinematics()[0].alpha.z, b.kinematics()[0].alpha.z);
  EXPECT_EQ(a.energy().input, b.energy().input);
  EXPECT_EQ(a.energy().damping, b.energy().damping);
  EXPECT_EQ(a.energy().damper_work, b.energy().damper_work);
  EXPECT_EQ(b.excitation().amplitude, 2.5);
  EXPECT_EQ(b.excitation().frequency, 8.5);
  std::stringstream foreign("not a checkpoint at all");
  EXPECT_THROW(b.restore(foreign), std::runtime_error);
  std::stringstream four_modes;
  beam("modes: 4").checkpoint(four_modes);
  EXPECT_THROW(b.restore(four_modes), std::runtime_error);
}

// The checkpoint layout restart files already hold: the header (magic and its NUL), the mode
// count, t, amplitude, frequency, phase, energy input, damping, damper work, stored, then q, q'
// and the wrench per mode. Written by hand it restores, and is written back byte for byte.
TEST(Modal, CheckpointLayoutRestoresAndIsWrittenBackUnchanged) {
  ModalStructure m = beam("modes: 2");
  std::stringstream file;
  file.write("pdsim-modal-checkpoint-1", 25);
  put(file, uint64_t{2});
  for (double v : {0.5, 2.5, 8.5, -0.7, 1.25, 0.5, 0.125, 0.875}) put(file, v);
  for (double v : {1e-3, -0.02, 0.1, -2e-4, 0.03, -0.05}) put(file, v);
  const std::string bytes = file.str();
  m.restore(file);
  EXPECT_EQ(m.time(), 0.5);
  EXPECT_EQ(m.excitation().amplitude, 2.5);
  EXPECT_EQ(m.excitation().frequency, 8.5);
  EXPECT_EQ(m.excitation().phase, -0.7);
  EXPECT_EQ(m.state()[1].q, -2e-4);
  EXPECT_EQ(m.state()[1].v, 0.03);
  std::stringstream again;
  m.checkpoint(again);
  EXPECT_EQ(again.str(), bytes);
  EXPECT_EQ(test::restore_error(&m, std::string("pdsim-sdof-checkpoint-1", 24)),
            "modal restore: not a modal checkpoint (expected header `pdsim-modal-checkpoint-1`)");
}

}  // namespace
}  // namespace pdsim
