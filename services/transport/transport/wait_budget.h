// A wait's timeout measured in the time this process ran, so that it measures the peer's
// silence and not the waiter's own: waits go in short slices, and a slice (or the work between
// two) that took far longer than asked means this process was not running (SIGSTOP of its
// process group, a suspended machine, a host far beyond its cores). Beyond kStallAllowance that
// gap is not counted. Every timed wait of the transport and of the co-simulation uses one.
#pragma once

#include <algorithm>
#include <chrono>

namespace pdsim::transport {

class WaitBudget {
 public:
  using Clock = std::chrono::steady_clock;
  using Duration = std::chrono::nanoseconds;
  // Slices short enough to notice a stop or a lost peer at once.
  static constexpr std::chrono::milliseconds kSlice{100};
  // More than a loaded host delays a 100 ms slice, far less than a stop worth noticing.
  static constexpr std::chrono::seconds kStallAllowance{1};

  explicit WaitBudget(Duration limit) : limit_(limit), last_(Clock::now()) {}

  // The next slice to wait: kSlice, or what is left when less.
  Duration slice() const { return std::min<Duration>(left(), kSlice); }
  // Counts the time since the last count (or the start), `asked` being what it should have
  // taken (the slice waited; 0 for work between waits), at most asked + kStallAllowance.
  void count(Duration asked) {
    const Clock::time_point now = Clock::now();
    const Duration took = now - last_;
    const Duration counted = std::min<Duration>(took, asked + kStallAllowance);
    counted_ += counted;
    stalled_ += took - counted;
    last_ = now;
  }
  bool spent() const { return counted_ >= limit_; }
  Duration left() const { return std::max<Duration>(Duration::zero(), limit_ - counted_); }
  Duration counted() const { return counted_; }  // the time waited, stalls left out
  Duration stalled() const { return stalled_; }  // the time this process was not running

 private:
  Duration limit_;
  Clock::time_point last_;
  Duration counted_{0};
  Duration stalled_{0};
};

}  // namespace pdsim::transport
