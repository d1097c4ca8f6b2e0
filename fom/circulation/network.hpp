#pragma once
/// @file network.hpp
/// A 0D circulation network assembled from blocks: capacitive nodes (elastance chambers,
/// compliances, 3D interfaces) joined by branches (valves, R-L branches, prescribed 3D flows).
/// Regazzoni's "RLC compartment" X is a compliance node X followed by an R-L branch X.
///
/// States, in this order: one per chamber (V_X [mL]), one per compliance (p_X [mmHg]), one per
/// inertial branch (Q_X [mL/s]: an R-L branch, or a valve with L > 0). Interface nodes carry no
/// state: the flow of the branch that joins them to the network is prescribed by the 3D model, and
/// their pressure is an output (seed paper, appendix A):
///   branch node -> interface:  p_interface = p_node - R Q - L dQ/dt
///   branch interface -> node:  p_interface = p_node + (R + R_upstream(node)) Q + L dQ/dt
/// R_upstream of a compliance node is a resistance in series with every branch entering it
/// (the seed's R_upstream between the semilunar valves and the arterial compliances).

#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "fom/circulation/blocks.hpp"

namespace heartemu::circulation {

enum class NodeKind { chamber, compliance, interface };
enum class BranchKind { valve, resistor_inductor, prescribed };

struct NodeSpec {
  std::string name;
  NodeKind kind;
};

struct BranchSpec {
  std::string name;
  BranchKind kind;
  std::string from;
  std::string to;
  bool has_resistance = true;  ///< prescribed branches: whether R_X and L_X are declared
};

/// The graph of a network, without parameter values.
struct NetworkDescription {
  std::string name;
  std::string description;
  std::vector<NodeSpec> nodes;
  std::vector<BranchSpec> branches;
};

/// Regazzoni 2022 closed loop: LA, LV, RA, RV; valves MV AV TV PV; compartments AR_SYS, VEN_SYS,
/// AR_PUL, VEN_PUL (12 states when the valves have no inertance).
NetworkDescription closed_loop_description();
/// Seed paper appendix A open loop for 3D CFD: compartments AR_SYS, VEN_SYS, AR_PUL, VEN_PUL;
/// interfaces LH_in, LH_out, RH_in, RH_out; prescribed flows Q_AV, Q_PV, Q_VEN_SYS, Q_VEN_PUL.
NetworkDescription open_loop_description();
std::string node_kind_name(NodeKind kind);      ///< "chamber", "compliance", "interface"
std::string branch_kind_name(BranchKind kind);  ///< "valve", "rl", "prescribed"
/// The preset of that name ("closed_loop", "open_loop"); InputError otherwise.
NetworkDescription network_preset(const std::string& name);
std::vector<std::string> network_preset_names();

struct NodeParameters {
  ElastanceChamberParameters chamber;  ///< chamber nodes
  double C = 0.0;                      ///< compliance nodes [mL/mmHg]
  double R_upstream = 0.0;             ///< compliance nodes [mmHg s/mL]
};

struct BranchParameters {
  ValveParameters valve;  ///< valve branches
  double R = 0.0;         ///< R-L and prescribed branches [mmHg s/mL]
  double L = 0.0;         ///< inertance [mmHg s^2/mL]; valves: 0 = no inertance
};

/// A chamber whose pressure comes from a model with internal states instead of an elastance (the
/// lumped RDQ20 heart, an emulator). The network evaluates, in order: p = pressure(t, V, x) for every
/// chamber, the branch flows, dV/dt = Q_in - Q_out, and then dx/dt = rhs(t, V, dV/dt, x), so a model
/// may use the volume rate (fibre shortening velocity) without an algebraic loop.
class ChamberModel {
 public:
  virtual ~ChamberModel() = default;
  /// Names of the internal states (the network prefixes them with "<chamber>.").
  virtual std::vector<std::string> state_names() const = 0;
  virtual void initial_state(double* x) const = 0;
  /// Cavity pressure [mmHg] at time t [s], volume V [mL], internal state x.
  virtual double pressure(double t, double V, const double* x) const = 0;
  /// dx/dt at time t, volume V [mL], volume rate dVdt [mL/s], internal state x.
  virtual void rhs(double t, double V, double dVdt, const double* x, double* dxdt) const = 0;
  /// Extra series written per sample (e.g. "Ta_LV" [kPa]); names are used as column names.
  virtual std::vector<std::string> output_names() const { return {}; }
  virtual void outputs(double /*t*/, double /*V*/, const double* /*x*/, double* /*values*/) const {}
};

/// Prescribed flows of the interface branches at time t: Q [mL/s] and dQ/dt [mL/s^2], in the order
/// of Network::prescribed_branches().
using PrescribedFlows = std::function<void(double t, double* Q, double* dQdt)>;

class Network {
 public:
  /// Validates the topology (std::invalid_argument naming the block on error).
  /// `chamber_models` replaces the elastance of the named chambers; their internal states are
  /// appended after the branch states, named "<chamber>.<state>".
  Network(NetworkDescription description, std::vector<NodeParameters> nodes,
          std::vector<BranchParameters> branches, double T_HB, ValveLaw valve_law,
          std::map<std::string, std::shared_ptr<const ChamberModel>> chamber_models = {});

