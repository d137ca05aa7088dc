#include "control/amplitude_controller.h"

#include <algorithm>
#include <cmath>

#include "dem/core/format.h"

namespace pdsim {
namespace {

constexpr double kSecantStretch = 4;  // the secant's largest log-step, in proportional ones
// Inside a bracket the next amplitude stays this fraction of its width clear of either end.
constexpr double kInnerMargin = 0.1;

double mean(std::vector<double>::const_iterator from, std::vector<double>::const_iterator to) {
  double sum = 0;
  for (auto it = from; it != to; ++it) sum += *it;
  return sum / static_cast<double>(to - from);
}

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

// The mean RMS of the last M windows at this amplitude agrees with the mean of the M before
// within the tolerance. Means, not single windows: a granular response scatters by about a
// tolerance from one window to the next, so window-to-window changes stay above it by chance
// for tens of windows, and an update on one window's RMS aims with that scatter. The two spans
// also catch a slow ring-up or ring-down that passes M small changes in a row.
bool AmplitudeController::steady() const {
  const size_t m = span();
  if (rms_.size() < 2 * m) return false;
  const auto end = rms_.end();
  const double before = mean(end - static_cast<long>(2 * m), end - static_cast<long>(m));
  const double recent = steady_rms();
  return std::abs(recent - before) <= s_.steady_tolerance * std::abs(recent);
}

size_t AmplitudeController::span() const { return std::max(1u, s_.steady_windows); }

// The steady level: the mean of the last M windows.
double AmplitudeController::steady_rms() const {
  return mean(rms_.end() - static_cast<long>(span()), rms_.end());
}

// The bracket's amplitudes in order (a falling RMS(amplitude) puts the point below the target
// at the larger one).
std::pair<double, double> AmplitudeController::bracket() const {
  return std::minmax(below_->amplitude, above_->amplitude);
}

// The point becomes the bracket's end on its side of the target. Both ends are off target by
// more than the tolerance, so their RMS differ by more than 2 x tolerance: across a bracket
// narrower than the tolerance (relative) the RMS would grow faster than amplitude^2, which a
// damper's response does not. Such a bracket holds a stale end (the response at an amplitude
// depends on how it was reached) or a jump; the older end is dropped and the search goes on
// from the newer one.
void AmplitudeController::keep_in_bracket(const SteadyPoint& p) {
  (p.rms < s_.target ? below_ : above_) = p;
  if (!below_ || !above_) return;
  const auto [lo, hi] = bracket();
  if (hi - lo < s_.tolerance * hi) {
    (below_->update < above_->update ? below_ : above_).reset();
    widths_.clear();
    return;
  }
  widths_.push_back(hi - lo);
}

// One side known: the first step proportional (RMS ~ amplitude, exact for a linear structure),
// then the secant through the last two steady points.
double AmplitudeController::outside_step(const SteadyPoint& p) const {
  const double proportional = p.rms > 0 ? amplitude_ * s_.target / p.rms : 2 * amplitude_;
  if (!last_) return proportional;
  const double slope = (p.rms - last_->rms) / (amplitude_ - last_->amplitude);
  const double secant = amplitude_ + (s_.target - p.rms) / slope;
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

// Both sides known: the secant while it lands inside the bracket and the bracket keeps
// shrinking (halved at least every two updates), else the bracket's midpoint. A secant next to
// an end is moved kInnerMargin of the width inside: a damper's regime may not change at all for
// a step that small (its response depends on how the amplitude was reached).
double AmplitudeController::next_amplitude(const SteadyPoint& p) const {
  const double step = outside_step(p);
  if (!below_ || !above_) return step;
  const auto [lo, hi] = bracket();
  const size_t n = widths_.size();
  const bool stalled = n >= 3 && widths_[n - 1] > 0.5 * widths_[n - 3];
  if (stalled || !(step >= lo && step <= hi)) return 0.5 * (lo + hi);
  const double margin = kInnerMargin * (hi - lo);
  return std::clamp(step, lo + margin, hi - margin);
}

ControlDecision AmplitudeController::fail(const std::string& why) const {
  ControlDecision d;
  d.action = ControlAction::kFail;
  d.amplitude = amplitude_;
  d.failure = why;
  return d;
}

ControlDecision AmplitudeController::out_of_range(double next, double rms) const {
  const bool high = next > s_.max_amplitude;
  return fail(std::string("amplitude out of range: the target needs ") + (high ? "more than max" : "less than min") +
              "_amplitude " + six_digits(high ? s_.max_amplitude : s_.min_amplitude) + " (RMS " + six_digits(rms) +
              " there against the target " + six_digits(s_.target) + "); widen control.amplitude_control." +
              (high ? "max" : "min") + "_amplitude");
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
                  "max_windows) without the mean RMS of " + std::to_string(s_.steady_windows) + " windows agreeing with "
                  "the mean of the " + std::to_string(s_.steady_windows) + " before within " + six_digits(s_.steady_tolerance) +
                  " (last window-to-window change " + six_digits(d.relative_change) + "); raise max_windows or steady_tolerance");
    return d;
  }
  const SteadyPoint p{amplitude_, steady_rms(), updates_};
  const double error = std::abs(p.rms - s_.target) / s_.target;
  if (error <= s_.tolerance) {
    d.action = ControlAction::kAccept;
    return d;
  }
  if (updates_ >= s_.max_updates)
    return fail("limit reached: " + std::to_string(updates_) + " amplitude updates (control.amplitude_control."
                "max_updates) and the RMS is " + six_digits(p.rms) + " against the target " + six_digits(s_.target) +
                " (error " + six_digits(error) + " > tolerance " + six_digits(s_.tolerance) + ")");
  keep_in_bracket(p);
  double next = next_amplitude(p);
  const bool high = next > s_.max_amplitude, low = next < s_.min_amplitude;
  if ((high && amplitude_ >= s_.max_amplitude) || (low && amplitude_ <= s_.min_amplitude)) return out_of_range(next, p.rms);
  if (high) next = s_.max_amplitude;
  if (low) next = s_.min_amplitude;
  last_ = p;
  amplitude_ = next;
  ++updates_;
  rms_.clear();
  d.action = ControlAction::kUpdate;
  d.amplitude = next;
  return d;
}

}  // namespace pdsim
