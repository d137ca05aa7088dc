#include "control/amplitude_controller.h"

#include <cmath>

#include "dem/core/format.h"

namespace pdsim {
namespace {

constexpr double kSecantStretch = 4;  // the secant's largest log-step, in proportional ones

}  // namespace

const char* control_action_name(ControlAction a) {
  switch (a) {
    case ControlAction::kWait: return "WAIT";
    case ControlAction::kUpdate: return "UPDATE";
    case ControlAction::kAccept: return "ACCEPT";
    case ControlAction::kFail: return "FAIL";
  }
  return "?";
}

AmplitudeController::AmplitudeController(const ControlSettings& settings, double start_amplitude)
    : s_(settings), amplitude_(start_amplitude) {
  if (!(s_.max_amplitude > 0)) s_.max_amplitude = 1000 * start_amplitude;
}

// The last M window-to-window changes at this amplitude are all below the tolerance.
bool AmplitudeController::steady() const {
  if (rms_.size() < s_.steady_windows + 1) return false;
  for (size_t k = rms_.size() - s_.steady_windows; k < rms_.size(); ++k)
    if (!(std::abs(rms_[k] - rms_[k - 1]) <= s_.steady_tolerance * std::abs(rms_[k]))) return false;
  return true;
}

double AmplitudeController::next_amplitude(double rms) const {
  const double proportional = rms > 0 ? amplitude_ * s_.target / rms : 2 * amplitude_;
  if (!have_last_) return proportional;
  const double slope = (rms - last_rms_) / (amplitude_ - last_amplitude_);
  const double secant = amplitude_ + (s_.target - rms) / slope;
  // A flat or inverted RMS(amplitude) (noise, a jump of the damper's regime) gives no usable
  // secant; the proportional step still moves towards the target.
  if (!(std::isfinite(secant) && secant > 0 && slope > 0)) return proportional;
  // A nearly flat one (a saturated damper, two noisy points) puts the secant decades away. An
  // RMS growing like amplitude^p needs a log-step 1/p times the proportional one, so holding
  // the secant to kSecantStretch times it costs nothing down to p = 1/kSecantStretch.
  const double toward = std::log(proportional / amplitude_);
  if (std::abs(std::log(secant / amplitude_)) <= kSecantStretch * std::abs(toward)) return secant;
  return amplitude_ * std::exp(kSecantStretch * toward);
}

ControlDecision AmplitudeController::fail(const std::string& why) const {
  ControlDecision d;
  d.action = ControlAction::kFail;
  d.amplitude = amplitude_;
  d.failure = why;
  return d;
}

ControlDecision AmplitudeController::observe(double rms) {
  ++windows_;
  ControlDecision d;
  d.amplitude = amplitude_;
  if (!rms_.empty()) d.relative_change = rms > 0 ? std::abs(rms - rms_.back()) / rms : 0;
  rms_.push_back(rms);
  if (!std::isfinite(rms)) return fail("the response RMS is " + six_digits(rms) + " at amplitude " + six_digits(amplitude_));
  if (!steady()) {
    if (windows_ >= s_.max_windows)
      return fail("response not steady: " + std::to_string(windows_) + " windows (control.amplitude_control."
                  "max_windows) without " + std::to_string(s_.steady_windows) + " consecutive window-to-window "
                  "changes below " + six_digits(s_.steady_tolerance) + " (last change " + six_digits(d.relative_change) +
                  "); raise max_windows or steady_tolerance");
    return d;
  }
  const double error = std::abs(rms - s_.target) / s_.target;
  if (error <= s_.tolerance) {
    d.action = ControlAction::kAccept;
    return d;
  }
  if (updates_ >= s_.max_updates)
    return fail("limit reached: " + std::to_string(updates_) + " amplitude updates (control.amplitude_control."
                "max_updates) and the RMS is " + six_digits(rms) + " against the target " + six_digits(s_.target) +
                " (error " + six_digits(error) + " > tolerance " + six_digits(s_.tolerance) + ")");
  double next = next_amplitude(rms);
  const bool high = next > s_.max_amplitude, low = next < s_.min_amplitude;
  if ((high && amplitude_ >= s_.max_amplitude) || (low && amplitude_ <= s_.min_amplitude))
    return fail(std::string("amplitude out of range: the target needs ") + (high ? "more than max" : "less than min") +
                "_amplitude " + six_digits(high ? s_.max_amplitude : s_.min_amplitude) + " (RMS " + six_digits(rms) +
                " there against the target " + six_digits(s_.target) + "); widen control.amplitude_control." +
                (high ? "max" : "min") + "_amplitude");
  if (high) next = s_.max_amplitude;
  if (low) next = s_.min_amplitude;
  last_amplitude_ = amplitude_;
  last_rms_ = rms;
  have_last_ = true;
  amplitude_ = next;
  ++updates_;
  rms_.clear();
  d.action = ControlAction::kUpdate;
  d.amplitude = next;
  return d;
}

}  // namespace pdsim
