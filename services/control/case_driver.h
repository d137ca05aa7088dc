// One case of a run, window by window: the frequencies of the sweep in order, at each the
// amplitude controller (or a fixed number of windows without control), the accepted operating
// points and the controller's history. A pull-model state machine — next() says what window to
// run, record() takes its result — so the in-process run, the DDS orchestrator and a resumed run
// (which replays the recorded windows) drive it the same way and reach the same state.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/amplitude_controller.h"
#include "scenario.pb.h"

namespace pdsim {

struct CaseSettings {
  bool controlled = false;
  ControlSettings control;
  unsigned record_windows = 1;      // windows averaged into an operating point
  std::vector<double> frequencies;  // Hz, in sweep order (one: no sweep)
  double start_amplitude = 0;       // excitation unit
  unsigned periods_per_window = 1;
  double window_duration = 0;       // s, when the frequency is 0
  double interval = 0;              // s, one exchange
  unsigned windows_per_point = 1;   // without control
};

struct WindowRequest {
  double amplitude = 0;
  double frequency = 0;
  uint64_t exchanges = 0;
};

// Whole exchanges closest to `periods` excitation periods (or `duration` s when f = 0).
uint64_t window_exchanges(double frequency, unsigned periods, double duration, double interval);

// "" when `window` ran at the requested excitation (amplitude and frequency, exactly: the
// structure reports the values it was sent), else a message saying what ran and what was asked.
std::string excitation_mismatch(const WindowRecord& window, const WindowRequest& requested);

// The mean of `windows` as one operating point (target 0: uncontrolled).
OperatingPoint operating_point(const std::vector<WindowRecord>& windows, double target);

class CaseDriver {
 public:
  explicit CaseDriver(CaseSettings settings);

  bool done() const { return point_ >= s_.frequencies.size() || !failure_.empty(); }
  const std::string& failure() const { return failure_; }
  WindowRequest next() const;  // the window to run now; requires !done()
  void record(const WindowRecord& window);

  const std::vector<OperatingPoint>& points() const { return points_; }
  const std::vector<ControlStep>& history() const { return history_; }
  uint32_t windows() const { return windows_; }

 private:
  void start_point(double amplitude);
  void close_point(bool converged, const std::string& failure);

  CaseSettings s_;
  size_t point_ = 0;
  double amplitude_ = 0;
  std::unique_ptr<AmplitudeController> controller_;
  std::vector<WindowRecord> at_amplitude_;  // windows of this point at the current amplitude
  uint32_t windows_ = 0, first_window_ = 0, fixed_done_ = 0;
  std::vector<OperatingPoint> points_;
  std::vector<ControlStep> history_;
  std::string failure_;
};

}  // namespace pdsim
