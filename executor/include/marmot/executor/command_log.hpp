#pragma once
// A log of every command sent and every state received, written to a CSV-like text file while the
// loop runs. The loop only copies numbers into a buffer (no formatting, no I/O); a writer thread
// formats them and flushes the file every `flush_interval` (100 ms by default), so at most that
// much is lost if the process dies. Layout (one record per line, comma-separated):
//   # marmot executor log v1 ... (header lines start with '#', the last names the joints)
//   C,loop_time,sequence,{mode,position,velocity,effort,stiffness,damping} per joint
//   S,loop_time,sequence,robot_time,{position,velocity,effort} per joint
//   E,loop_time,text                       (events: start, ramp, pause, abort reason, end)
// loop_time is seconds since the start of the run on the executor's clock.

#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "marmot/executor/joint_command.hpp"

namespace marmot::executor {

class CommandLog {
 public:
  /// Opens (truncates) `path`; throws std::runtime_error naming it if it cannot.
  CommandLog(const std::string& path, const std::vector<std::string>& joint_names,
             double flush_interval_s = 0.1);
  ~CommandLog();  ///< writes what is left and closes the file
  CommandLog(const CommandLog&) = delete;
  CommandLog& operator=(const CommandLog&) = delete;

  void logCommand(double loop_time, const CommandFrame& command);
  void logState(double loop_time, const StateFrame& state);
  void logEvent(double loop_time, const std::string& text);
  /// Writes everything logged so far (blocks until written and flushed).
  void flush();
  const std::string& path() const { return path_; }
  std::uint64_t records() const { return records_; }

 private:
  void writerLoop();
  void writeRecords(const std::vector<double>& numbers, const std::vector<std::string>& events);

  std::string path_;
  std::FILE* file_ = nullptr;
  int joints_;
  double flush_interval_s_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::vector<double> pending_;  // encoded records: kind, then fields
  std::vector<std::string> pending_events_;
  bool stop_ = false;
  bool flush_requested_ = false;
  std::uint64_t flushes_done_ = 0;
  std::condition_variable flushed_;
  std::uint64_t records_ = 0;
  std::thread writer_;
};

}  // namespace marmot::executor
