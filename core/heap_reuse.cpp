#include "core/heap_reuse.hpp"

#include <cstdlib>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace heartemu {

void keep_freed_heap_for_reuse() {
#if defined(__GLIBC__)
  if (std::getenv("HEARTEMU_GLIBC_MALLOC_DEFAULTS")) return;  // the baseline of benchmarks/run_train.sh
  // Setting any of these also turns off glibc's dynamic adjustment of the mmap threshold.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);  // the largest glibc accepts on 64-bit systems
  mallopt(M_TRIM_THRESHOLD, 1 << 30);           // keep up to 1 GiB of free memory at the heap's top
  mallopt(M_TOP_PAD, 256 * 1024 * 1024);        // grow the heap in large steps
#endif
}

}  // namespace heartemu
