// PMB's amplitude control of one operating point: find the excitation amplitude whose steady
// response RMS is within tolerance of the target, continuing from the current state at each
// change. Each window's RMS and first harmonic go in; the controller
//  * predicts where the response is heading at this amplitude (control/settling.h) and moves
//    the amplitude as soon as that prediction has settled and misses the target on the side
//    the measured windows miss it, instead of waiting out a lightly damped structure's
//    transient;
//  * accepts the point only on measured windows: their trend flat within steady_tolerance, their
//    mean RMS within tolerance of the target, and the prediction agreeing with them (a beat's
//    flat turn is not the steady state), or, where the windows scatter too much for the
//    prediction, once the transient of the last change has rung down;
//  * moves the amplitude first proportionally, then by the secant through the last two steady
//    (measured or predicted) points where their RMS differ by more than their errors (held to
//    twice the proportional log-step), and once one lies below the target and one above,
//    never out of that bracket (tests/coupling/test_control.cc).
#pragma once

#include <complex>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "control/settling.h"

namespace pdsim {

struct ControlSettings {
  double target = 0;        // RMS to reach, output unit
  double tolerance = 0.01;  // relative
  double steady_tolerance = 0.01;
  unsigned steady_windows = 2;  // M
  unsigned max_updates = 12;
  unsigned max_windows = 200;  // per operating point
  double min_amplitude = 0;
  double max_amplitude = 0;  // 0: 1000 x the starting amplitude
};

enum class ControlAction { kWait, kUpdate, kAccept, kFail };
const char* control_action_name(ControlAction a);

struct ControlDecision {
  ControlAction action = ControlAction::kWait;
  double amplitude = 0;        // for the next window
  double relative_change = 0;  // of this window's RMS against the previous one at this amplitude
  double settling_rms =
      0;                // the RMS the response is heading for at this amplitude (0: not known yet)
  std::string failure;  // kFail: which limit and why
};

// A steady operating point: the excitation amplitude and the RMS its response settles at
// (measured: the mean of steady windows; or predicted from the transient).
struct SteadyPoint {
  double amplitude = 0;
  double rms = 0;
  unsigned update = 0;  // the number of updates before it was measured (its age)
};

// The straight line through the latest window RMS values (least squares): its slope per window
// and the RMS scatter about it, both relative to their mean.
struct Trend {
  double slope = 0, scatter = 0;
};

class AmplitudeController {
 public:
  AmplitudeController(const ControlSettings& settings, double start_amplitude);

  double amplitude() const { return amplitude_; }
  unsigned updates() const { return updates_; }
  unsigned windows() const { return windows_; }
  // The window just run at amplitude(): its response RMS and first harmonic relative to the
  // excitation (0: none, e.g. no excitation frequency; the RMS stands for it). Returns the
  // decision for the next window.
  ControlDecision observe(double rms, std::complex<double> harmonic = 0);

 private:
  size_t span() const;   // M, at least 1
  double level() const;  // the mean RMS of the last M windows
  size_t trend_windows() const;
  bool flat(const Trend& t) const;
  bool steady_now(const Trend& t, bool foreseen) const;
  double predicted_rms() const;
  bool prediction_settled(double spread) const;
  size_t ring_down() const;
  ControlDecision decide(ControlDecision d);
  ControlDecision update(const SteadyPoint& p, ControlDecision d);
  std::pair<double, double> bracket() const;  // requires both ends
  void keep_in_bracket(const SteadyPoint& p);
  double next_amplitude(const SteadyPoint& p) const;
  double outside_step(const SteadyPoint& p) const;
  ControlDecision fail(const std::string& why) const;
  ControlDecision out_of_range(double next, double rms) const;

  ControlSettings s_;
  double amplitude_;
  unsigned updates_ = 0, windows_ = 0;
  std::vector<double> rms_;                      // windows at the current amplitude
  std::vector<std::complex<double>> harmonics_;  // their first harmonics
  SettlingFit settling_;                         // every window at this operating point
  std::vector<double> predicted_;    // the settling RMS after each of them (0: not known)
  double slowest_decay_ = 0;         // the largest |z| so far
  double change_ = 1;                // the last relative change of the amplitude (1: a new point)
  std::optional<SteadyPoint> last_;  // the previous steady point (for the secant)
  std::optional<SteadyPoint> below_, above_;  // the bracket: the latest steady points each side
  std::vector<double> widths_;                // the bracket's width after each update inside it
};

}  // namespace pdsim
