#include "marmot/executor/loop_clock.hpp"

#include <algorithm>
#include <cerrno>
#include <ctime>

namespace marmot::executor {
namespace {

timespec toTimespec(std::int64_t ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1000000000LL);
  ts.tv_nsec = static_cast<long>(ns % 1000000000LL);
  return ts;
}

}  // namespace

std::int64_t monotonicNowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

bool LoopClock::sleepUntilNsOrStop(std::int64_t deadline_ns, const std::atomic<bool>& stop) {
  if (stop.load()) return false;
  sleepUntilNs(deadline_ns);
  return !stop.load();
}

std::int64_t MonotonicClock::nowNs() { return monotonicNowNs(); }

void MonotonicClock::sleepUntilNs(std::int64_t deadline_ns) {
  const timespec ts = toTimespec(deadline_ns);
  // An absolute deadline: a signal interrupting the sleep resumes towards the same instant.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

bool MonotonicClock::sleepUntilNsOrStop(std::int64_t deadline_ns, const std::atomic<bool>& stop) {
  for (;;) {
    if (stop.load()) return false;
    const std::int64_t now = monotonicNowNs();
    if (now >= deadline_ns) return true;
    // Absolute wake-ups: the last slice ends exactly at the deadline. EINTR (a signal, whose
    // handler may have set `stop`) and the end of a slice both come back to the check above.
    const timespec ts = toTimespec(std::min(deadline_ns, now + kStopPollNs));
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
  }
}

}  // namespace marmot::executor
