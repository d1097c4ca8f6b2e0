#pragma once
/// @file sample_parallel.hpp
/// The thread pools of `heartemu train`'s C++ stages (sensitivities, biomarker rounds, closed-loop fit):
/// heartemu::parallel_for (core/parallel_for.hpp), and per-thread emulators over it.

#include <cstddef>
#include <functional>

#include "core/parallel_for.hpp"
#include "surrogate/emulator_run.hpp"

namespace heartemu::training {

/// work(emulator, i) for i = 0 .. n−1 over `threads` threads, each with its own Emulator of `model`
/// (the network scratch is per emulator); work returns false to stop the others.
void for_each_sample_parallel(const surrogate::EmulatorModel& model, std::size_t n, int threads,
                              const std::function<bool(const surrogate::Emulator&, std::size_t)>& work);

}  // namespace heartemu::training
