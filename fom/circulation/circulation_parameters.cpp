#include "fom/circulation/circulation_parameters.hpp"

#include <algorithm>
#include <cctype>
#include <set>
#include <stdexcept>

#include "core/errors.hpp"

namespace heartemu::circulation {

namespace {

constexpr const char* kSetA = "Regazzoni 2022 set [A] (cardioemulator defaults, 72 bpm)";
constexpr double kT_A = 60.0 / 72.0;  // set [A] heart period [s]

struct ChamberDefaults {
  double EA, EB, TC_fraction, TR_fraction, tC_fraction, V0;
};

/// Set [A] chambers with timing as fractions of T_HB (models.md §2.2); converted to seconds below.
ChamberDefaults chamber_defaults(const std::string& name) {
  if (name == "LA") return {0.07, 0.09, 0.17, 0.17, 0.80, 4.0};
  if (name == "RA") return {0.06, 0.07, 0.17, 0.17, 0.80, 4.0};
  if (name == "RV") return {0.55, 0.05, 0.34, 0.17, 0.00, 10.0};
  return {2.75, 0.08, 0.34, 0.17, 0.00, 5.0};  // LV, and any further chamber
}

struct CompartmentDefaults {
  double R, C, L;
};

CompartmentDefaults compartment_defaults(const std::string& name) {
  if (name == "AR_SYS") return {0.8, 1.2, 5e-3};
  if (name == "VEN_SYS") return {0.26, 60.0, 5e-4};
  if (name == "AR_PUL") return {0.1625, 10.0, 5e-4};
  if (name == "VEN_PUL") return {0.1625, 16.0, 5e-4};
  return {0.1, 10.0, 5e-4};
}

double initial_default(const std::string& state) {
  static const std::map<std::string, double> set_a = {
      {"V_LA", 65.0},     {"V_LV", 120.0},     {"V_RA", 65.0},     {"V_RV", 145.0},
      {"p_AR_SYS", 80.0}, {"p_VEN_SYS", 30.0}, {"p_AR_PUL", 35.0}, {"p_VEN_PUL", 24.0}};
  auto it = set_a.find(state);
  return it == set_a.end() ? 0.0 : it->second;
}

/// Declares the graph keys of a custom network with the graph's own values as defaults, so that
/// validation accepts them and the resolved case reproduces the graph.
void bind_graph(ParameterBinder& b, const NetworkDescription& network) {
  const std::string g = "circulation.graph.";
  for (std::size_t i = 0; i < network.nodes.size(); ++i) {
    const std::string k = g + "nodes[" + std::to_string(i) + "].";
    std::string name = network.nodes[i].name;
    std::string type = node_kind_name(network.nodes[i].kind);
    b.bind(name, text(k + "name", name, "node name (a key prefix: letters, digits, _)"));
    b.bind(type, text(k + "type", type, "node type").one_of({"chamber", "compliance", "interface"}));
  }
  for (std::size_t j = 0; j < network.branches.size(); ++j) {
    const std::string k = g + "branches[" + std::to_string(j) + "].";
    const BranchSpec& br = network.branches[j];
    std::string name = br.name, type = branch_kind_name(br.kind), from = br.from, to = br.to;
    b.bind(name, text(k + "name", name, "branch name"));
    b.bind(type, text(k + "type", type, "branch type").one_of({"valve", "rl", "prescribed"}));
    b.bind(from, text(k + "from", from, "upstream node"));
    b.bind(to, text(k + "to", to, "downstream node"));
  }
}

}  // namespace

void bind_circulation_parameters(ParameterBinder& b, const NetworkDescription& network,
                                 CirculationParameters& p, const std::set<std::string>& replaced_chambers) {
  const std::string c = "circulation.";
  b.bind(p.network, text(kNetworkKey, "closed_loop", "network: a preset, or custom (the graph in circulation.graph)")
                        .one_of({"closed_loop", "open_loop", "custom"})
                        .from("closed_loop: Regazzoni 2022; open_loop: seed appendix A"));
  b.bind(p.T_HB, real(c + "T_HB", kT_A, "s", "heart period").positive().at_most(10.0).from(kSetA));
  b.bind(p.valve_law, text(c + "valve_law", "smooth", "valve resistance law")
                          .one_of({"smooth", "ideal"})
                          .from("smooth: arctan blend of the reference code; ideal: R_min/R_max switch"));
  b.bind(p.integrator, text(c + "integrator", "cvode", "time integrator")
                           .one_of({"cvode", "explicit_euler", "implicit_euler", "bdf2"}));
  b.bind(p.dt, real(c + "dt", 1e-4, "s", "step of the fixed-step integrators").positive().at_most(0.01));
  b.bind(p.output_dt, real(c + "output_dt", 5e-4, "s", "sampling interval of the recorded series")
                          .positive().at_most(0.05));
  b.bind(p.max_beats, integer(c + "max_beats", 100, "1", "maximum number of heartbeats").range(1, 100000));
  b.bind(p.min_beats, integer(c + "min_beats", 2, "1", "minimum number of heartbeats").range(1, 100000));
  b.bind(p.cycle_tolerance,
         real(c + "cycle_tolerance", 1e-4, "1",
              "limit-cycle test: max relative change of the state between consecutive beat starts")
             .positive().below(1.0));
  b.bind(p.cycle_extrapolation,
         flag(c + "cycle_extrapolation", false,
              "jump to the extrapolated limit cycle once the beat starts converge along one slow mode (Aitken; "
              "the limit-cycle test is unchanged; docs/models/lumped_heart.md; emulator queries do it by default)"));
  b.bind(p.cvode_rtol, real(c + "cvode.rtol", 1e-8, "1", "CVODE relative tolerance").positive().below(1.0));
  b.bind(p.cvode_atol, real(c + "cvode.atol", 1e-8, "state units", "CVODE absolute tolerance").positive());
  b.bind(p.cvode_max_step, real(c + "cvode.max_step", 2e-3, "s", "CVODE largest step (0 = no limit)")
                               .non_negative().at_most(1.0));
  bool has_interface = false;
  for (const auto& br : network.branches) has_interface |= br.kind == BranchKind::prescribed;
  if (has_interface) {
    b.bind(p.interface_flows,
           text(c + "interface_flows", "",
                "CSV file of the prescribed interface flows over one beat: column t [s] and Q_<branch> "
                "[mL/s] for each prescribed branch (open_loop: Q_AV, Q_PV, Q_VEN_SYS, Q_VEN_PUL); "
                "periodic in T_HB; path relative to the case file"));
  }
  if (network.name == "custom") bind_graph(b, network);

  p.nodes.assign(network.nodes.size(), NodeParameters{});
  p.branches.assign(network.branches.size(), BranchParameters{});
  for (std::size_t i = 0; i < network.nodes.size(); ++i) {
    const std::string& name = network.nodes[i].name;
    NodeParameters& node = p.nodes[i];
    if (network.nodes[i].kind == NodeKind::chamber && !replaced_chambers.count(name)) {
      const ChamberDefaults d = chamber_defaults(name);
      const std::string k = c + name + ".";
      b.bind(node.chamber.EA, real(k + "EA", d.EA, "mmHg/mL", name + " active elastance").non_negative().from(kSetA));
      b.bind(node.chamber.EB, real(k + "EB", d.EB, "mmHg/mL", name + " passive elastance").positive().from(kSetA));
      b.bind(node.chamber.TC, real(k + "TC", d.TC_fraction * kT_A, "s", name + " contraction duration").positive().from(kSetA));
      b.bind(node.chamber.TR, real(k + "TR", d.TR_fraction * kT_A, "s", name + " relaxation duration").positive().from(kSetA));
      b.bind(node.chamber.tC, real(k + "tC", d.tC_fraction * kT_A, "s", name + " contraction onset").non_negative().from(kSetA));
      b.bind(node.chamber.V0, real(k + "V0", d.V0, "mL", name + " unstressed volume").from(kSetA));
    } else if (network.nodes[i].kind == NodeKind::compliance) {
      const CompartmentDefaults d = compartment_defaults(name);
      b.bind(node.C, real(c + "C_" + name, d.C, "mL/mmHg", name + " compliance").positive().from(kSetA));
      b.bind(node.R_upstream,
             real(c + "R_upstream_" + name, 0.0, "mmHg s/mL",
                  "resistance in series with every branch entering " + name)
                 .non_negative()
                 .from("seed appendix B (R_upstream); 0 in Regazzoni 2022"));
    }
  }
  for (std::size_t j = 0; j < network.branches.size(); ++j) {
    const BranchSpec& spec = network.branches[j];
    BranchParameters& br = p.branches[j];
    if (spec.kind == BranchKind::valve) {
      const std::string k = c + spec.name + ".";
      b.bind(br.valve.R_min, real(k + "R_min", 0.0075, "mmHg s/mL", spec.name + " open resistance").positive().from(kSetA));
      b.bind(br.valve.R_max, real(k + "R_max", 75006.2, "mmHg s/mL", spec.name + " closed resistance").positive().from(kSetA));
      b.bind(br.L, real(k + "L", 0.0, "mmHg s^2/mL", spec.name + " inertance (0 = none)")
                       .non_negative().from("seed appendix B (L_AV, L_PV); 0 in Regazzoni 2022"));
    } else if (spec.kind == BranchKind::resistor_inductor ||
               (spec.kind == BranchKind::prescribed && spec.has_resistance)) {
      const CompartmentDefaults d = compartment_defaults(spec.name);
      b.bind(br.R, real(c + "R_" + spec.name, d.R, "mmHg s/mL", spec.name + " resistance").positive().from(kSetA));
      b.bind(br.L, real(c + "L_" + spec.name, d.L, "mmHg s^2/mL", spec.name + " inertance").non_negative().from(kSetA));
    }
  }
  // Initial state: one key per state the network can have (valve flows only matter with L > 0).
  auto bind_initial = [&](const std::string& state, const std::string& unit, const std::string& meaning) {
    double& target = p.initial[state];
    b.bind(target, real(c + "init." + state, initial_default(state), unit, meaning).from(kSetA));
  };
  for (const auto& node : network.nodes) {
    if (node.kind == NodeKind::chamber) bind_initial("V_" + node.name, "mL", "initial " + node.name + " volume");
  }
  for (const auto& node : network.nodes) {
    if (node.kind == NodeKind::compliance) bind_initial("p_" + node.name, "mmHg", "initial " + node.name + " pressure");
  }
  for (const auto& br : network.branches) {
    if (br.kind == BranchKind::resistor_inductor) bind_initial("Q_" + br.name, "mL/s", "initial " + br.name + " flow");
  }
  for (const auto& br : network.branches) {
    if (br.kind == BranchKind::valve) {
      bind_initial("Q_" + br.name, "mL/s", "initial " + br.name + " flow (used only when L > 0)");
    }
  }
}

IntegrationSettings integration_settings(const CirculationParameters& p) {
  IntegrationSettings s;
  s.integrator = parse_integrator(p.integrator);
  s.dt = p.dt;
  s.output_dt = p.output_dt;
  s.max_beats = p.max_beats;
  s.min_beats = p.min_beats;
  s.cycle_tolerance = p.cycle_tolerance;
  s.extrapolate_limit_cycle = p.cycle_extrapolation;
  s.cvode.relative_tolerance = p.cvode_rtol;
  s.cvode.absolute_tolerance = p.cvode_atol;
  s.cvode.max_step = p.cvode_max_step;
  return s;
}

Network build_network(const NetworkDescription& description, const CirculationParameters& p,
                      std::map<std::string, std::shared_ptr<const ChamberModel>> chamber_models) {
  return Network(description, p.nodes, p.branches, p.T_HB,
                 p.valve_law == "ideal" ? ValveLaw::ideal : ValveLaw::smooth, std::move(chamber_models));
}

std::vector<double> initial_state(const Network& network, const CirculationParameters& p) {
  std::vector<double> y(network.n_states(), 0.0);
  network.initial_model_states(y.data());
  const auto& names = network.state_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    auto it = p.initial.find(names[i]);
    if (it != p.initial.end()) {
      y[i] = it->second;
    } else if (names[i].find('.') == std::string::npos) {
      throw std::logic_error("no initial value for state " + names[i]);
    }
  }
  return y;
}

}  // namespace heartemu::circulation

