#include "marmot/executor/command_log.hpp"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

namespace marmot::executor {
namespace {

// Record kinds in the number buffer.
constexpr double kCommand = 1, kState = 2, kEvent = 3;

}  // namespace

CommandLog::CommandLog(const std::string& path, const std::vector<std::string>& joint_names,
                       double flush_interval_s)
    : path_(path), joints_(static_cast<int>(joint_names.size())), flush_interval_s_(flush_interval_s) {
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw std::runtime_error("cannot open log file '" + path + "': " + std::strerror(errno));
  std::fprintf(file_, "# marmot executor log v1, flushed every %.0f ms\n", flush_interval_s * 1e3);
  std::fprintf(file_, "# C,loop_time,sequence,{mode,position,velocity,effort,stiffness,damping} per joint\n");
  std::fprintf(file_, "# S,loop_time,sequence,robot_time,{position,velocity,effort} per joint\n");
  std::fprintf(file_, "# E,loop_time,text\n# joints:");
  for (const std::string& n : joint_names) std::fprintf(file_, " %s", n.c_str());
  std::fprintf(file_, "\n");
  std::fflush(file_);
  pending_.reserve(1 << 16);
  writer_ = std::thread([this] { writerLoop(); });
}

CommandLog::~CommandLog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (writer_.joinable()) writer_.join();
  if (file_) std::fclose(file_);
}

void CommandLog::logCommand(double loop_time, const CommandFrame& command) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.push_back(kCommand);
  pending_.push_back(loop_time);
  pending_.push_back(command.sequence);
  for (const JointCommand& c : command.joints) {
    pending_.insert(pending_.end(), {double(c.mode), c.position, c.velocity, c.effort, c.stiffness, c.damping});
  }
  for (int j = static_cast<int>(command.joints.size()); j < joints_; ++j)
    pending_.insert(pending_.end(), 6, 0.0);
  ++records_;
}

void CommandLog::logState(double loop_time, const StateFrame& state) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.push_back(kState);
  pending_.push_back(loop_time);
  pending_.push_back(static_cast<double>(state.sequence));
  pending_.push_back(state.robot_time);
  for (int j = 0; j < joints_; ++j) {
    const bool has = j < state.q.size();
    pending_.push_back(has ? state.q[j] : 0.0);
    pending_.push_back(has ? state.v[j] : 0.0);
    pending_.push_back(has && j < state.effort.size() ? state.effort[j] : 0.0);
  }
  ++records_;
}

void CommandLog::logEvent(double loop_time, const std::string& text) {
  std::lock_guard<std::mutex> lock(mutex_);
  pending_.push_back(kEvent);
  pending_.push_back(loop_time);
  pending_.push_back(static_cast<double>(pending_events_.size()));
  pending_events_.push_back(text);
  ++records_;
}

void CommandLog::flush() {
  std::unique_lock<std::mutex> lock(mutex_);
  const std::uint64_t target = flushes_done_ + 1;
  flush_requested_ = true;
  wake_.notify_all();
  flushed_.wait(lock, [&] { return flushes_done_ >= target + 1 || (flushes_done_ >= target && !flush_requested_); });
}

void CommandLog::writerLoop() {
  std::vector<double> numbers;
  std::vector<std::string> events;
  numbers.reserve(1 << 16);
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait_for(lock, std::chrono::duration<double>(flush_interval_s_),
                   [&] { return stop_ || flush_requested_; });
    const bool stopping = stop_;
    flush_requested_ = false;
    numbers.swap(pending_);
    events.swap(pending_events_);
    lock.unlock();
    writeRecords(numbers, events);
    std::fflush(file_);
    numbers.clear();
    events.clear();
    lock.lock();
    ++flushes_done_;
    flushed_.notify_all();
    if (stopping && pending_.empty()) return;
  }
}

void CommandLog::writeRecords(const std::vector<double>& n, const std::vector<std::string>& events) {
  std::size_t i = 0;
  while (i < n.size()) {
    const double kind = n[i];
    if (kind == kCommand) {
      std::fprintf(file_, "C,%.6f,%.0f", n[i + 1], n[i + 2]);
      i += 3;
      for (int j = 0; j < joints_; ++j, i += 6)
        std::fprintf(file_, ",%.0f,%.9g,%.9g,%.9g,%.9g,%.9g", n[i], n[i + 1], n[i + 2], n[i + 3], n[i + 4], n[i + 5]);
    } else if (kind == kState) {
      std::fprintf(file_, "S,%.6f,%.0f,%.6f", n[i + 1], n[i + 2], n[i + 3]);
      i += 4;
      for (int j = 0; j < joints_; ++j, i += 3) std::fprintf(file_, ",%.9g,%.9g,%.9g", n[i], n[i + 1], n[i + 2]);
    } else {
      std::fprintf(file_, "E,%.6f,%s", n[i + 1], events[static_cast<std::size_t>(n[i + 2])].c_str());
      i += 3;
    }
    std::fputc('\n', file_);
  }
}

}  // namespace marmot::executor
