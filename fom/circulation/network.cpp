#include "fom/circulation/network.hpp"

#include <stdexcept>

#include "core/errors.hpp"

namespace heartemu::circulation {

NetworkDescription closed_loop_description() {
  NetworkDescription d;
  d.name = "closed_loop";
  d.description =
      "Regazzoni et al. 2022 closed loop: four elastance chambers, four valves, systemic and "
      "pulmonary arterial and venous RLC compartments";
  for (const char* chamber : {"LA", "LV", "RA", "RV"}) d.nodes.push_back({chamber, NodeKind::chamber});
  for (const char* c : {"AR_SYS", "VEN_SYS", "AR_PUL", "VEN_PUL"}) {
    d.nodes.push_back({c, NodeKind::compliance});
  }
  d.branches = {
      {"MV", BranchKind::valve, "LA", "LV"},
      {"AV", BranchKind::valve, "LV", "AR_SYS"},
      {"TV", BranchKind::valve, "RA", "RV"},
      {"PV", BranchKind::valve, "RV", "AR_PUL"},
      {"AR_SYS", BranchKind::resistor_inductor, "AR_SYS", "VEN_SYS"},
      {"VEN_SYS", BranchKind::resistor_inductor, "VEN_SYS", "RA"},
      {"AR_PUL", BranchKind::resistor_inductor, "AR_PUL", "VEN_PUL"},
      {"VEN_PUL", BranchKind::resistor_inductor, "VEN_PUL", "LA"},
  };
  return d;
}

NetworkDescription open_loop_description() {
  NetworkDescription d;
  d.name = "open_loop";
  d.description =
      "Zingaro et al. (seed) appendix A open loop: the chambers and valves are 3D; the 0D part is "
      "the arterial and venous RLC compartments, fed by the 3D outlet flows Q_AV, Q_PV and "
      "draining into the 3D inlets with the flows Q_VEN_SYS, Q_VEN_PUL";
  for (const char* c : {"AR_SYS", "VEN_SYS", "AR_PUL", "VEN_PUL"}) {
    d.nodes.push_back({c, NodeKind::compliance});
  }
  for (const char* i : {"LH_in", "LH_out", "RH_in", "RH_out"}) {
    d.nodes.push_back({i, NodeKind::interface});
  }
  d.branches = {
      {"AV", BranchKind::prescribed, "LH_out", "AR_SYS", false},
      {"PV", BranchKind::prescribed, "RH_out", "AR_PUL", false},
      {"AR_SYS", BranchKind::resistor_inductor, "AR_SYS", "VEN_SYS"},
      {"VEN_SYS", BranchKind::prescribed, "VEN_SYS", "RH_in", true},
      {"AR_PUL", BranchKind::resistor_inductor, "AR_PUL", "VEN_PUL"},
      {"VEN_PUL", BranchKind::prescribed, "VEN_PUL", "LH_in", true},
  };
  return d;
}

std::string node_kind_name(NodeKind kind) {
  switch (kind) {
    case NodeKind::chamber: return "chamber";
    case NodeKind::compliance: return "compliance";
    case NodeKind::interface: return "interface";
  }
  return "?";
}

std::string branch_kind_name(BranchKind kind) {
  switch (kind) {
    case BranchKind::valve: return "valve";
    case BranchKind::resistor_inductor: return "rl";
    case BranchKind::prescribed: return "prescribed";
  }
  return "?";
}

std::vector<std::string> network_preset_names() { return {"closed_loop", "open_loop"}; }

NetworkDescription network_preset(const std::string& name) {
  if (name == "closed_loop") return closed_loop_description();
  if (name == "open_loop") return open_loop_description();
  throw InputError("unknown circulation network \"" + name + "\" (presets: closed_loop, open_loop)");
}

Network::Network(NetworkDescription description, std::vector<NodeParameters> nodes,
                 std::vector<BranchParameters> branches, double T_HB, ValveLaw valve_law,
                 std::map<std::string, std::shared_ptr<const ChamberModel>> chamber_models)
    : description_(std::move(description)), T_HB_(T_HB), valve_law_(valve_law) {
  if (nodes.size() != description_.nodes.size() || branches.size() != description_.branches.size()) {
    throw std::invalid_argument("Network: parameter count does not match the description");
  }
  // Node states first (chambers, then compliances, in description order), then branch states.
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    NodeData data;
    data.kind = description_.nodes[i].kind;
    data.parameters = nodes[i];
    nodes_.push_back(std::move(data));
  }
  for (auto kind : {NodeKind::chamber, NodeKind::compliance}) {
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      if (nodes_[i].kind != kind) continue;
      nodes_[i].state = static_cast<int>(state_names_.size());
      state_names_.push_back((kind == NodeKind::chamber ? "V_" : "p_") + description_.nodes[i].name);
      if (kind == NodeKind::compliance && !(nodes[i].C > 0.0)) {
        throw std::invalid_argument("compliance " + description_.nodes[i].name + " needs C > 0");
      }
    }
  }
  for (std::size_t b = 0; b < branches.size(); ++b) {
    const BranchSpec& spec = description_.branches[b];
    BranchData data{spec.kind, branches[b], node_index(spec.from), node_index(spec.to), -1, -1};
    if (data.from < 0 || data.to < 0) {
      throw std::invalid_argument("branch " + spec.name + " joins an unknown node (" + spec.from +
                                  " -> " + spec.to + ")");
    }
    const bool touches_interface = nodes_[data.from].kind == NodeKind::interface ||
                                   nodes_[data.to].kind == NodeKind::interface;
    if (touches_interface != (spec.kind == BranchKind::prescribed)) {
      throw std::invalid_argument("branch " + spec.name +
                                  ": exactly the branches that touch a 3D interface are prescribed");
    }
    if (nodes_[data.from].kind == NodeKind::interface && nodes_[data.to].kind == NodeKind::interface) {
      throw std::invalid_argument("branch " + spec.name + " joins two interfaces");
    }
    branches_.push_back(data);
  }
  for (std::size_t b = 0; b < branches_.size(); ++b) {
    BranchData& data = branches_[b];
    const bool inertial = data.kind == BranchKind::resistor_inductor ||
                          (data.kind == BranchKind::valve && data.parameters.L > 0.0);
    if (data.kind == BranchKind::resistor_inductor && !(data.parameters.L > 0.0) &&
        !(data.parameters.R > 0.0)) {
      throw std::invalid_argument("branch " + description_.branches[b].name + " needs R > 0 or L > 0");
    }
    if (inertial && data.parameters.L > 0.0) {
      data.state = static_cast<int>(state_names_.size());
      state_names_.push_back("Q_" + description_.branches[b].name);
    }
    if (data.kind == BranchKind::prescribed) {
      data.prescribed_slot = static_cast<int>(prescribed_.size());
      prescribed_.push_back(static_cast<int>(b));
    }
  }
  for (auto& [name, model] : chamber_models) {
    const int i = node_index(name);
    if (i < 0 || nodes_[i].kind != NodeKind::chamber) {
      throw std::invalid_argument("chamber model for " + name + ", which is not a chamber of the network");
    }
    if (!model) throw std::invalid_argument("null chamber model for " + name);
    nodes_[i].model = model;
    nodes_[i].model_offset = static_cast<int>(state_names_.size());
    nodes_[i].model_outputs = model->output_names().size();
    for (const auto& s : model->state_names()) state_names_.push_back(name + "." + s);
  }
}

