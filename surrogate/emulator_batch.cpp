// Emulator::query_batch: eight queries in lockstep (emulator_run.hpp). Each lane is a QueryLane (the
// per-query set-up, tables and beat bookkeeping of the scalar query); per step the lanes' networks
// run as one small matrix product per layer (LaneLatentRate) and their circulation steps as one
// SIMD Newton (EmulatorLoopBatch); a lane whose Newton fails takes the step with FixedStepper, as
// the scalar query does. A query whose network does not qualify for the dedicated stepper, or whose
// layout differs from the batch's, runs alone.
#include <algorithm>
#include <memory>

#include "core/errors.hpp"
#include "surrogate/emulator_loop_batch.hpp"
#include "surrogate/emulator_run.hpp"
#include "surrogate/query_lane.hpp"

namespace heartemu::surrogate {

std::vector<QueryResult> Emulator::query_batch(const std::vector<std::vector<std::string>>& overrides,
                                               const QueryOptions& options, bool warm_start,
                                               std::vector<std::string>& errors) const {
  constexpr int L = EmulatorLoopBatch::kLanes;
  static_assert(L == LaneLatentRate::kLanes, "one lane count for the networks and the loop step");
  const std::size_t count = overrides.size(), nc = model_.chambers.size();
  std::vector<QueryResult> results(count);
  errors.assign(count, "");
  if (options.prescribed_permissivity || options.generic_stepper) {
    QueryOptions o = options;
    for (std::size_t i = 0; i < count; ++i) {
      try {
        results[i] = query(overrides[i], o);
        if (warm_start) o.initial_state = results[i].final_state;
      } catch (const SolverError& e) {
        errors[i] = e.what();
      }
    }
    return results;
  }
  std::vector<LaneLatentRate> networks;
  std::size_t widest = 0;
  for (const auto& net : model_.chambers) {
    networks.emplace_back(net);
    widest = std::max<std::size_t>(widest, std::max(net.input_size(), 2 * net.latent));
  }
  std::unique_ptr<QueryLane> lanes[L];
  std::size_t index[L] = {};
  std::vector<double> warm[L];  // the final state of the lane's last query
  std::unique_ptr<EmulatorLoopBatch> batch;
  std::size_t next = 0;

  // The next query into lane l (none left: the lane stays empty). Queries that cannot join the
  // batch run alone on the way.
  auto fill = [&](int l) {
    while (next < count) {
      const std::size_t i = next++;
      QueryOptions o = options;
      if (warm_start && !warm[l].empty()) o.initial_state = warm[l];
      try {
        std::unique_ptr<QueryLane> lane;
        try {
          lane = std::make_unique<QueryLane>(model_, overrides[i], o, cases_.get());
        } catch (const InputError&) {
          if (o.initial_state.empty()) throw;
          o.initial_state.clear();  // (another circulation layout: the warm state does not fit) cold
          lane = std::make_unique<QueryLane>(model_, overrides[i], o, cases_.get());
        }
        if (!lane->done() && lane->loop()) {
          if (!batch) batch = std::make_unique<EmulatorLoopBatch>(*lane->loop());
          if (batch->compatible(*lane->loop())) {
            batch->load(l, *lane->loop());
            lanes[l] = std::move(lane);
            index[l] = i;
            return;
          }
        }
        run(*lane);
        results[i] = lane->result();
      } catch (const SolverError& e) {
        errors[i] = e.what();
      }
    }
  };
  for (int l = 0; l < L; ++l) fill(l);

  std::vector<double> U(widest * L, 0.0), DZ(widest * L, 0.0), A(widest * L), F(widest * L), lambda(nc * L);
  EmulatorLoopStepper* steppers[L];
  std::vector<double>* states[L];
  bool active[L], ok[L];
  for (;;) {
    bool any = false;
    for (int l = 0; l < L; ++l) any = any || lanes[l];
    if (!any) break;
    // 1. The latent states of every lane, one chamber network at a time.
    // (With ChamberNet::segment_states one pass per wall segment; a lane with fewer segments sits
    // the extra passes out.)
    for (std::size_t c = 0; c < nc; ++c) {
      const ChamberNet& net = model_.chambers[c];
      std::size_t passes = 0;
      for (int l = 0; l < L; ++l) {
        if (lanes[l]) passes = std::max(passes, lanes[l]->instances(c));
      }
      for (std::size_t k = 0; k < passes; ++k) {
        for (int l = 0; l < L; ++l) {
          if (lanes[l] && k < lanes[l]->instances(c)) lanes[l]->network_input(c, k, &U[l], L);
        }
        networks[c].evaluate(U.data(), DZ.data());
        gated_update_factors_lanes(net, DZ.data(), model_.dt, A.data(), F.data());
        for (int l = 0; l < L; ++l) {
          if (lanes[l] && k < lanes[l]->instances(c)) lanes[l]->apply_latent_update(c, k, &A[l], &F[l], L);
        }
      }
    }
    // 2. The circulation steps.
    for (int l = 0; l < L; ++l) {
      active[l] = lanes[l] != nullptr;
      steppers[l] = active[l] ? lanes[l]->loop() : nullptr;
      states[l] = active[l] ? &lanes[l]->state() : nullptr;
      if (active[l]) lanes[l]->save_state();
    }
    batch->step(model_.dt, steppers, states, active, ok, lambda.data());
    // 3. Each lane's bookkeeping; a finished lane takes the next query.
    for (int l = 0; l < L; ++l) {
      if (!lanes[l]) continue;
      try {
        if (ok[l]) {
          lanes[l]->accept_batch_step(&lambda[l * nc]);
        } else {
          lanes[l]->fallback_step();
        }
        lanes[l]->finish_step();
        if (!lanes[l]->done()) continue;
        results[index[l]] = lanes[l]->result();
        warm[l] = results[index[l]].final_state;
      } catch (const SolverError& e) {
        errors[index[l]] = e.what();
      }
      lanes[l].reset();
      fill(l);
    }
  }
  return results;
}

}  // namespace heartemu::surrogate
