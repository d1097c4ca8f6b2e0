// emulator_benchmark: the cost of ONE heartbeat of the shipped emulator models/lumped_emulator.json
// (latent neural ODE chambers, live 0D circulation, the model's step: 2.5 ms) against the lumped FOM it emulates
// (cases/lumped/rdq20_E.toml, fixed-step partitioned scheme, 154 states), both from their own
// limit cycle and both in this process, on one core:
//   BM_lumped_fom       one FOM beat (the baseline)
//   BM_emulator_beat    emulator beats (exported-weights path, 10 per query); counters: ratio to the FOM, real-time factor
//   BM_emulator_torch   the same with the libtorch evaluation of the networks
//   BM_emulator_batch   100 queries at Latin-hypercube points of the training box, each to its limit
//                       cycle from the previous one (as `query --samples` did before the lockstep batch); items = heartbeats
//   BM_emulator_lockstep the same 100 queries eight at a time in lockstep SIMD (Emulator::query_batch)
//   BM_emulator_threads/N 1000 Latin-hypercube points of the training box on N threads, as `query
//                       --samples --threads N` runs them (query_in_parallel: each thread's share in
//                       lockstep); wall time; N = 1, 2, 4, ... up to the hardware threads; counters:
//                       beats/s, the ratio to N = 1 of this run (the baseline), the ratio to the FOM
// Requirements (issue): a 0.8 s beat in < 0.8 ms (1000x real time), >= 1e4 beats/s in batch.
// HEARTEMU_SOURCE_DIR in the environment replaces the checkout compiled in (the binary run from a
// copy of the tree on another machine: benchmarks/bundle_emulator_benchmark.sh).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <thread>

#include "fom/lumped/lumped_driver.hpp"
#include "surrogate/emulator_run.hpp"
#include "surrogate/query_parallel.hpp"
#include "training/samplers.hpp"

namespace {

namespace hl = heartemu::lumped;
namespace hs = heartemu::surrogate;

/// The checkout: $HEARTEMU_SOURCE_DIR, else the one this binary was built from.
std::string source_dir() {
  const char* dir = std::getenv("HEARTEMU_SOURCE_DIR");
  return dir ? std::string(dir) : std::string(HEARTEMU_SOURCE_DIR);
}

double& fom_ms() {
  static double ms = 0.0;
  return ms;
}

/// The shipped model, or the model file named by HEARTEMU_BENCHMARK_MODEL (a candidate measured the same way).
const hs::EmulatorModel& model() {
  static const hs::EmulatorModel m = [] {
    const char* other = std::getenv("HEARTEMU_BENCHMARK_MODEL");
    return hs::load_model(other ? std::string(other) : source_dir() + "/models/lumped_emulator.json");
  }();
  return m;
}

void BM_lumped_fom(benchmark::State& state) {
  const hl::LumpedSetup setup =
      hl::lumped_setup_from_file(source_dir() + "/cases/lumped/rdq20_E.toml");
  hl::LumpedHeart heart = hl::build_lumped_heart(setup);
  const hl::LumpedRun first = hl::run_lumped(heart);
  std::vector<double> cycle = first.beats.final_state;
  heart.settings.min_beats = heart.settings.max_beats = 1;
  hl::LumpedRun r;
  const auto t0 = std::clock();
  for (auto _ : state) {
    r = hl::run_lumped(heart, cycle, heart.settings);
    benchmark::DoNotOptimize(r.beats.final_state.data());
  }
  fom_ms() = 1e3 * static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC / static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations());
}

void emulator_beat(benchmark::State& state, hs::Backend backend) {
  // Queries of ten beats from the limit cycle (min_beats = max_beats), so that the per-query set-up
  // (case resolution, calcium tables) weighs a tenth; the time per heartbeat counts the beats run.
  constexpr int kBeats = 10;
  long beats = 0;
  const hs::Emulator e(model(), backend);
  const hs::QueryResult first = e.query({});
  hs::QueryOptions o;
  o.initial_state = first.final_state;
  o.max_beats = kBeats;
  o.record = false;
  const auto t0 = std::clock();
  for (auto _ : state) {
    const hs::QueryResult r = e.query({"circulation.min_beats=" + std::to_string(kBeats)}, o);
    beats += r.beats;
    benchmark::DoNotOptimize(r.final_state.data());
  }
  const double ms = 1e3 * static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC / static_cast<double>(beats);
  state.counters["ms_per_beat"] = ms;
  state.counters["real_time_factor"] = 1e3 * first.T_HB / ms;
  if (fom_ms() > 0.0) state.counters["speedup_vs_fom"] = fom_ms() / ms;
  state.counters["beats_per_query"] = static_cast<double>(beats) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(beats);
}