void Network::initial_model_states(double* y) const {
  for (const NodeData& node : nodes_) {
    if (node.model) node.model->initial_state(y + node.model_offset);
  }
}

std::vector<std::string> Network::model_output_names() const {
  std::vector<std::string> names;
  for (const NodeData& node : nodes_) {
    if (!node.model) continue;
    for (const auto& n : node.model->output_names()) names.push_back(n);
  }
  return names;
}

void Network::model_outputs(double t, const double* y, double* values) const {
  for (const NodeData& node : nodes_) {
    if (!node.model) continue;
    node.model->outputs(t, y[node.state], y + node.model_offset, values);
    values += node.model_outputs;
  }
}

int Network::node_index(const std::string& name) const {
  for (std::size_t i = 0; i < description_.nodes.size(); ++i) {
    if (description_.nodes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int Network::branch_index(const std::string& name) const {
  for (std::size_t i = 0; i < description_.branches.size(); ++i) {
    if (description_.branches[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int Network::state_index(const std::string& name) const {
  for (std::size_t i = 0; i < state_names_.size(); ++i) {
    if (state_names_[i] == name) return static_cast<int>(i);
  }
  return -1;
}

void Network::branch_flows(double t, const double* y, const std::vector<double>& pressure,
                           std::vector<double>& flow, std::vector<double>& flow_rate) const {
  double prescribed_Q[16];
  double prescribed_dQdt[16];
  if (!prescribed_.empty()) {
    if (!prescribed_flows_) throw std::logic_error("Network: prescribed flows not set");
    if (prescribed_.size() > 16) throw std::logic_error("Network: too many prescribed branches");
    prescribed_flows_(t, prescribed_Q, prescribed_dQdt);
  }
  for (std::size_t b = 0; b < branches_.size(); ++b) {
    const BranchData& br = branches_[b];
    const double R_series = nodes_[br.to].kind == NodeKind::compliance ? nodes_[br.to].parameters.R_upstream : 0.0;
    switch (br.kind) {
      case BranchKind::prescribed:
        flow[b] = prescribed_Q[br.prescribed_slot];
        flow_rate[b] = prescribed_dQdt[br.prescribed_slot];
        break;
      case BranchKind::resistor_inductor: {
        const double dp = pressure[br.from] - pressure[br.to];
        if (br.state >= 0) {
          flow[b] = y[br.state];
          flow_rate[b] = (dp - (br.parameters.R + R_series) * flow[b]) / br.parameters.L;
        } else {
          flow[b] = dp / (br.parameters.R + R_series);
          flow_rate[b] = 0.0;
        }
        break;
      }
      case BranchKind::valve: {
        const double dp = pressure[br.from] - pressure[br.to];
        const double R = valve_resistance(br.parameters.valve, valve_law_, dp) + R_series;
        if (br.state >= 0) {
          flow[b] = y[br.state];
          flow_rate[b] = (dp - R * flow[b]) / br.parameters.L;
        } else {
          flow[b] = dp / R;
          flow_rate[b] = 0.0;
        }
        break;
      }
    }
  }
}

void Network::evaluate(double t, const double* y, Evaluation& out) const {
  const std::size_t n_nodes = nodes_.size();
  out.node_pressure.assign(n_nodes, 0.0);
  out.node_volume.assign(n_nodes, 0.0);
  out.branch_flow.assign(branches_.size(), 0.0);
  out.branch_flow_rate.assign(branches_.size(), 0.0);
  for (std::size_t i = 0; i < n_nodes; ++i) {
    const NodeData& node = nodes_[i];
    if (node.kind == NodeKind::chamber) {
      const double V = y[node.state];
      out.node_volume[i] = V;
      out.node_pressure[i] = node.model ? node.model->pressure(t, V, y + node.model_offset)
                                        : chamber_pressure(node.parameters.chamber, t, T_HB_, V);
    } else if (node.kind == NodeKind::compliance) {
      out.node_pressure[i] = y[node.state];
      out.node_volume[i] = node.parameters.C * y[node.state];
    }
  }
  branch_flows(t, y, out.node_pressure, out.branch_flow, out.branch_flow_rate);
  // Interface pressures follow from the prescribed branch that reaches them (appendix A).
  for (int b : prescribed_) {
    const BranchData& br = branches_[b];
    const double Q = out.branch_flow[b];
    const double dQdt = out.branch_flow_rate[b];
    if (nodes_[br.to].kind == NodeKind::interface) {
      out.node_pressure[br.to] = out.node_pressure[br.from] - br.parameters.R * Q - br.parameters.L * dQdt;
    } else {
      const double R_series = nodes_[br.to].parameters.R_upstream;
      out.node_pressure[br.from] =
          out.node_pressure[br.to] + (br.parameters.R + R_series) * Q + br.parameters.L * dQdt;
    }
  }
}

void Network::rhs(double t, const double* y, double* dydt) const {
  evaluate(t, y, scratch_);
  for (std::size_t i = 0; i < n_states(); ++i) dydt[i] = 0.0;
  for (std::size_t b = 0; b < branches_.size(); ++b) {
    const BranchData& br = branches_[b];
    const double Q = scratch_.branch_flow[b];
    const NodeData& from = nodes_[br.from];
    const NodeData& to = nodes_[br.to];
    if (from.state >= 0) dydt[from.state] -= from.kind == NodeKind::compliance ? Q / from.parameters.C : Q;
    if (to.state >= 0) dydt[to.state] += to.kind == NodeKind::compliance ? Q / to.parameters.C : Q;
    if (br.state >= 0) dydt[br.state] = scratch_.branch_flow_rate[b];
  }
  // Chamber models last: they may use dV/dt.
  for (const NodeData& node : nodes_) {
    if (!node.model) continue;
    node.model->rhs(t, y[node.state], dydt[node.state], y + node.model_offset, dydt + node.model_offset);
  }
}

double Network::total_volume(const double* y) const {
  double V = 0.0;
  for (const NodeData& node : nodes_) {
    if (node.kind == NodeKind::chamber) V += y[node.state];
    if (node.kind == NodeKind::compliance) V += node.parameters.C * y[node.state];
  }
  return V;
}

}  // namespace heartemu::circulation
