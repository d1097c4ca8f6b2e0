#include "training/train/permissivity_sensitivity.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "core/text_format.hpp"
#include "surrogate/emulator_setup.hpp"

namespace heartemu::training {

std::vector<double> window_means(const std::vector<double>& values, int windows) {
  const int steps = static_cast<int>(values.size());
  std::vector<double> mean(static_cast<std::size_t>(windows), 0.0), count(static_cast<std::size_t>(windows), 0.0);
  for (int k = 0; k < steps; ++k) {
    const std::size_t j = static_cast<std::size_t>(sensitivity_window(k, steps, windows));
    mean[j] += values[static_cast<std::size_t>(k)];
    count[j] += 1.0;
  }
  for (std::size_t j = 0; j < mean.size(); ++j) mean[j] /= std::max(count[j], 1.0);
  return mean;
}

std::vector<std::string> sensitivity_overrides(const std::vector<std::string>& overrides, const SensitivityOptions& options) {
  std::vector<std::string> ov = overrides;
  ov.push_back("circulation.cycle_tolerance=" + format_number(options.cycle_tolerance));
  ov.push_back("circulation.max_beats=" + std::to_string(options.max_beats));
  return ov;
}

surrogate::QueryResult perturbed_oracle_query(const surrogate::Emulator& emulator, const std::vector<std::string>& overrides,
                                              RuPermissivityOracle& oracle, int steps,
                                              const std::function<double(std::size_t c, int k)>& added,
                                              const std::vector<double>& initial) {
  const double dt = emulator.model().dt;
  surrogate::QueryOptions o;
  o.initial_state = initial;
  o.prescribed_permissivity = [&](std::size_t c, double t, double lambda) {
    const double P = oracle(c, t, lambda);
    if (t == 0.0) return P;
    return std::clamp(P + added(c, static_cast<int>(std::lround(t / dt) % steps)), 0.0, 1.0);
  };
  return emulator.query(overrides, o);
}

surrogate::QueryResult perturbed_oracle_query(const surrogate::Emulator& emulator, const std::vector<std::string>& overrides,
                                              RuPermissivityOracle& oracle, int chamber, int steps,
                                              const std::function<double(int k)>& added, const std::vector<double>& initial) {
  return perturbed_oracle_query(
      emulator, overrides, oracle, steps,
      [&](std::size_t c, int k) { return static_cast<int>(c) == chamber ? added(k) : 0.0; }, initial);
}

PermissivitySensitivity permissivity_sensitivity(const surrogate::Emulator& emulator,
                                                 const std::vector<std::string>& overrides,
                                                 const SensitivityOptions& options,
                                                 const std::vector<std::vector<double>>& base) {
  const auto start = std::chrono::steady_clock::now();
  const surrogate::EmulatorModel& model = emulator.model();
  const std::vector<std::string> ov = sensitivity_overrides(overrides, options);
  const surrogate::EmulatedCase ec = surrogate::emulated_case(model, ov);
  const double dt = model.dt;
  const int steps = static_cast<int>(std::lround(ec.setup.circulation.T_HB / dt));
  std::vector<std::size_t> chamber_index;
  for (const auto& name : options.chambers) chamber_index.push_back(model.chamber_index(name));
  for (const auto& b : base) {
    if (!b.empty() && b.size() != static_cast<std::size_t>(steps)) {
      throw std::invalid_argument("permissivity_sensitivity: a base error needs one value per step of the beat");
    }
  }
  // One run of the oracle with the base error, P̄ of `chamber` raised by `added` in `window` (chamber −1: none).
  auto run = [&](RuPermissivityOracle& oracle, int chamber, int window, double added, const std::vector<double>& initial) {
    return perturbed_oracle_query(
        emulator, ov, oracle, steps,
        [&](std::size_t c, int k) {
          const double b = c < base.size() && !base[c].empty() ? base[c][static_cast<std::size_t>(k)] : 0.0;
          return b + (static_cast<int>(c) == chamber && sensitivity_window(k, steps, options.windows) == window ? added : 0.0);
        },
        initial);
  };
  PermissivitySensitivity out;
  RuPermissivityOracle cold(ec, dt);
  const surrogate::QueryResult first = run(cold, -1, -1, 0.0, {});
  out.base_beats = first.beats;
  if (!first.converged) return out;
  // The reference continues from the limit cycle as the perturbed runs do (same restart of the scheme).
  RuPermissivityOracle reference_oracle = cold;
  const surrogate::QueryResult reference = run(reference_oracle, -1, -1, 0.0, first.final_state);
  const std::size_t nb = options.biomarkers.size(), J = static_cast<std::size_t>(options.windows);
  out.g.assign(chamber_index.size() * nb * J, 0.0);
  for (std::size_t ci = 0; ci < chamber_index.size(); ++ci) {
    for (std::size_t j = 0; j < J; ++j) {
      RuPermissivityOracle oracle = cold;
      const surrogate::QueryResult r = run(oracle, static_cast<int>(chamber_index[ci]), static_cast<int>(j), options.step,
                                           first.final_state);
      for (std::size_t b = 0; b < nb; ++b) {
        const double b0 = reference.biomarkers.at(options.biomarkers[b]);
        out.g[(ci * nb + b) * J + j] = (r.biomarkers.at(options.biomarkers[b]) - b0) / (options.step * b0);
      }
    }
  }
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace heartemu::training
