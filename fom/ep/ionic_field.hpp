#pragma once
/// @file ionic_field.hpp
/// The ionic state of every node of a tissue: nodes are grouped by ionic model (TTP06 endo/mid/epi,
/// CRN) and each group stores its states contiguously (node-major, n_states doubles per node), so the
/// reaction step is one tight loop per group calling the model's Rush–Larsen step directly
/// (TTP06: the vectorised block step of ttp06_block.hpp over blocks of nodes; CRN: crn_rush_larsen_step;
/// no virtual call, no allocation).
///
/// The reaction step of the IMEX scheme, at each node i with potential V_i^n and applied-current
/// density s_i [mV/ms, = I_app/(χ C_m)]:
///   gates       x ← x_∞ + (x − x_∞) e^{−Δt/τ}          (Rush–Larsen, frozen V and concentrations)
///   conc.       c ← c + Δt ċ
///   rate        f_i = −I_ion(y_i^n) + s_i               [mV/ms]  (returned; V itself is left to the PDE)
/// The models use the CellML sign (outward currents positive, dV/dt = −(I_ion + I_stim)), so the
/// applied current enters as i_stim = −s_i.

#include <cstddef>
#include <string>
#include <vector>

#include "fom/cell/crn.hpp"
#include "fom/cell/ttp06.hpp"

namespace heartemu::ep {

enum class IonicKind { ttp06_endo = 0, ttp06_mid = 1, ttp06_epi = 2, crn = 3, none = 4 };

/// "ttp06_epi", "crn", ...; "none" for a non-conductive node.
std::string ionic_kind_name(IonicKind kind);
/// Number of states of a model (0 for none).
std::size_t ionic_kind_states(IonicKind kind);

class IonicField {
 public:
  /// One model per node; IonicKind::none nodes carry no state. Every node starts at the model's
  /// published initial state.
  explicit IonicField(const std::vector<IonicKind>& node_kind);

  std::size_t n_nodes() const { return kind_.size(); }
  IonicKind kind(std::size_t node) const { return kind_[node]; }
  /// State vector of a node (nullptr for a non-conductive node).
  double* state(std::size_t node);
  const double* state(std::size_t node) const;
  /// Index of V and Ca_i in the state of a node's model.
  static std::size_t potential_index(IonicKind kind);
  static std::size_t calcium_index(IonicKind kind);

  /// Reaction step: writes v[i] into each state, advances gates and concentrations by dt with the
  /// applied current s[i] [mV/ms], and returns f[i] = −I_ion(y^n) + s[i] [mV/ms] (0 on passive nodes).
  /// The potential in the state is left at the forward-Euler value v[i] + dt f[i].
  void react(double dt, const double* v, const double* s, double* f);
  /// Total ionic current I_ion [pA/pF = mV/ms] of an arbitrary state of a model (for SVI).
  double ionic_current(IonicKind kind, const double* state) const;

  const cell::Ttp06Parameters& ttp06_parameters(IonicKind kind) const { return ttp06_[static_cast<int>(kind)]; }
  const cell::CrnParameters& crn_parameters() const { return crn_; }

 private:
  std::vector<IonicKind> kind_;
  std::vector<std::size_t> slot_;              ///< position of a node within its group
  std::vector<std::vector<std::size_t>> nodes_;  ///< per group (kind index), the nodes
  std::vector<std::vector<double>> states_;    ///< per group, node-major states
  cell::Ttp06Parameters ttp06_[3];
  cell::CrnParameters crn_;
};

}  // namespace heartemu::ep
