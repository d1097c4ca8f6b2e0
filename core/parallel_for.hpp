#pragma once
/// @file parallel_for.hpp
/// A small thread pool for independent jobs: indices handed out one at a time, so the result of
/// index i does not depend on the scheduling (`heartemu train`'s C++ stages, many emulator queries).

#include <cstddef>
#include <functional>

namespace heartemu {

/// work(thread, i) for i = 0 .. n−1 over `threads` threads (at least one); init(thread) runs first on
/// each. The first exception of a worker stops the others and is rethrown here after the join.
void parallel_for(std::size_t n, int threads, const std::function<void(int)>& init,
                  const std::function<void(int, std::size_t)>& work);

}  // namespace heartemu
