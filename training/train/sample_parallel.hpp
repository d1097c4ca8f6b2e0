#pragma once
/// @file sample_parallel.hpp
/// The thread pools of `heartemu train`'s C++ stages (sensitivities, biomarker rounds, closed-loop fit):
/// indices handed out one at a time, so the result of index i does not depend on the scheduling.

#include <cstddef>
#include <functional>

#include "surrogate/emulator_run.hpp"

namespace heartemu::training {

/// work(thread, i) for i = 0 .. n−1 over `threads` threads (at least one); init(thread) runs first on
/// each. The first exception of a worker stops the others and is rethrown here after the join.
void parallel_for(std::size_t n, int threads, const std::function<void(int)>& init,
                  const std::function<void(int, std::size_t)>& work);

/// work(emulator, i) for i = 0 .. n−1 over `threads` threads, each with its own Emulator of `model`
/// (the network scratch is per emulator); work returns false to stop the others.
void for_each_sample_parallel(const surrogate::EmulatorModel& model, std::size_t n, int threads,
                              const std::function<bool(const surrogate::Emulator&, std::size_t)>& work);

}  // namespace heartemu::training
