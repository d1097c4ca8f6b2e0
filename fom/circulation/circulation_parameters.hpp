#pragma once
/// @file circulation_parameters.hpp
/// Every parameter of a circulation case, declared once (key, unit, default, range, meaning,
/// source). Key scheme: circulation.T_HB; chambers circulation.<X>.<EA|EB|TC|TR|tC|V0>;
/// compartments circulation.<R|C|L>_<X> and circulation.R_upstream_<X>; valves
/// circulation.<V>.<R_min|R_max|L>; initial state circulation.init.<state>. Defaults are set [A]
/// of docs/models/circulation.md (Regazzoni 2022 reference class, 72 bpm, timing in seconds).

#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/case_file.hpp"
#include "core/parameter_registry.hpp"
#include "fom/circulation/network.hpp"
#include "fom/circulation/time_integration.hpp"

namespace heartemu::circulation {

struct CirculationParameters {
  std::string network = "closed_loop";
  double T_HB = 0.0;
  std::string valve_law;
  std::string integrator;
  double dt = 0.0;
  double output_dt = 0.0;
  int max_beats = 0;
  int min_beats = 0;
  double cycle_tolerance = 0.0;
  bool cycle_extrapolation = false;
  double cvode_rtol = 0.0;
  double cvode_atol = 0.0;
  double cvode_max_step = 0.0;
  std::string interface_flows;  ///< CSV of prescribed interface flows (networks with 3D interfaces)
  std::vector<NodeParameters> nodes;      ///< in description order
  std::vector<BranchParameters> branches; ///< in description order
  std::map<std::string, double> initial;  ///< by state name (V_LV, p_AR_SYS, Q_AR_SYS, ...)
};

/// Declares or reads all parameters of a network's case (see ParameterBinder). For a custom
/// network the graph keys (circulation.graph.nodes[i].name, ...) are declared too, so that the
/// resolved case holds the whole graph.
/// Chambers listed in `replaced_chambers` get no elastance keys (a ChamberModel stands in for them).
void bind_circulation_parameters(ParameterBinder& binder, const NetworkDescription& network,
                                 CirculationParameters& p,
                                 const std::set<std::string>& replaced_chambers = {});

/// Key of the `network` choice, read before the others since it decides which keys exist.
inline constexpr const char* kNetworkKey = "circulation.network";

/// Reads a block graph declared in a case (circulation.network = "custom"):
///   [[circulation.graph.nodes]]     name = "LV", type = "chamber" | "compliance" | "interface"
///   [[circulation.graph.branches]]  name = "AV", type = "valve" | "rl" | "prescribed",
///                                   from = "LV", to = "AR_SYS"
/// A compartment X of Regazzoni is a compliance node X plus an "rl" branch X. Throws InputError
/// naming the key on a missing field, a bad type, a duplicate or an unknown endpoint.
NetworkDescription network_from_case(const RawCase& raw);
/// The network a case declares: a preset, or its custom graph.
NetworkDescription network_of_case(const RawCase& raw);

/// Integration settings from the case.
IntegrationSettings integration_settings(const CirculationParameters& p);
/// Builds the network and its initial state vector (state order of Network::state_names()).
Network build_network(const NetworkDescription& description, const CirculationParameters& p,
                      std::map<std::string, std::shared_ptr<const ChamberModel>> chamber_models = {});
/// Initial state: the case's circulation.init.* values, and the models' own initial internal states.
std::vector<double> initial_state(const Network& network, const CirculationParameters& p);

}  // namespace heartemu::circulation
