#include "surrogate/query_parallel.hpp"

#include <algorithm>
#include <atomic>
#include <memory>
#include <thread>

#include "core/parallel_for.hpp"

namespace heartemu::surrogate {

int query_threads(int requested, std::size_t queries) {
  const int wanted = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  return static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(wanted, 1)), std::max<std::size_t>(queries, 1)));
}

void for_each_with_emulator(const EmulatorModel& model, std::size_t n, int threads,
                            const std::function<bool(const Emulator&, std::size_t)>& work, Backend backend) {
  std::vector<std::unique_ptr<Emulator>> emulators(static_cast<std::size_t>(std::max(1, threads)));
  std::atomic<bool> stop{false};
  parallel_for(
      n, threads, [&](int t) { emulators[t] = std::make_unique<Emulator>(model, backend); },
      [&](int t, std::size_t i) {
        if (!stop && !work(*emulators[t], i)) stop = true;
      });
}

std::vector<QueryResult> query_in_parallel(const Emulator& emulator, const std::vector<std::vector<std::string>>& overrides,
                                           int threads, std::vector<std::string>& errors, const QueryOptions& options) {
  const int n = query_threads(threads, overrides.size());
  std::vector<QueryResult> results(overrides.size());
  errors.assign(overrides.size(), "");
  // Share k: queries k, k + n, k + 2n, ... in lockstep batches.
  auto run_share = [&](const Emulator& e, std::size_t k) {
    std::vector<std::size_t> share;
    std::vector<std::vector<std::string>> sets;
    for (std::size_t i = k; i < overrides.size(); i += static_cast<std::size_t>(n)) {
      share.push_back(i);
      sets.push_back(overrides[i]);
    }
    std::vector<std::string> share_errors;
    std::vector<QueryResult> share_results = e.query_batch(sets, options, false, share_errors);
    for (std::size_t j = 0; j < share.size(); ++j) {
      results[share[j]] = std::move(share_results[j]);
      errors[share[j]] = std::move(share_errors[j]);
    }
    return true;
  };
  if (n == 1) {
    run_share(emulator, 0);
  } else {
    for_each_with_emulator(emulator.model(), static_cast<std::size_t>(n), n, run_share, emulator.backend());
  }
  return results;
}

}  // namespace heartemu::surrogate
