#pragma once
// The executor's time source. MonotonicClock is the real one: CLOCK_MONOTONIC, sleeping to
// ABSOLUTE deadlines with clock_nanosleep(TIMER_ABSTIME), so that a late cycle does not shift every
// later deadline. SimulatedClock never sleeps: it jumps to each deadline, for simulations run
// faster than real time (tests, batch runs on the in-process MuJoCo backend).

#include <atomic>
#include <cstdint>

namespace marmot::executor {

class LoopClock {
 public:
  virtual ~LoopClock() = default;
  /// Nanoseconds since an arbitrary fixed origin.
  virtual std::int64_t nowNs() = 0;
  /// Returns once nowNs() >= deadline_ns (immediately if already past).
  virtual void sleepUntilNs(std::int64_t deadline_ns) = 0;
  /// As sleepUntilNs, but returns false, possibly before the deadline, once `stop` is true (a flag
  /// set by a signal handler or another thread); true when the deadline was reached with `stop`
  /// still false. This default checks `stop` before and after sleepUntilNs.
  virtual bool sleepUntilNsOrStop(std::int64_t deadline_ns, const std::atomic<bool>& stop);
  virtual bool realTime() const = 0;
};

class MonotonicClock final : public LoopClock {
 public:
  /// How often sleepUntilNsOrStop looks at its flag when no signal interrupts the sleep (a flag
  /// set by another thread, or a signal delivered to another thread).
  static constexpr std::int64_t kStopPollNs = 20'000'000;

  std::int64_t nowNs() override;
  /// A signal interrupting the sleep resumes it towards the same absolute deadline.
  void sleepUntilNs(std::int64_t deadline_ns) override;
  /// Sleeps in slices of at most kStopPollNs and looks at `stop` after each slice and after every
  /// signal that interrupts the sleep (EINTR): a SIGINT handler that sets the flag ends it at once.
  bool sleepUntilNsOrStop(std::int64_t deadline_ns, const std::atomic<bool>& stop) override;
  bool realTime() const override { return true; }
};

class SimulatedClock final : public LoopClock {
 public:
  std::int64_t nowNs() override { return now_ns_; }
  void sleepUntilNs(std::int64_t deadline_ns) override {
    if (deadline_ns > now_ns_) now_ns_ = deadline_ns;
  }
  bool realTime() const override { return false; }
  void advanceNs(std::int64_t ns) { now_ns_ += ns; }

 private:
  std::int64_t now_ns_ = 0;
};

/// CLOCK_MONOTONIC now, in nanoseconds (also what MonotonicClock uses).
std::int64_t monotonicNowNs();

}  // namespace marmot::executor
