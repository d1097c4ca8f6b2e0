#pragma once
/// @file query_parallel.hpp
/// Emulator work on several threads, each thread with an Emulator of its own (one Emulator answers
/// one query at a time: its network scratch is per emulator): `heartemu train`'s C++ stages
/// (for_each_with_emulator), and many queries (`query --samples`, `sensitivity`: query_in_parallel,
/// an interleaved share of the queries per thread in lockstep batches of eight, Emulator::query_batch,
/// every query from the case's initial state). So a result does not depend on the other queries or
/// on the thread count beyond the Newton tolerance of the lockstep step (1e-8 relative: the lanes
/// of a batch share their Jacobian refreshes).

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "surrogate/emulator_run.hpp"

namespace heartemu::surrogate {

/// work(emulator, i) for i = 0 .. n−1 over `threads` threads (core/parallel_for.hpp), each with its
/// own Emulator of `model` and `backend`; work returns false to stop the others.
void for_each_with_emulator(const EmulatorModel& model, std::size_t n, int threads,
                            const std::function<bool(const Emulator&, std::size_t)>& work,
                            Backend backend = Backend::eigen);

/// The threads to use for `queries` queries: `requested`, or every hardware thread when it is 0;
/// at least 1 and at most one per query.
int query_threads(int requested, std::size_t queries);

/// Runs overrides[i] as query i (errors[i]: "" or why the query failed; an InputError for a bad
/// key or value is rethrown after the threads join).
std::vector<QueryResult> query_in_parallel(const Emulator& emulator, const std::vector<std::vector<std::string>>& overrides,
                                           int threads, std::vector<std::string>& errors, const QueryOptions& options = {});

}  // namespace heartemu::surrogate
