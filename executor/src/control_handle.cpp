#include "marmot/executor/control_handle.hpp"

namespace marmot::executor {

void ControlHandle::abort(const std::string& reason) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!abort_.load()) reason_ = reason;
  abort_.store(true);
}

std::string ControlHandle::abortReason() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return reason_;
}

}  // namespace marmot::executor
