#pragma once
// An opt-in for programs that run Ipopt: MUMPS, its sparse LDLᵀ, allocates and frees multi-megabyte
// fronts at every factorisation. glibc's defaults hand such blocks back to the kernel when freed
// (mmap above 128 KiB, heap trimming) and the next factorisation page-faults them in again: about a
// third of a MARM Ipopt solve at N = 30 here (docs/benchmarks.md, session 7). This keeps freed
// memory in the process: no block gets its own mmap, the heap is never trimmed (the process keeps
// its high-water mark). It changes process-wide allocator settings, so it
// is the program's choice, made once at start-up (apps/main.cpp, the benchmarks); a library never
// calls it. Returns false where it has no effect (not glibc).
namespace marmot::solvers {

bool keepFreedMemoryInProcess();

}  // namespace marmot::solvers
