// PMB's amplitude control of one operating point: wait until the window RMS is steady, then
// accept the point (RMS within tolerance of the target) or move the excitation amplitude —
// first proportionally (RMS ~ amplitude, exact for a linear structure), then by the secant on
// RMS(amplitude) through the last two steady points — and continue from the current state.
#pragma once

#include <string>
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

class AmplitudeController {
 public:
  AmplitudeController(const ControlSettings& settings, double start_amplitude);

  double amplitude() const { return amplitude_; }
  unsigned updates() const { return updates_; }
  unsigned windows() const { return windows_; }
  // The RMS of the window just run at amplitude(): the decision for the next window.
  ControlDecision observe(double rms);

 private:
  bool steady() const;
  double next_amplitude(double rms) const;
  ControlDecision fail(const std::string& why) const;

  ControlSettings s_;
  double amplitude_;
  unsigned updates_ = 0, windows_ = 0;
  std::vector<double> rms_;        // windows at the current amplitude
  double last_amplitude_ = 0, last_rms_ = 0;  // the previous steady point
  bool have_last_ = false;
};

}  // namespace pdsim
