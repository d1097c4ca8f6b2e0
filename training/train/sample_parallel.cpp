#include "training/train/sample_parallel.hpp"

#include <algorithm>
#include <atomic>
#include <memory>
#include <vector>

namespace heartemu::training {

void for_each_sample_parallel(const surrogate::EmulatorModel& model, std::size_t n, int threads,
                              const std::function<bool(const surrogate::Emulator&, std::size_t)>& work) {
  std::vector<std::unique_ptr<surrogate::Emulator>> emulators(static_cast<std::size_t>(std::max(1, threads)));
  std::atomic<bool> stop{false};
  parallel_for(
      n, threads, [&](int t) { emulators[t] = std::make_unique<surrogate::Emulator>(model); },
      [&](int t, std::size_t i) {
        if (!stop && !work(*emulators[t], i)) stop = true;
      });
}

}  // namespace heartemu::training
