// The control library on its own (no solver): the amplitude controller against plants with a
// known RMS(amplitude), the case driver's sequencing, the case list, and the identification
// against exact SDOF FRFs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

#include "control/amplitude_controller.h"
#include "control/case_driver.h"
#include "control/case_list.h"
#include "control/identification.h"
#include "control/settling.h"

namespace pdsim {
namespace {

// Drives a controller on a plant whose RMS after each window relaxes towards rms_of(amplitude)
// by the factor `memory` (a transient decaying window by window). Returns the final decision.
ControlDecision drive(AmplitudeController& c, const std::function<double(double)>& rms_of, double memory,
                      int max_windows = 500) {
  double rms = 0;
  ControlDecision d;
  for (int w = 0; w < max_windows; ++w) {
    rms = memory * rms + (1 - memory) * rms_of(c.amplitude());
    d = c.observe(rms);
    if (d.action == ControlAction::kAccept || d.action == ControlAction::kFail) return d;
  }
  return d;
}

ControlSettings settings(double target) {
  ControlSettings s;
  s.target = target;
  s.tolerance = 1e-3;
  s.steady_tolerance = 1e-4;
  return s;
}

TEST(AmplitudeController, LinearPlantTakesOneProportionalStep) {
  AmplitudeController c(settings(9.80665), 1.0);
  const ControlDecision d = drive(c, [](double a) { return 3.7 * a; }, 0.5);
  ASSERT_EQ(d.action, ControlAction::kAccept) << d.failure;
  EXPECT_EQ(c.updates(), 1u);  // RMS ~ amplitude: the first (proportional) step lands on it
  EXPECT_NEAR(3.7 * c.amplitude() / 9.80665, 1.0, 1e-3);
}

TEST(AmplitudeController, SecantConvergesOnANonlinearPlant) {
  AmplitudeController c(settings(2.0), 0.1);
  // A damper that stiffens the response: RMS grows like amplitude^0.6.
  const ControlDecision d = drive(c, [](double a) { return 1.3 * std::pow(a, 0.6); }, 0.3);
  ASSERT_EQ(d.action, ControlAction::kAccept) << d.failure;
  EXPECT_NEAR(1.3 * std::pow(c.amplitude(), 0.6) / 2.0, 1.0, 1.1e-3);
  EXPECT_LE(c.updates(), 6u);
}

TEST(AmplitudeController, NearlyFlatResponseDoesNotThrowTheSecantFar) {
  // A saturated damper: the RMS barely grows with the amplitude (slope 1e-4), the target is 20%
  // above it. The secant through two such steady points lands ~800x higher; their RMS differ by
  // less than their errors, so the step stays proportional (1.2x here), and a secant would be
  // held to twice the proportional log-step (1.2^2 = 1.44x), so no update more than that.
  ControlSettings s = settings(1.2);
  s.max_updates = 6;
  AmplitudeController c(s, 1.0);
  std::vector<double> amplitudes{c.amplitude()};
  drive(
      c,
      [&](double a) {
        if (a != amplitudes.back()) amplitudes.push_back(a);
        return 1.0 + 1e-4 * a;
      },
      0.0);
  ASSERT_GE(amplitudes.size(), 3u) << "the secant never ran";
  for (size_t k = 1; k < amplitudes.size(); ++k)
    EXPECT_LE(amplitudes[k] / amplitudes[k - 1], 1.2 * 1.2 * 1.0001)
        << "update " << k << ": " << amplitudes[k - 1] << " -> " << amplitudes[k];
}

// Two steady points whose RMS differ by less than two steady tolerances (0.80 and 0.805 here,
// each known to about 1%) say nothing of the slope: the secant through them would aim at 11
// (and be held to twice the proportional log-step, 1.93); the proportional step stands.
TEST(AmplitudeController, UnresolvedPointsGiveTheProportionalStep) {
  ControlSettings s;
  s.target = 1.0;
  s.tolerance = 0.03;
  s.steady_tolerance = 0.01;
  s.steady_windows = 2;
  AmplitudeController c(s, 1.0);
  ControlDecision d;
  for (int w = 0; w < 40 && d.action != ControlAction::kUpdate; ++w) d = c.observe(0.8);
  ASSERT_EQ(d.action, ControlAction::kUpdate) << d.failure;
  EXPECT_NEAR(d.amplitude, 1.25, 1e-12);  // proportional
  d = ControlDecision();
  for (int w = 0; w < 40 && d.action != ControlAction::kUpdate; ++w) d = c.observe(0.805);
  ASSERT_EQ(d.action, ControlAction::kUpdate) << d.failure;
  EXPECT_NEAR(d.amplitude, 1.25 / 0.805, 1e-12);
}

// Accepted on measured windows only: the trend of the last M + 1 windows flat within the
// steady tolerance. (This test once pinned "M window-to-window changes below the tolerance",
// then "two M-window means agree"; see the damper plants below.)
TEST(AmplitudeController, AcceptsOnlyWhenTheMeasuredTrendIsFlat) {
  ControlSettings s = settings(1.0);
  s.steady_windows = 3;
  AmplitudeController c(s, 1.0);
  // On target but still settling by half of what is left per window: the prediction knows the
  // level after a few windows, the measured windows change by more than 1e-4 for 13.
  double rms = 0.5, gap = 0.5;
  unsigned accepted = 0;
  for (unsigned w = 1; w <= 30 && !accepted; ++w) {
    const ControlDecision d = c.observe(rms);
    ASSERT_NE(d.action, ControlAction::kUpdate) << "window " << w;
    if (d.action == ControlAction::kAccept) accepted = w;
    gap *= 0.5;
    rms = 1 - gap;
  }
  // The trend of the last 4 windows (3 changes, the largest 2^-(w-2)) is below 1e-4 per window
  // from window 15 on, and not before window 14.
  EXPECT_GE(accepted, 14u);
  EXPECT_LE(accepted, 16u);
}

TEST(AmplitudeController, AScatterBelowTheToleranceIsSteady) {
  ControlSettings s = settings(1.0);
  s.steady_windows = 2;
  s.steady_tolerance = 0.01;
  s.tolerance = 0.01;
  AmplitudeController c(s, 1.0);
  // +-0.8% from window to window (uniform, a fixed seed), no trend: the differences of pure
  // scatter show |z| of about 1/2, so the point is accepted once a transient that decays so
  // fast would be gone (ln 0.01 / ln 0.5: 7 windows), not after kPatience.
  std::mt19937 rng(1);
  ControlDecision d;
  unsigned w = 0;
  while (w < 40 && d.action == ControlAction::kWait) {
    d = c.observe(1 + 0.008 * (2 * static_cast<double>(rng()) / 4294967296.0 - 1));
    ++w;
  }
  EXPECT_EQ(d.action, ControlAction::kAccept) << d.failure;
  EXPECT_LE(w, 12u);
}

TEST(AmplitudeController, FailsWhenNeverSteady) {
  ControlSettings s = settings(1.0);
  s.max_windows = 20;
  AmplitudeController c(s, 1.0);
  ControlDecision d;
  for (int w = 0; w < 20; ++w) d = c.observe(1.0 + 0.1 * w);  // a response that keeps ringing up
  ASSERT_EQ(d.action, ControlAction::kFail);
  EXPECT_NE(
      d.failure.find(
          "response not steady: 20 windows (control.amplitude_control.max_windows) without the RMS "
          "trend of the last 3 windows and their scatter about it within 0.0001 per window"),
      std::string::npos)
      << d.failure;
}

// A lightly damped linear mode driven off resonance: each window's first harmonic closes 15% of
// the gap to its steady value and turns by a 30th of a turn (the RMS rises with a beat for 30
// windows). The prediction sees the steady response within a few windows; the proportional
// step on it lands on the target without waiting for the transient (which takes 28 windows to
// fall below 1%).
TEST(AmplitudeController, MovesBeforeTheTransientIsOver) {
  const std::complex<double> z = std::polar(0.85, 2 * M_PI / 30),
                             gain(3.0, -1.0);                         // per unit force
  ControlSettings s = settings(2 * std::abs(gain) / std::sqrt(2.0));  // twice the start's RMS
  s.tolerance = 0.01;
  s.steady_tolerance = 0.01;
  s.steady_windows = 3;
  AmplitudeController c(s, 1.0);
  std::complex<double> x = 0;
  unsigned first_update = 0;
  ControlDecision d;
  for (unsigned w = 1; w <= 100; ++w) {
    x = gain * c.amplitude() + (x - gain * c.amplitude()) * z;
    d = c.observe(std::abs(x) / std::sqrt(2.0), x);
    if (d.action == ControlAction::kUpdate && !first_update) first_update = w;
    if (d.action == ControlAction::kAccept || d.action == ControlAction::kFail) break;
  }
  ASSERT_EQ(d.action, ControlAction::kAccept) << d.failure;
  EXPECT_LE(first_update, 8u);
  EXPECT_EQ(c.updates(), 1u);
  EXPECT_NEAR(c.amplitude(), 2.0, 2e-3);
}

TEST(AmplitudeController, FailsWhenTheTargetNeedsMoreThanMaxAmplitude) {
  ControlSettings s = settings(10.0);
  s.max_amplitude = 2.0;
  AmplitudeController c(s, 1.0);
  const ControlDecision d = drive(c, [](double a) { return std::min(a, 1.5); }, 0.0);  // saturates
  ASSERT_EQ(d.action, ControlAction::kFail);
  EXPECT_NE(d.failure.find("amplitude out of range: the target needs more than max_amplitude 2"), std::string::npos)
      << d.failure;
}

TEST(AmplitudeController, FailsAtTheUpdateLimit) {
  ControlSettings s = settings(1.0);
  s.max_updates = 2;
  AmplitudeController c(s, 1.0);
  // A plant whose RMS wiggles with the amplitude: neither step lands within 1e-3.
  const ControlDecision d = drive(c, [](double a) { return std::sqrt(a) * (1 + 0.3 * std::sin(40 * a)); }, 0.0);
  ASSERT_EQ(d.action, ControlAction::kFail);
  EXPECT_NE(d.failure.find("limit reached: 2 amplitude updates (control.amplitude_control.max_updates)"), std::string::npos)
      << d.failure;
}

// A particle damper's window RMS as the controller sees it (the MBDyn cantilever's 1.5 g
// level, docs/mbdyn.md): the steady response is gain x the amplitude that set the damper's
// regime, and that regime follows the excitation through a play of width `play` (hysteresis:
// inside it the regime, and so the response, stays as it was reached). The structure's complex
// amplitude X relaxes towards it by `ring` each window, turning by 2 pi / beat (a drive detuned
// from the mode: the RMS |X| approaches with a beat, flat for a few windows at each turn), and
// each window scatters by up to +-noise (uniform, from a fixed seed: the same on every platform).
struct PlantSpec {
  double play = 0, ring = 0.5, beat = 0, noise = 0;  // beat 0: no beat
};

class DamperPlant {
 public:
  DamperPlant(const PlantSpec& p, uint32_t seed)
      : p_(p), z_(std::polar(p.ring, p.beat > 0 ? 2 * M_PI / p.beat : 0.0)), rng_(seed) {}
  // The window's first harmonic as measured (its RMS is its modulus here).
  std::complex<double> window(double amplitude) {
    regime_ = std::clamp(regime_, amplitude - 0.5 * p_.play, amplitude + 0.5 * p_.play);
    x_ = settled() + (x_ - settled()) * z_;
    const double u = static_cast<double>(rng_()) / 4294967296.0;  // [0, 1)
    return x_ * (1 + p_.noise * (2 * u - 1));
  }
  double settled() const { return kGain * regime_; }  // where the RMS goes from here