namespace heartemu::circulation {

namespace {

bool valid_block_name(const std::string& name) {
  if (name.empty() || !std::isalpha(static_cast<unsigned char>(name[0]))) return false;
  for (char ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_') return false;
  }
  return true;
}

}  // namespace

NetworkDescription network_from_case(const RawCase& raw) {
  NetworkDescription d;
  d.name = "custom";
  d.description = "block graph declared in " + raw.label();
  auto where = [&](const std::string& key) {
    const CaseEntry* e = raw.find(key);
    return e ? e->origin.where : raw.label();
  };
  auto required = [&](const std::string& key) {
    const std::string value = raw.text_or(key, "");
    if (value.empty()) throw InputError(where(key) + ": " + key + ": missing (a non-empty string is required)");
    return value;
  };
  std::set<std::string> node_names;
  for (int i = 0; raw.find("circulation.graph.nodes[" + std::to_string(i) + "].name") ||
                  raw.find("circulation.graph.nodes[" + std::to_string(i) + "].type");
       ++i) {
    const std::string k = "circulation.graph.nodes[" + std::to_string(i) + "].";
    const std::string name = required(k + "name");
    const std::string type = required(k + "type");
    if (!valid_block_name(name)) throw InputError(where(k + "name") + ": " + k + "name: \"" + name + "\" is not a valid block name (letters, digits, _)");
    if (!node_names.insert(name).second) throw InputError(where(k + "name") + ": " + k + "name: duplicate node \"" + name + "\"");
    NodeKind kind;
    if (type == "chamber") kind = NodeKind::chamber;
    else if (type == "compliance") kind = NodeKind::compliance;
    else if (type == "interface") kind = NodeKind::interface;
    else throw InputError(where(k + "type") + ": " + k + "type: \"" + type + "\" is not one of: chamber compliance interface");
    d.nodes.push_back({name, kind});
  }
  if (d.nodes.empty()) {
    throw InputError(raw.label() + ": circulation.network = \"custom\" needs [[circulation.graph.nodes]] entries");
  }
  std::set<std::string> branch_names;
  for (int j = 0; raw.find("circulation.graph.branches[" + std::to_string(j) + "].name") ||
                  raw.find("circulation.graph.branches[" + std::to_string(j) + "].type");
       ++j) {
    const std::string k = "circulation.graph.branches[" + std::to_string(j) + "].";
    BranchSpec br;
    br.name = required(k + "name");
    const std::string type = required(k + "type");
    br.from = required(k + "from");
    br.to = required(k + "to");
    if (!valid_block_name(br.name)) throw InputError(where(k + "name") + ": " + k + "name: \"" + br.name + "\" is not a valid block name");
    if (!branch_names.insert(br.name).second) throw InputError(where(k + "name") + ": " + k + "name: duplicate branch \"" + br.name + "\"");
    if (type == "valve") br.kind = BranchKind::valve;
    else if (type == "rl") br.kind = BranchKind::resistor_inductor;
    else if (type == "prescribed") br.kind = BranchKind::prescribed;
    else throw InputError(where(k + "type") + ": " + k + "type: \"" + type + "\" is not one of: valve rl prescribed");
    for (const auto* end : {&br.from, &br.to}) {
      if (!node_names.count(*end)) {
        throw InputError(where(k + (end == &br.from ? "from" : "to")) + ": " + k + (end == &br.from ? "from" : "to") +
                         ": unknown node \"" + *end + "\"");
      }
    }
    // A prescribed branch out of a compliance into an interface carries R and L (venous inlets);
    // one from an interface into a compliance sees only that compliance's R_upstream (outlets).
    br.has_resistance = br.kind != BranchKind::prescribed ||
                        std::find_if(d.nodes.begin(), d.nodes.end(), [&](const NodeSpec& n) {
                          return n.name == br.to && n.kind == NodeKind::interface;
                        }) != d.nodes.end();
    d.branches.push_back(br);
  }
  return d;
}

NetworkDescription network_of_case(const RawCase& raw) {
  const std::string name = raw.text_or(kNetworkKey, "closed_loop");
  if (name == "custom") return network_from_case(raw);
  try {
    return network_preset(name);
  } catch (const InputError& e) {
    const CaseEntry* entry = raw.find(kNetworkKey);
    throw InputError((entry ? entry->origin.where : raw.label()) + ": " + kNetworkKey + ": " + e.what());
  }
}

}  // namespace heartemu::circulation
