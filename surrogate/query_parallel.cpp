#include "surrogate/query_parallel.hpp"

#include <algorithm>
#include <memory>
#include <thread>

#include "core/parallel_for.hpp"

namespace heartemu::surrogate {

int query_threads(int requested, std::size_t queries) {
  const int wanted = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  return static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(wanted, 1)), std::max<std::size_t>(queries, 1)));
}

std::vector<QueryResult> query_in_parallel(const Emulator& emulator, const std::vector<std::vector<std::string>>& overrides,
                                           int threads, std::vector<std::string>& errors) {
  const int n = query_threads(threads, overrides.size());
  std::vector<QueryResult> results(overrides.size());
  errors.assign(overrides.size(), "");
  auto work = [&](int share_index, const Emulator& e) {  // queries share_index, share_index + n, ...
    std::vector<std::size_t> share;
    std::vector<std::vector<std::string>> sets;
    for (std::size_t i = static_cast<std::size_t>(share_index); i < overrides.size(); i += static_cast<std::size_t>(n)) {
      share.push_back(i);
      sets.push_back(overrides[i]);
    }
    std::vector<std::string> share_errors;
    std::vector<QueryResult> share_results = e.query_batch(sets, {}, false, share_errors);
    for (std::size_t k = 0; k < share.size(); ++k) {
      results[share[k]] = std::move(share_results[k]);
      errors[share[k]] = std::move(share_errors[k]);
    }
  };
  // Thread 0 answers with `emulator`, every other thread with an Emulator of its own.
  std::vector<std::unique_ptr<Emulator>> own(static_cast<std::size_t>(n));
  parallel_for(
      static_cast<std::size_t>(n), n,
      [&](int t) {
        if (t > 0) own[t] = std::make_unique<Emulator>(emulator.model(), emulator.backend());
      },
      [&](int t, std::size_t share) { work(static_cast<int>(share), t > 0 ? *own[t] : emulator); });
  return results;
}

}  // namespace heartemu::surrogate
