#include "training/train/sample_parallel.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace heartemu::training {

void parallel_for(std::size_t n, int threads, const std::function<void(int)>& init,
                  const std::function<void(int, std::size_t)>& work) {
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex mutex;
  std::vector<std::thread> pool;
  for (int t = 0; t < std::max(1, threads); ++t) {
    pool.emplace_back([&, t]() {
      try {
        init(t);
        for (std::size_t i = next++; i < n; i = next++) work(t, i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next = n;
      }
    });
  }
  for (auto& th : pool) th.join();
  if (failure) std::rethrow_exception(failure);
}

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