  std::size_t n_states() const { return state_names_.size(); }
  const std::vector<std::string>& state_names() const { return state_names_; }
  const NetworkDescription& description() const { return description_; }
  double heart_period() const { return T_HB_; }

  /// Indices into the description; -1 when absent.
  int node_index(const std::string& name) const;
  int branch_index(const std::string& name) const;
  /// Index of the state named e.g. "V_LV"; -1 when absent.
  int state_index(const std::string& name) const;
  /// Branch indices whose flow is prescribed, in the order PrescribedFlows fills them.
  const std::vector<int>& prescribed_branches() const { return prescribed_; }
  void set_prescribed_flows(PrescribedFlows flows) { prescribed_flows_ = std::move(flows); }

  /// Everything the network knows at (t, y): pressures and volumes of nodes, flows of branches.
  struct Evaluation {
    std::vector<double> node_pressure;  ///< [mmHg]
    std::vector<double> node_volume;    ///< [mL] chambers and compliances (C p); 0 for interfaces
    std::vector<double> branch_flow;    ///< [mL/s]
    std::vector<double> branch_flow_rate;  ///< dQ/dt [mL/s^2] of inertial and prescribed branches
  };
  void evaluate(double t, const double* y, Evaluation& out) const;
  /// dy/dt at (t, y).
  void rhs(double t, const double* y, double* dydt) const;
  /// Blood volume held by chambers and compliances [mL] (conserved by a closed network).
  double total_volume(const double* y) const;
  /// Initial internal states of the chamber models, written into their slots of y.
  void initial_model_states(double* y) const;
  /// Extra output columns of the chamber models, and their values at (t, y).
  std::vector<std::string> model_output_names() const;
  void model_outputs(double t, const double* y, double* values) const;

 private:
  struct NodeData {
    NodeKind kind;
    NodeParameters parameters;
    int state = -1;
    std::shared_ptr<const ChamberModel> model;  ///< chambers only; null = elastance
    int model_offset = -1;                      ///< first internal state of the model
    std::size_t model_outputs = 0;              ///< model->output_names().size() (they build strings)
  };
  struct BranchData {
    BranchKind kind;
    BranchParameters parameters;
    int from = -1;
    int to = -1;
    int state = -1;           ///< inertial branches
    int prescribed_slot = -1; ///< prescribed branches
  };
  void branch_flows(double t, const double* y, const std::vector<double>& pressure,
                    std::vector<double>& flow, std::vector<double>& flow_rate) const;

  NetworkDescription description_;
  std::vector<NodeData> nodes_;
  std::vector<BranchData> branches_;
  std::vector<int> prescribed_;
  std::vector<std::string> state_names_;
  double T_HB_;
  ValveLaw valve_law_;
  PrescribedFlows prescribed_flows_;
  mutable Evaluation scratch_;
};

}  // namespace heartemu::circulation
