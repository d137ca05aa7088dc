// PMB's amplitude control of one operating point: wait until the window RMS is steady, then
// accept the point (RMS within tolerance of the target) or move the excitation amplitude and
// continue from the current state. A particle damper's response is noisy (~1% window to
// window) and depends on its history, so each decision rests on the mean of several steady
// windows, and once one steady point lies below the target and one above, the next amplitude
// never leaves that bracket: the secant inside it, bisection where the secant would leave it
// or stalls (tests/coupling/test_control.cc).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace pdsim {

struct ControlSettings {
  double target = 0;            // RMS to reach, output unit
  double tolerance = 0.01;      // relative
  double steady_tolerance = 0.01;
  unsigned steady_windows = 2;  // M
  unsigned max_updates = 12;
  unsigned max_windows = 200;   // per operating point
  double min_amplitude = 0;
  double max_amplitude = 0;     // 0: 1000 x the starting amplitude
};

enum class ControlAction { kWait, kUpdate, kAccept, kFail };
const char* control_action_name(ControlAction a);

struct ControlDecision {
  ControlAction action = ControlAction::kWait;
  double amplitude = 0;         // for the next window
  double relative_change = 0;   // of this window's RMS against the previous one at this amplitude
  std::string failure;          // kFail: which limit and why
};

// A steady operating point: the excitation amplitude and the mean RMS of its steady windows.
struct SteadyPoint {
  double amplitude = 0;
  double rms = 0;
  unsigned update = 0;  // the number of updates before it was measured (its age)
};

class AmplitudeController {
 public:
  AmplitudeController(const ControlSettings& settings, double start_amplitude);

  double amplitude() const { return amplitude_; }
  unsigned updates() const { return updates_; }
  unsigned windows() const { return windows_; }
  // The RMS of the window just run at amplitude(): the decision for the next window.
  ControlDecision observe(double rms);

 private:
  size_t span() const;  // M, at least 1
  bool steady() const;
  double steady_rms() const;
  std::pair<double, double> bracket() const;  // requires both ends
  void keep_in_bracket(const SteadyPoint& p);
  double next_amplitude(const SteadyPoint& p) const;
  double outside_step(const SteadyPoint& p) const;
  ControlDecision fail(const std::string& why) const;
  ControlDecision out_of_range(double next, double rms) const;

  ControlSettings s_;
  double amplitude_;
  unsigned updates_ = 0, windows_ = 0;
  std::vector<double> rms_;                // windows at the current amplitude
  std::optional<SteadyPoint> last_;        // the previous steady point (for the secant)
  std::optional<SteadyPoint> below_, above_;  // the bracket: the latest steady points each side
  std::vector<double> widths_;             // the bracket's width after each update inside it
};

}  // namespace pdsim
