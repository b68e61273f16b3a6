#pragma once
// Thread-safe control of a running executor from another thread (a UI, a signal-watching thread,
// a test): pause, resume, abort with a reason.
// Pause freezes the trajectory clock and holds the current sample with zero velocity; resume
// continues from there. Abort stops streaming and commands the safe hold (see safety.hpp).

#include <atomic>
#include <mutex>
#include <string>

namespace marmot::executor {

class ControlHandle {
 public:
  void pause() { paused_.store(true); }
  void resume() { paused_.store(false); }
  bool paused() const { return paused_.load(); }
  /// Asks the loop to abort at its next cycle; the first reason given is kept.
  void abort(const std::string& reason);
  bool abortRequested() const { return abort_.load(); }
  std::string abortReason() const;

 private:
  std::atomic<bool> paused_{false};
  std::atomic<bool> abort_{false};
  mutable std::mutex mutex_;
  std::string reason_;
};

}  // namespace marmot::executor
