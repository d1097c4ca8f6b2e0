#include "surrogate/emulator_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/case_file.hpp"
#include "core/case_kind.hpp"
#include "core/errors.hpp"
#include "core/hemodynamic_biomarkers.hpp"
#include "core/text_format.hpp"
#include "fom/circulation/circulation_parameters.hpp"
#include "fom/circulation/time_integration.hpp"
#include "fom/lumped/lumped_driver.hpp"
#include "surrogate/emulator_loop.hpp"
#include "surrogate/latent_chamber.hpp"
#include "surrogate/query_lane.hpp"
#include "surrogate/torch_plugin.hpp"

namespace heartemu::surrogate {

Backend parse_backend(const std::string& name) {
  if (name == "eigen") return Backend::eigen;
  if (name == "torch") return Backend::torch;
  throw InputError("--backend: expected eigen or torch, got \"" + name + "\"");
}

std::unique_ptr<LatentRate> make_latent_rate(const ChamberNet& net, Backend backend) {
  if (backend == Backend::torch) {  // torch_backend.cpp, in the torch module (torch_plugin.hpp)
    using Make = LatentRate* (*)(const ChamberNet*);
    static const auto make = reinterpret_cast<Make>(torch_plugin_symbol("heartemu_torch_latent_rate"));
    return std::unique_ptr<LatentRate>(make(&net));
  }
  return std::make_unique<ExportedLatentRate>(net);
}

Emulator::Emulator(EmulatorModel model, Backend backend) : model_(std::move(model)), backend_(backend) {
  for (const auto& c : model_.chambers) {
    rates_.push_back(make_latent_rate(c, backend));
    segment_rates_.push_back(c.segment_states && backend == Backend::eigen ? std::make_unique<LaneLatentRate>(c) : nullptr);
  }
  cases_ = std::make_unique<EmulatedCaseBuilder>(model_);
}
Emulator::~Emulator() = default;
Emulator::Emulator(Emulator&&) noexcept = default;

QueryResult Emulator::query(const std::vector<std::string>& overrides, const QueryOptions& options) const {
  QueryLane lane(model_, overrides, options, cases_.get());
  run(lane);
  return lane.result();
}

void Emulator::run(QueryLane& lane) const {
  constexpr int L = LaneLatentRate::kLanes;
  std::vector<std::vector<double>> u(model_.chambers.size()), dz(model_.chambers.size());
  std::size_t widest = 0;
  for (std::size_t c = 0; c < dz.size(); ++c) {
    u[c].assign(model_.chambers[c].input_size(), 0.0);
    dz[c].assign(2 * model_.chambers[c].latent, 0.0);
    widest = std::max<std::size_t>(widest, std::max(u[c].size(), dz[c].size()));
  }
  std::vector<double> U(widest * L, 0.0), DZ(widest * L, 0.0), A(widest * L), F(widest * L);
  while (!lane.done()) {
    for (std::size_t c = 0; c < dz.size(); ++c) {
      if (!lane.uses_network(c)) {
        lane.apply_network_output(c, 0, dz[c].data());
        continue;
      }
      if (segment_rates_[c]) {  // the segments as lanes, eight at a time
        const std::size_t n = lane.instances(c);
        for (std::size_t k0 = 0; k0 < n; k0 += L) {
          const std::size_t k1 = std::min(n, k0 + L);
          for (std::size_t k = k0; k < k1; ++k) lane.network_input(c, k, &U[k - k0], L);
          segment_rates_[c]->evaluate(U.data(), DZ.data());
          gated_update_factors_lanes(model_.chambers[c], DZ.data(), model_.dt, A.data(), F.data());
          for (std::size_t k = k0; k < k1; ++k) lane.apply_latent_update(c, k, &A[k - k0], &F[k - k0], L);
        }
        continue;
      }
      for (std::size_t k = 0; k < lane.instances(c); ++k) {
        lane.network_input(c, k, u[c].data());
        rates_[c]->evaluate(u[c].data(), dz[c].data());
        lane.apply_network_output(c, k, dz[c].data());
      }
    }
    lane.circulation_step();
    lane.finish_step();
  }
}

}  // namespace heartemu::surrogate
