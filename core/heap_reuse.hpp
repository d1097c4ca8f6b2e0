#pragma once
/// @file heap_reuse.hpp
/// Keep freed heap memory in the process for reuse (glibc malloc), for loops that allocate and free
/// the same large buffers many times (`heartemu train`: each Adam iteration's libtorch rollout and its
/// gradients allocate tensors of 1–30 MB).
///
/// Why: with glibc's defaults such buffers are mmap'ed or trimmed back to the kernel when freed, and
/// every page is faulted in and zeroed again at the next allocation. Measured in `heartemu train`
/// (LV at hidden width 24, 2 threads): 100 % system time and about 5 s per Adam iteration, against
/// about 1 s with the settings below (docs/emulators.md §7 item 30).

namespace heartemu {

/// Raises glibc's mmap threshold to its maximum (32 MiB) and its trim threshold and top pad so that
/// freed memory stays mapped: the process keeps its peak heap. No effect without glibc, or with the
/// environment variable HEARTEMU_GLIBC_MALLOC_DEFAULTS set (the baseline of benchmarks/run_train.sh).
void keep_freed_heap_for_reuse();

}  // namespace heartemu
