#pragma once
/// @file query_parallel.hpp
/// Many emulator queries on several threads (`query --samples`, `sensitivity`): each thread has an
/// Emulator of its own (the same model and backend; one Emulator answers one query at a time) and
/// runs an interleaved share of the queries in lockstep batches of eight (Emulator::query_batch),
/// every query from the case's initial state. So a result does not depend on the other queries or
/// on the thread count beyond the Newton tolerance of the lockstep step (1e-8 relative: the lanes
/// of a batch share their Jacobian refreshes).

#include <string>
#include <vector>

#include "surrogate/emulator_run.hpp"

namespace heartemu::surrogate {

/// The threads to use for `queries` queries: `requested`, or every hardware thread when it is 0;
/// at least 1 and at most one per query.
int query_threads(int requested, std::size_t queries);

/// Runs overrides[i] as query i (errors[i]: "" or why the query failed; an InputError for a bad
/// key or value is rethrown after the threads join).
std::vector<QueryResult> query_in_parallel(const Emulator& emulator, const std::vector<std::vector<std::string>>& overrides,
                                           int threads, std::vector<std::string>& errors);

}  // namespace heartemu::surrogate
