#pragma once
// Runs body(i, worker) for i in [0, count) on `threads` threads (the calling one among them), items
// taken in order from a shared counter: uneven items (a self-collision instance next to a bound
// row) balance themselves. Each item must write only its own outputs; the results are then the same
// for any thread count. The first exception thrown by a body is rethrown once all threads stopped.
// Private to the solvers library.

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace marmot::solvers::detail {

/// The number of workers parallelFor(count, threads, ...) runs (worker indices 0 .. this - 1), for
/// callers that keep per-worker state.
inline int parallelWorkers(int count, int threads) { return std::clamp(threads, 1, std::max(1, count)); }

template <class Body>
void parallelFor(int count, int threads, const Body& body) {
  const int workers = parallelWorkers(count, threads);
  if (workers == 1) {
    for (int i = 0; i < count; ++i) body(i, 0);
    return;
  }
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto run = [&](int worker) {
    for (int i = next++; i < count && !failed; i = next++) {
      try {
        body(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(workers - 1);
  for (int w = 1; w < workers; ++w) pool.emplace_back(run, w);
  run(0);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace marmot::solvers::detail
