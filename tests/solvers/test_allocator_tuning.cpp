// keepFreedMemoryInProcess (allocator_tuning.hpp): on glibc, a block of tens of megabytes (MUMPS'
// fronts at MARM N = 30) then comes from the heap, not from its own mmap, and freeing it does not
// hand it back to the kernel (the heap does not shrink).
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#include "marmot/solvers/allocator_tuning.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace {

TEST(AllocatorTuning, FrontSizedBlocksStayInTheProcess) {
#if !defined(__GLIBC__)
  GTEST_SKIP() << "not glibc: keepFreedMemoryInProcess has no effect";
#else
  ASSERT_TRUE(marmot::solvers::keepFreedMemoryInProcess());
  constexpr std::size_t kFront = 64u << 20;  // above glibc's largest mmap threshold (32 MiB)
  const std::size_t mapped_before = mallinfo2().hblkhd;
  char* block = static_cast<char*>(std::malloc(kFront));
  ASSERT_NE(block, nullptr);
  std::memset(block, 1, kFront);
  EXPECT_LT(mallinfo2().hblkhd, mapped_before + kFront) << "the block was mmapped on its own";
  const std::size_t heap_with_block = mallinfo2().arena;
  std::free(block);
  EXPECT_GE(mallinfo2().arena, heap_with_block) << "the heap was trimmed back to the kernel";
#endif
}

}  // namespace