void BM_emulator_beat(benchmark::State& state) { emulator_beat(state, hs::Backend::eigen); }
void BM_emulator_torch(benchmark::State& state) { emulator_beat(state, hs::Backend::torch); }

/// `count` Latin-hypercube points of the model's training box, as --set lists.
std::vector<std::vector<std::string>> batch_points(std::size_t count = 100) {
  std::vector<const hs::ModelInput*> free;
  for (const auto& in : model().inputs) {
    if (in.max > in.min && in.key.find("segments") == std::string::npos) free.push_back(&in);
  }
  std::vector<std::vector<std::string>> sets;
  for (const auto& p : heartemu::training::latin_hypercube(count, free.size(), 11, 1)) {
    std::vector<std::string> ov;
    for (std::size_t i = 0; i < free.size(); ++i) {
      ov.push_back(free[i]->key + "=" + std::to_string(free[i]->min + p[i] * (free[i]->max - free[i]->min)));
    }
    sets.push_back(std::move(ov));
  }
  return sets;
}

/// The 100 queries of batch_points, each to its limit cycle: one after the other (query, each from the
/// previous one's state), or eight at a time in lockstep (query_batch, each from the case's initial
/// state, as `query --samples` runs them).
void batch(benchmark::State& state, bool lockstep) {
  const hs::Emulator e(model());
  const auto sets = batch_points();
  long beats = 0;
  const auto t0 = std::clock();
  for (auto _ : state) {
    hs::QueryOptions o;
    o.record = false;
    if (lockstep) {
      std::vector<std::string> errors;
      for (const auto& r : e.query_batch(sets, o, false, errors)) beats += r.beats;
      continue;
    }
    for (const auto& ov : sets) {
      const hs::QueryResult r = e.query(ov, o);
      o.initial_state = r.final_state;
      beats += r.beats;
    }
  }
  const double s = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
  state.counters["beats_per_second"] = beats / s;
  state.counters["beats_per_query"] = static_cast<double>(beats) / (sets.size() * state.iterations());
  if (fom_ms() > 0.0) state.counters["speedup_vs_fom"] = fom_ms() * 1e-3 * beats / s;
  state.SetItemsProcessed(beats);
}

double& one_thread_beats_per_second() {
  static double rate = 0.0;
  return rate;
}

/// 1000 queries on state.range(0) threads (query_in_parallel), wall time.
void BM_emulator_threads(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const hs::Emulator e(model());
  static const auto sets = batch_points(1000);
  long beats = 0;
  double seconds = 0.0;
  for (auto _ : state) {
    hs::QueryOptions o;
    o.record = false;
    std::vector<std::string> errors;
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& r : hs::query_in_parallel(e, sets, threads, errors, o)) beats += r.beats;
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const double rate = static_cast<double>(beats) / seconds;
  if (threads == 1) one_thread_beats_per_second() = rate;
  state.counters["beats_per_second"] = rate;
  state.counters["beats_per_query"] = static_cast<double>(beats) / (sets.size() * state.iterations());
  if (one_thread_beats_per_second() > 0.0) state.counters["vs_1_thread"] = rate / one_thread_beats_per_second();
  if (fom_ms() > 0.0) state.counters["speedup_vs_fom"] = fom_ms() * 1e-3 * rate;
  state.SetItemsProcessed(beats);
}

/// N = 1, 2, 4, ... and the hardware thread count.
void thread_counts(benchmark::internal::Benchmark* b) {
  const int n = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int t = 1;
  for (; t < n; t *= 2) b->Arg(t);
  b->Arg(n);
}

void BM_emulator_batch(benchmark::State& state) { batch(state, false); }
void BM_emulator_lockstep(benchmark::State& state) { batch(state, true); }

}  // namespace

BENCHMARK(BM_lumped_fom)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_emulator_beat)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_emulator_torch)->Unit(benchmark::kMicrosecond)->MinTime(1.0);
BENCHMARK(BM_emulator_batch)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_emulator_lockstep)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_emulator_threads)->Apply(thread_counts)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();
BENCHMARK_MAIN();
