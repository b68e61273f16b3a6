#include "marmot/executor/timing_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace marmot::executor {

DurationSummary summarize(std::vector<float> values) {
  DurationSummary s;
  s.count = values.size();
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double sum = 0, sum2 = 0;
  for (float x : values) {
    sum += x;
    sum2 += double(x) * x;
  }
  const auto n = static_cast<double>(values.size());
  s.min = values.front();
  s.max = values.back();
  s.mean = sum / n;
  s.stddev = std::sqrt(std::max(0.0, sum2 / n - s.mean * s.mean));
  const auto pct = [&](double p) {  // nearest rank
    const double rank = std::max(1.0, std::ceil(p * n));
    return double(values[std::min(values.size(), static_cast<std::size_t>(rank)) - 1]);
  };
  s.p50 = pct(0.50);
  s.p99 = pct(0.99);
  return s;
}

TimingStatistics::TimingStatistics(double nominal_period_s, std::size_t expected_cycles)
    : nominal_us_(nominal_period_s * 1e6) {
  period_us_.reserve(expected_cycles);
  latency_us_.reserve(expected_cycles);
  work_us_.reserve(expected_cycles);
}

void TimingStatistics::addCycle(std::int64_t wake_ns, std::int64_t deadline_ns, std::int64_t work_end_ns) {
  if (last_wake_ns_ >= 0) period_us_.push_back(static_cast<float>((wake_ns - last_wake_ns_) * 1e-3));
  last_wake_ns_ = wake_ns;
  latency_us_.push_back(static_cast<float>((wake_ns - deadline_ns) * 1e-3));
  work_us_.push_back(static_cast<float>((work_end_ns - wake_ns) * 1e-3));
}

void TimingStatistics::addMissed(std::uint64_t skipped, std::uint64_t consecutive) {
  missed_ += skipped;
  max_consecutive_ = std::max(max_consecutive_, consecutive);
}

TimingReport TimingStatistics::report() const {
  TimingReport r;
  r.nominal_period_us = nominal_us_;
  r.period = summarize(period_us_);
  r.latency = summarize(latency_us_);
  r.work = summarize(work_us_);
  r.cycles = latency_us_.size();
  r.missed_deadlines = missed_;
  r.max_consecutive_missed = max_consecutive_;
  double sum2 = 0;
  for (float p : period_us_) {
    const double e = p - nominal_us_;
    sum2 += e * e;
    r.jitter_max_us = std::max(r.jitter_max_us, std::abs(e));
  }
  if (!period_us_.empty()) r.jitter_rms_us = std::sqrt(sum2 / period_us_.size());
  return r;
}

std::string TimingReport::text() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%llu cycles at %.1f us: period min %.1f mean %.1f p50 %.1f p99 %.1f max %.1f us; "
                "jitter rms %.1f max %.1f us; wake-up latency p50 %.1f p99 %.1f max %.1f us; "
                "work p99 %.1f us; missed deadlines %llu (at most %llu in a row)",
                static_cast<unsigned long long>(cycles), nominal_period_us, period.min, period.mean,
                period.p50, period.p99, period.max, jitter_rms_us, jitter_max_us, latency.p50,
                latency.p99, latency.max, work.p99, static_cast<unsigned long long>(missed_deadlines),
                static_cast<unsigned long long>(max_consecutive_missed));
  return buf;
}

}  // namespace marmot::executor
