#include "marmot/solvers/allocator_tuning.hpp"

#include <climits>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace marmot::solvers {

bool keepFreedMemoryInProcess() {
#if defined(__GLIBC__)
  // No block gets its own mapping (a threshold alone stops at 32 MiB, and MARM's N = 30 fronts are
  // larger), and the heap's top is never given back.
  const bool mmap_ok = mallopt(M_MMAP_MAX, 0) == 1;
  const bool trim_ok = mallopt(M_TRIM_THRESHOLD, INT_MAX) == 1;
  return mmap_ok && trim_ok;
#else
  return false;
#endif
}

}  // namespace marmot::solvers
