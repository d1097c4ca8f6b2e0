#include "surrogate/query_parallel.hpp"

#include <algorithm>
#include <exception>
#include <thread>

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
  auto work = [&](int tid, const Emulator& e) {
    std::vector<std::size_t> share;
    std::vector<std::vector<std::string>> sets;
    for (std::size_t i = static_cast<std::size_t>(tid); i < overrides.size(); i += static_cast<std::size_t>(n)) {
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
  if (n == 1) {
    work(0, emulator);
    return results;
  }
  std::vector<std::exception_ptr> failure(n);
  std::vector<std::thread> pool;
  for (int t = 0; t < n; ++t) {
    pool.emplace_back([&, t] {
      try {
        if (t == 0) {
          work(0, emulator);
        } else {
          const Emulator own(emulator.model(), emulator.backend());
          work(t, own);
        }
      } catch (...) {
        failure[t] = std::current_exception();
      }
    });
  }
  for (auto& t : pool) t.join();
  for (const auto& f : failure) {
    if (f) std::rethrow_exception(f);
  }
  return results;
}

}  // namespace heartemu::surrogate
