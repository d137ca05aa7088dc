#include "control/amplitude_controller.h"

#include <algorithm>
#include <cmath>

#include "dem/core/format.h"

namespace pdsim {
namespace {

constexpr double kSecantStretch = 2;  // the secant's largest log-step, in proportional ones
constexpr double kResolved = 2;       // steady tolerances between two points for a secant
// Inside a bracket the next amplitude stays this fraction of its width clear of either end.
constexpr double kInnerMargin = 0.1;
constexpr double kNarrowest = 0.5;         // of tolerance: a narrower bracket holds a stale end
constexpr size_t kFewestFlat = 3;          // windows in the measured trend
constexpr size_t kFitWindows = 16;         // latest windows the settling level is fitted to
constexpr size_t kSettledPredictions = 3;  // successive predictions that must agree
constexpr size_t kDecayProducts = 6;       // for the decay behind the ring-down
constexpr size_t kUnforeseen = 12;         // windows after which a flat trend alone is steady
constexpr size_t kPatience = 36;           // ... even against a settled prediction
constexpr double kTrustedScatter = 0.5;    // of steady_tolerance: the prediction's noise limit
constexpr double kAimShare =
    0.2;  // far from the target, predictions agree within this share of the miss

double mean(std::vector<double>::const_iterator from, std::vector<double>::const_iterator to) {
  double sum = 0;
  for (auto it = from; it != to; ++it) sum += *it;
  return sum / static_cast<double>(to - from);
}

// The straight line through the last n window RMS values.
Trend trend_of(const std::vector<double>& y, size_t n) {
  const auto from = y.end() - static_cast<long>(n);
  const double x0 = 0.5 * static_cast<double>(n - 1), y0 = mean(from, y.end());
  double sxy = 0, sxx = 0;
  for (size_t k = 0; k < n; ++k) {
    const double x = static_cast<double>(k) - x0;
    sxy += x * (from[static_cast<long>(k)] - y0);
    sxx += x * x;
  }
  const double slope = sxy / sxx;
  double scatter = 0;
  for (size_t k = 0; k < n; ++k) {
    const double off = from[static_cast<long>(k)] - y0 - slope * (static_cast<double>(k) - x0);
    scatter += off * off;
  }
  return {std::abs(slope / y0), std::sqrt(scatter / static_cast<double>(n)) / std::abs(y0)};
}

}  // namespace

const char* control_action_name(ControlAction a) {
  switch (a) {
    case ControlAction::kWait:
      return "WAIT";
    case ControlAction::kUpdate:
      return "UPDATE";
    case ControlAction::kAccept:
      return "ACCEPT";
    case ControlAction::kFail:
      return "FAIL";
  }
  return "?";
}

AmplitudeController::AmplitudeController(const ControlSettings& settings, double start_amplitude)
    : s_(settings), amplitude_(start_amplitude) {
  if (!(s_.max_amplitude > 0)) s_.max_amplitude = 1000 * start_amplitude;
}

size_t AmplitudeController::span() const { return std::max(1u, s_.steady_windows); }

double AmplitudeController::level() const {
  return mean(rms_.end() - static_cast<long>(span()), rms_.end());
}

size_t AmplitudeController::trend_windows() const {
  return std::max<size_t>(span() + 1, kFewestFlat);
}

// The trend of the last M + 1 (at least 3) windows changes the RMS by less than steady_tolerance
// per window, and the windows scatter about it by less than that. A trend, not single changes:
// a granular response scatters by about 1% from one window to the next, and a fitted trend
// carries a fraction of that. The scatter catches a beat, whose swing a straight line through
// a few windows averages away.
bool AmplitudeController::flat(const Trend& t) const {
  return t.slope <= s_.steady_tolerance && t.scatter <= s_.steady_tolerance;
}

// The RMS the windows are heading for: the settling first harmonic scaled by the windows' RMS
// over their first harmonic (the response's shape: harmonics, noise).
double AmplitudeController::predicted_rms() const {
  const Settling fit = settling_.estimate(std::max<size_t>(2 * span(), kFitWindows));
  if (!fit.known) return 0;
  double rms = 0, first = 0;
  for (size_t k = harmonics_.size() - span(); k < harmonics_.size(); ++k) {
    rms += rms_[k];
    first += std::abs(harmonics_[k]);
  }
  return first > 0 ? std::abs(fit.level) * rms / first : 0;
}

// The windows the last change's transient takes to fall below steady_tolerance at the decay per
// window that the windows so far show (kPatience where it cannot be told). The transient starts
// as large as the change: the whole response at a new operating point; after an update, the
// relative step of the amplitude (a linear structure's response moves by as much) plus what
// was left of the transient before.
size_t AmplitudeController::ring_down() const {
  const double decay = slowest_decay_;
  if (!(decay > 0 && decay < 1)) return kPatience;
  if (!(change_ > s_.steady_tolerance)) return kFewestFlat;
  const double windows = std::ceil(std::log(s_.steady_tolerance / change_) / std::log(decay));
  return std::clamp<size_t>(static_cast<size_t>(windows), kFewestFlat, kPatience);
}

// The last kSettledPredictions predictions agree within `spread` (relative) of each other.
bool AmplitudeController::prediction_settled(double spread) const {
  if (predicted_.size() < kSettledPredictions) return false;
  const auto from = predicted_.end() - static_cast<long>(kSettledPredictions);
  const auto [lo, hi] = std::minmax_element(from, predicted_.end());
  return *lo > 0 && *hi - *lo <= spread * *hi;
}

// The bracket's amplitudes in order (a falling RMS(amplitude) puts the point below the target
// at the larger one).
std::pair<double, double> AmplitudeController::bracket() const {
  return std::minmax(below_->amplitude, above_->amplitude);
}

// The point becomes the bracket's end on its side of the target. Both ends are off target by
// more than the tolerance, so their RMS differ by more than 2 x tolerance: across a bracket
// narrower than half the tolerance (relative) the RMS would grow faster than amplitude^4. A
// damper's hysteresis (a play the amplitude must cross before the regime moves) can make a
// narrow bracket look steeper than amplitude^2, and bisecting it is then right; faster than
// amplitude^4 the bracket holds a stale end (the response at an amplitude depends on how it
// was reached) or a jump, and the older end is dropped and the search goes on from the newer.
void AmplitudeController::keep_in_bracket(const SteadyPoint& p) {
  (p.rms < s_.target ? below_ : above_) = p;
  if (!below_ || !above_) return;
  const auto [lo, hi] = bracket();
  if (hi - lo < kNarrowest * s_.tolerance * hi) {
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
  // secant; the proportional step still moves towards the target. Nor do two points whose RMS
  // differ by less than kResolved steady tolerances: each is known to about one (a steady
  // mean, a prediction), so their slope is mostly that error.
  const bool resolved = std::abs(std::log(p.rms / last_->rms)) >= kResolved * s_.steady_tolerance;
  if (!(std::isfinite(secant) && secant > 0 && slope > 0 && resolved)) return proportional;
  // A nearly flat one (a saturated damper, two points off by their errors) puts the secant
  // decades away. An RMS growing like amplitude^p needs a log-step 1/p times the proportional
  // one, so holding the secant to kSecantStretch times it costs nothing down to p = 1/2 (a
  // flatter response takes more updates; a damper's response near its target is steeper).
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
  return fail(std::string("amplitude out of range: the target needs ") +
              (high ? "more than max" : "less than min") + "_amplitude " +
              six_digits(high ? s_.max_amplitude : s_.min_amplitude) + " (RMS " + six_digits(rms) +
              " there against the target " + six_digits(s_.target) +
              "); widen control.amplitude_control." + (high ? "max" : "min") + "_amplitude");
}

ControlDecision AmplitudeController::observe(double rms, std::complex<double> harmonic) {
  ++windows_;
  ControlDecision d;
  d.amplitude = amplitude_;
  if (!rms_.empty()) d.relative_change = rms > 0 ? std::abs(rms - rms_.back()) / rms : 0;
  rms_.push_back(rms);
  harmonics_.push_back(std::abs(harmonic) > 0 ? harmonic : std::complex<double>(rms));
  settling_.add(harmonics_.back());
  if (!std::isfinite(rms) || !std::isfinite(std::abs(harmonic)))
    return fail("the response RMS is " + six_digits(rms) + " at amplitude " +
                six_digits(amplitude_));
  // The slowest decay seen since z rests on kDecayProducts products: later windows add their
  // scatter to z's sums, which pulls it towards 0 (and the first few are scatter themselves).
  if (settling_.products() >= kDecayProducts)
    slowest_decay_ = std::max(slowest_decay_, std::abs(settling_.ratio()));
  predicted_.push_back(predicted_rms());
  d.settling_rms = predicted_.back();
  return decide(d);
}

// Measured steady: a flat trend that the prediction agrees with (a flat turn of a beat is not
// steady). The prediction extrapolates the windows' scatter by about 1 / (1 - |z|), so where
// they scatter by more than kTrustedScatter of the steady tolerance it is not trusted, and a
// flat trend counts once the last change's transient has rung down (ring_down). Without a
// settled prediction, a flat trend after kUnforeseen windows; and after kPatience windows a
// flat trend whatever the prediction says (a response that is not one mode's: a damper's slow
// change of regime).
bool AmplitudeController::steady_now(const Trend& t, bool foreseen) const {
  if (!flat(t)) return false;
  const size_t n = rms_.size();
  if (t.scatter > kTrustedScatter * s_.steady_tolerance) return n >= ring_down();
  // Unforeseen and trusted: a slow creep (a damper's regime settling) that no prediction
  // follows, so the trend must change the RMS by less than the tolerance over all its windows.
  if (!foreseen)
    return n >= kUnforeseen &&
           t.slope * static_cast<double>(trend_windows() - 1) <= s_.steady_tolerance;
  return std::abs(predicted_.back() - level()) <= s_.steady_tolerance * level() || n >= kPatience;
}

// Accept on measured windows; move the amplitude on measured windows that are where the
// response is going, or earlier on a settled prediction that misses the target.
ControlDecision AmplitudeController::decide(ControlDecision d) {
  const double target = s_.target, settling = predicted_.back(), at = level();
  const bool foreseen = prediction_settled(s_.steady_tolerance);
  const bool steady =
      rms_.size() >= trend_windows() && steady_now(trend_of(rms_, trend_windows()), foreseen);
  const auto within = [&](double rms) { return std::abs(rms - target) <= s_.tolerance * target; };
  if (steady && within(at)) {
    d.action = ControlAction::kAccept;
    return d;
  }
  if (steady && !within(at)) return update({amplitude_, at, updates_}, d);
  // Early, on the prediction: only while the measured windows miss the target on the same side
  // (a response within tolerance, or heading through the target, is left to show where it
  // settles: a damper's slow change of regime is not the one mode the prediction assumes). Far
  // from the target the aim needs less: predictions that agree within kAimShare of the miss.
  const double miss = std::abs(settling - target) / target;
  const bool same_side = (settling > target) == (at > target);
  if (!within(settling) && !within(at) && same_side &&
      prediction_settled(std::max(s_.steady_tolerance, kAimShare * miss)))
    return update({amplitude_, settling, updates_}, d);
  if (windows_ >= s_.max_windows)
    return fail("response not steady: " + std::to_string(windows_) +
                " windows (control.amplitude_control."
                "max_windows) without the RMS trend of the last " +
                std::to_string(trend_windows()) + " windows and their scatter about it within " +
                six_digits(s_.steady_tolerance) + " per window (last window-to-window change " +
                six_digits(d.relative_change) + "); raise max_windows or steady_tolerance");
  return d;
}

ControlDecision AmplitudeController::update(const SteadyPoint& p, ControlDecision d) {
  const double error = std::abs(p.rms - s_.target) / s_.target;
  if (updates_ >= s_.max_updates)
    return fail("limit reached: " + std::to_string(updates_) +
                " amplitude updates (control.amplitude_control."
                "max_updates) and the RMS is " +
                six_digits(p.rms) + " against the target " + six_digits(s_.target) + " (error " +
                six_digits(error) + " > tolerance " + six_digits(s_.tolerance) + ")");
  keep_in_bracket(p);
  double next = next_amplitude(p);
  const bool high = next > s_.max_amplitude, low = next < s_.min_amplitude;
  if ((high && amplitude_ >= s_.max_amplitude) || (low && amplitude_ <= s_.min_amplitude))
    return out_of_range(next, p.rms);
  if (high) next = s_.max_amplitude;
  if (low) next = s_.min_amplitude;
  last_ = p;
  // The next transient: the step, and what the last one had left (an update on a prediction).
  change_ = std::abs(next / amplitude_ - 1) + std::abs(level() / p.rms - 1);
  amplitude_ = next;
  ++updates_;
  rms_.clear();
  harmonics_.clear();
  settling_.next_stage();
  predicted_.clear();
  d.action = ControlAction::kUpdate;
  d.amplitude = next;
  return d;
}

}  // namespace pdsim
