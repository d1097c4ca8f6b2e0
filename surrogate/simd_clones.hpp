#pragma once
/// @file simd_clones.hpp
/// Function multiversioning for the emulator's SIMD kernels (GCC on x86-64; elsewhere plain
/// functions): the loader picks the clone for the CPU. Internal to heartemu_surrogate.
///   HEARTEMU_CLONES_WIDE  AVX-512 (8 doubles), AVX2 (4), SSE2: kernels over many entries (hidden
///                         layers, lanes of the lockstep batch)
///   HEARTEMU_CLONES_AVX2  AVX2, SSE2: kernels over the four chambers or valves of one query (an
///                         AVX-512 clone would vectorize by 8 and leave n = 4 to its scalar remainder)
///   HEARTEMU_INLINE       a helper forced inline into each clone of its caller

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define HEARTEMU_CLONES_WIDE __attribute__((target_clones("avx512f", "avx2", "default")))
#define HEARTEMU_CLONES_AVX2 __attribute__((target_clones("avx2", "default")))
#define HEARTEMU_INLINE inline __attribute__((always_inline))
#else
#define HEARTEMU_CLONES_WIDE
#define HEARTEMU_CLONES_AVX2
#define HEARTEMU_INLINE inline
#endif
