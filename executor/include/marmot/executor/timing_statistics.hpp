#pragma once
// Timing of the control loop: the period between successive wake-ups, the wake-up latency (how
// late after its deadline a cycle started) and the work time of each cycle, with missed deadlines
// (a cycle whose work ended after the next deadline; the loop then skips to the first deadline
// still ahead, and counts every skipped one).

#include <cstdint>
#include <string>
#include <vector>

namespace marmot::executor {

/// Summary of one series of durations, in microseconds.
struct DurationSummary {
  std::uint64_t count = 0;
  double min = 0, mean = 0, max = 0, p50 = 0, p99 = 0, stddev = 0;
};

struct TimingReport {
  double nominal_period_us = 0;
  DurationSummary period;     ///< wake-up to wake-up
  DurationSummary latency;    ///< wake-up minus deadline
  DurationSummary work;       ///< cycle start to end of its work
  double jitter_max_us = 0;   ///< max |period - nominal|
  double jitter_rms_us = 0;   ///< rms of (period - nominal)
  std::uint64_t cycles = 0;
  std::uint64_t missed_deadlines = 0;           ///< deadlines skipped in total
  std::uint64_t max_consecutive_missed = 0;
  std::string text() const;  ///< one line: "period p50 1000.0 us p99 ... max ...; missed 0"
};

class TimingStatistics {
 public:
  TimingStatistics(double nominal_period_s, std::size_t expected_cycles);
  /// One cycle: its wake-up time, its deadline and the end of its work (ns, same clock).
  void addCycle(std::int64_t wake_ns, std::int64_t deadline_ns, std::int64_t work_end_ns);
  void addMissed(std::uint64_t skipped, std::uint64_t consecutive);
  TimingReport report() const;

 private:
  double nominal_us_;
  std::int64_t last_wake_ns_ = -1;
  std::vector<float> period_us_, latency_us_, work_us_;
  std::uint64_t missed_ = 0, max_consecutive_ = 0;
};

/// Summary of a series (sorted copy for the percentiles).
DurationSummary summarize(std::vector<float> values);

}  // namespace marmot::executor
