// core/heap_reuse.hpp: after keep_freed_heap_for_reuse() a buffer of the size of `heartemu train`'s
// rollout tensors comes from the heap (not from a fresh mmap) and stays in the process once freed. With
// glibc's defaults in a fresh process (this test's own executable) both would fail: the buffer is above
// the initial 128 KiB mmap threshold and the freed heap top above the 128 KiB trim threshold.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>

#include "core/heap_reuse.hpp"

#if defined(__GLIBC__)
#include <malloc.h>

TEST(HeapReuse, ABufferOfTrainingSizeComesFromTheHeapAndStaysAfterFree) {
  if (std::getenv("HEARTEMU_GLIBC_MALLOC_DEFAULTS")) GTEST_SKIP() << "HEARTEMU_GLIBC_MALLOC_DEFAULTS is set";
  heartemu::keep_freed_heap_for_reuse();
  const std::size_t n = 24u << 20;  // 24 MiB: about the LV's pre-activations at hidden width 24 (320 × 384 × 24 doubles, 23.6 MB)
  const struct mallinfo2 before = mallinfo2();
  char* p = static_cast<char*>(std::malloc(n));
  ASSERT_NE(p, nullptr);
  std::memset(p, 1, n);
  const struct mallinfo2 during = mallinfo2();
  EXPECT_EQ(during.hblkhd, before.hblkhd) << "the buffer was mmap'ed";
  EXPECT_GE(during.arena, n);
  std::free(p);
  const struct mallinfo2 after = mallinfo2();
  EXPECT_GE(after.arena, n) << "the freed buffer went back to the kernel";
  EXPECT_GE(after.fordblks, n);
}
#endif