 private:
  static constexpr double kGain = 59.6;  // m/s^2 per N: the cantilever's 16.75 at 0.2811 N
  PlantSpec p_;
  std::complex<double> z_, x_ = 0;
  std::mt19937 rng_;
  double regime_ = 0;
};

// The cantilever's control settings (scenarios/mbdyn/cantilever-damper.pbtxt) at 1.5 g.
ControlSettings cantilever_settings() {
  ControlSettings s;
  s.target = 1.5 * 9.80665;
  s.tolerance = 0.03;
  s.steady_tolerance = 0.01;
  s.steady_windows = 3;
  s.max_windows = 100;
  return s;
}

struct PlantRun {
  ControlDecision last;
  unsigned windows = 0;
  double settled = 0;
};

PlantRun control_plant(DamperPlant plant, double start_amplitude) {
  AmplitudeController c(cantilever_settings(), start_amplitude);
  PlantRun run;
  for (int w = 0; w < 1000; ++w) {
    const std::complex<double> x = plant.window(c.amplitude());
    run.last = c.observe(std::abs(x), x);
    if (run.last.action == ControlAction::kAccept || run.last.action == ControlAction::kFail) break;
  }
  run.windows = c.windows();
  run.settled = plant.settled();
  return run;
}

// Every seed must be accepted within the scenario's max_windows (100) at a point whose settled
// RMS is within
// the tolerance plus one window's scatter (noise / sqrt(3), the standard deviation of +-noise)
// of the target: the accepted 3-window mean carries about half of that. The controller that
// decided on single windows, without a bracket, failed 3 of these 20 seeds in each (at 100
// windows).
void expect_converges(const PlantSpec& spec) {
  const double target = cantilever_settings().target;
  for (uint32_t seed = 1; seed <= 20; ++seed) {
    const PlantRun r = control_plant(DamperPlant(spec, seed), 0.15);
    std::printf("seed %u: %s after %u windows, settled at %.4f x the target\n", seed, control_action_name(r.last.action),
                r.windows, r.settled / target);
    EXPECT_EQ(r.last.action, ControlAction::kAccept) << "seed " << seed << ": " << r.last.failure;
    EXPECT_NEAR(r.settled / target, 1.0, 0.03 + spec.noise / std::sqrt(3.0)) << "seed " << seed;
  }
}

// The cantilever's ring: 15% of the gap closed per window with a 30-window beat, +-2% scatter.
// Deciding on single windows, the controller updated at the flat turns of the beat (three
// changes below 1% in a row while 5% from the end), so the secant ran through points that were
// not steady and sent the amplitude back and forth (0.238-0.286 N on the cantilever itself).
TEST(AmplitudeController, ConvergesOnARingingBeatingResponse) { expect_converges({0.0, 0.85, 30, 0.02}); }

// The damper's history: a play of 0.02 N (8% of the amplitude at the target), 30% of the gap
// closed per window, the same beat and scatter. The secant through two points reached from
// different sides aims off, and an end of the bracket measured on the way up can be stale on
// the way down.
TEST(AmplitudeController, ConvergesOnAHystereticResponse) { expect_converges({0.02, 0.7, 30, 0.02}); }

// ---- settling -----------------------------------------------------------------------------

// A real mode's first harmonic after a change: level + c z^k + e conj(z)^k. The fit must give
// the level exactly (to rounding) from the windows of a stage, before the transient has decayed.
TEST(SettlingFit, FindsTheLevelOfASpiralWithBothTurns) {
  const std::complex<double> level(2.0, -0.7), c(-1.5, 0.4), e(0.1, -0.05),
      z = std::polar(0.85, 2 * M_PI / 30);
  SettlingFit fit;
  for (int k = 0; k < 8; ++k) fit.add(level + c * std::pow(z, k) + e * std::pow(std::conj(z), k));
  const Settling s = fit.estimate(16);
  ASSERT_TRUE(s.known);
  // z from the differences is a one-turn fit of a two-turn signal: close, and the level's
  // least squares (both turns) carries what is left.
  EXPECT_NEAR(std::abs(s.ratio - z), 0, 0.03);
  EXPECT_NEAR(std::abs(s.level - level) / std::abs(level), 0, 0.01);
}

TEST(SettlingFit, ALaterStageUsesTheFirstStagesRatio) {
  const std::complex<double> z = std::polar(0.8, 0.3);
  SettlingFit fit;
  std::complex<double> x = 0;
  for (int k = 0; k < 6; ++k) fit.add(x = 1.0 + (x - 1.0) * z);
  fit.next_stage();  // the amplitude doubles: the transient starts from where the first ended
  for (int k = 0; k < 3; ++k) {
    x = 2.0 + (x - 2.0) * z;
    fit.add(x);
  }
  const Settling s = fit.estimate(16);
  ASSERT_TRUE(s.known);  // three windows of its own suffice
  EXPECT_NEAR(std::abs(s.ratio - z), 0, 1e-12);
  EXPECT_NEAR(std::abs(s.level - 2.0), 0, 1e-9);
}

TEST(SettlingFit, ATransientTooSlowToTellIsUnknown) {
  SettlingFit fit;
  for (int k = 0; k < 10; ++k) fit.add(1.0 - std::pow(0.97, k));  // 3% of the gap a window
  EXPECT_FALSE(fit.estimate(16).known);
  SettlingFit few;
  for (int k = 0; k < 3; ++k) few.add(1.0 - std::pow(0.5, k));
  EXPECT_FALSE(few.estimate(16).known) << "two differences give one product, not two";
}

// ---- case driver -------------------------------------------------------------------------

WindowRecord window_at(uint32_t index, const WindowRequest& r, double rms) {
  WindowRecord w;
  w.set_index(index);
  w.set_frequency(r.frequency);
  w.set_excitation_amplitude(r.amplitude);
  w.set_excitation_unit("N");
  w.set_response_rms(rms);
  w.set_response_amplitude(rms * std::sqrt(2.0));
  w.set_periods(2);
  w.set_peak_strain_energy(0.5);
  w.set_structural_damping(0.4 * M_PI);  // 0.2 pi J per cycle: zeta = 0.2 pi / (4 pi 0.5 J) = 0.1
  return w;
}

// The orchestrator's check of each finished window: it ran at the excitation commanded, exactly.
TEST(CaseDriver, AWindowAtAnotherExcitationThanCommandedIsNamed) {
  const WindowRequest commanded{3, 20, 1030};
  EXPECT_EQ(excitation_mismatch(window_at(4, commanded, 1), commanded), "");
  WindowRecord forged = window_at(4, WindowRequest{6, 20, 1030}, 1);
  EXPECT_EQ(excitation_mismatch(forged, commanded),
            "window 4 ran at an excitation of 6 N at 20 Hz, but it was commanded 3 N at 20 Hz: the structure ran a "
            "command this run did not send");
  forged = window_at(4, WindowRequest{3, 20.000000000000004, 1030}, 1);  // one ulp off
  EXPECT_EQ(excitation_mismatch(forged, commanded),
            "window 4 ran at an excitation of 3 N at 20.000000000000004 Hz, but it was commanded 3 N at 20 Hz: the "
            "structure ran a command this run did not send");
}

TEST(CaseDriver, SweepsFrequenciesInOrderContinuingTheAmplitude) {
  CaseSettings s;
  s.controlled = true;
  s.control = settings(1.0);
  s.frequencies = {30, 20, 10};
  s.start_amplitude = 1;
  s.periods_per_window = 2;
  s.interval = 1e-3;
  CaseDriver d(s);
  uint32_t index = 0;
  std::vector<double> seen;
  while (!d.done() && index < 200) {
    const WindowRequest r = d.next();
    EXPECT_EQ(r.exchanges, static_cast<uint64_t>(std::round(2 / r.frequency / 1e-3)));
    if (seen.empty() || seen.back() != r.frequency) seen.push_back(r.frequency);
    d.record(window_at(index++, r, 0.5 * r.amplitude));  // linear plant, no transient
  }
  ASSERT_TRUE(d.failure().empty()) << d.failure();
  EXPECT_EQ(seen, (std::vector<double>{30, 20, 10}));
  ASSERT_EQ(d.points().size(), 3u);
  for (const OperatingPoint& p : d.points()) {
    EXPECT_TRUE(p.converged());
    EXPECT_NEAR(p.response_rms(), 1.0, 1e-3);
    EXPECT_NEAR(p.excitation_amplitude(), 2.0, 2e-3);
    EXPECT_NEAR(p.damping_ratio_energy(), 0.1, 1e-12);  // 0.4 pi J over 2 periods / (4 pi 0.5 J)
  }
  EXPECT_EQ(d.points()[1].updates(), 0u);  // the second frequency starts at the found amplitude
  EXPECT_EQ(d.history().size(), index);
}

TEST(CaseDriver, AControlFailureEndsTheCaseWithTheFrequency) {
  CaseSettings s;
  s.controlled = true;
  s.control = settings(1.0);
  s.control.max_windows = 5;
  s.frequencies = {10, 20};
  s.start_amplitude = 1;
  s.interval = 1e-3;
  CaseDriver d(s);
  for (uint32_t i = 0; !d.done(); ++i) d.record(window_at(i, d.next(), 1.0 + i));  // never steady
  EXPECT_EQ(d.failure().rfind("at 10 Hz: response not steady", 0), 0u) << d.failure();
  ASSERT_EQ(d.points().size(), 1u);
  EXPECT_FALSE(d.points()[0].converged());
}

// ---- cases ---------------------------------------------------------------------------------

TEST(CaseList, LevelsTimesStudyValuesLevelMajor) {
  Scenario s;
  s.mutable_scene()->add_interaction()->set_friction(0.3);
  auto* level = s.mutable_control()->mutable_amplitude_control()->mutable_level();
  level->add_values(0.5);
  level->add_values(1);
  auto* study = s.mutable_control()->mutable_study();
  study->set_parameter(ParameterStudy::FRICTION);
  study->add_values(0.1);
  study->add_values(0.5);
  const std::vector<CaseSpec> cases = case_specs(s);
  ASSERT_EQ(cases.size(), 4u);
  EXPECT_EQ(cases[0].label, "level 0.5 g, friction 0.1");
  EXPECT_EQ(cases[3].label, "level 1 g, friction 0.5");
  const Scenario c2 = case_scenario(s, 2);
  EXPECT_EQ(c2.scene().interaction(0).friction(), 0.1);
  ASSERT_EQ(c2.control().amplitude_control().level().values_size(), 1);
  EXPECT_EQ(c2.control().amplitude_control().level().values(0), 1);
  EXPECT_FALSE(c2.control().has_study());
  EXPECT_NEAR(target_rms(c2), kStandardGravity, 1e-15);
}

TEST(CaseList, TangentialModelStudy) {
  Scenario s;
  auto* study = s.mutable_control()->mutable_study();
  study->set_parameter(ParameterStudy::TANGENTIAL_MODEL);
  study->add_models(COULOMB);
  study->add_models(MINDLIN);
  const std::vector<CaseSpec> cases = case_specs(s);
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[1].label, "tangential MINDLIN");
  EXPECT_EQ(case_scenario(s, 1).scene().contact().tangential(), MINDLIN);
}

// Several cases each start an MBDyn: a prefix of the user's own gets the case's number, or each
// case would overwrite the one before (one case keeps the prefix as written).
TEST(CaseList, AnMbdynOutputPrefixOfTheUsersOwnIsEachCases) {
  Scenario s;
  s.mutable_structure()->mutable_mbdyn()->set_output_prefix("out/beam");
  EXPECT_EQ(case_scenario(s, 0).structure().mbdyn().output_prefix(), "out/beam");
  auto* study = s.mutable_control()->mutable_study();
  study->set_parameter(ParameterStudy::FRICTION);
  study->add_values(0.1);
  study->add_values(0.5);
  EXPECT_EQ(case_scenario(s, 0).structure().mbdyn().output_prefix(), "out/beam-case-000");
  EXPECT_EQ(case_scenario(s, 1).structure().mbdyn().output_prefix(), "out/beam-case-001");
  s.mutable_structure()->mutable_mbdyn()->clear_output_prefix();
  EXPECT_EQ(case_scenario(s, 1).structure().mbdyn().output_prefix(), "");  // the default: per case already
}

// ---- identification -------------------------------------------------------------------------

// Exact accelerance of m x'' + c x' + k x = F: H = -w^2 / (k - m w^2 + i c w).
OperatingPoint exact_point(double f, double m, double fn, double zeta) {
  const double w = 2 * M_PI * f, wn = 2 * M_PI * fn, k = m * wn * wn, c = 2 * zeta * std::sqrt(k * m);
  const std::complex<double> h = -w * w / std::complex<double>(k - m * w * w, c * w);
  OperatingPoint p;
  p.set_frequency(f);
  p.set_frf_magnitude(std::abs(h));
  p.set_frf_phase(std::arg(h));
  p.set_converged(true);
  return p;
}

TEST(Identification, SdofFitIsExactOnAnSdofFrf) {
  std::vector<OperatingPoint> points;
  for (double f = 17; f <= 23; f += 0.5) points.push_back(exact_point(f, 1.7, 20, 0.013));
  const Identification id = identify(points, "N", "m/s^2");
  EXPECT_NEAR(id.fit_natural_frequency(), 20, 1e-9);
  EXPECT_NEAR(id.fit_damping_ratio(), 0.013, 1e-11);
  EXPECT_NEAR(id.fit_mass(), 1.7, 1e-9);
  EXPECT_LT(id.fit_residual(), 1e-10);
}

TEST(Identification, HalfPowerOnADenseSweep) {
  std::vector<OperatingPoint> points;
  for (double f = 18; f <= 22; f += 0.02) points.push_back(exact_point(f, 1, 20, 0.02));
  const Identification id = identify(points, "N", "m/s^2");
  // Half-power of an accelerance is zeta (1 + O(zeta^2)) for light damping; the linear
  // interpolation between points 0.02 Hz apart adds < 0.1%.
  EXPECT_NEAR(id.half_power_damping_ratio() / 0.02, 1.0, 5e-3);
  EXPECT_NEAR(id.peak_frequency(), 20, 0.02);
  EXPECT_TRUE(id.half_power_note().empty());
}

TEST(Identification, SaysWhenTheSweepMissesTheHalfPowerPoints) {
  std::vector<OperatingPoint> points;
  for (int k = 0; k <= 6; ++k) points.push_back(exact_point(19.9 + 0.1 * k, 1, 20, 0.02));  // 19.9 .. 20.5
  const Identification id = identify(points, "N", "m/s^2");
  EXPECT_EQ(id.half_power_damping_ratio(), 0);
  EXPECT_EQ(id.half_power_note(), "the sweep does not reach peak/sqrt(2) on the low side of the peak; widen control.sweep");
}

}  // namespace
}  // namespace pdsim
