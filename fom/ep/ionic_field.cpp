#include "fom/ep/ionic_field.hpp"

#include <algorithm>
#include <stdexcept>

#include "fom/ep/ttp06_block.hpp"

namespace heartemu::ep {

std::string ionic_kind_name(IonicKind kind) {
  switch (kind) {
    case IonicKind::ttp06_endo: return "ttp06_endo";
    case IonicKind::ttp06_mid: return "ttp06_mid";
    case IonicKind::ttp06_epi: return "ttp06_epi";
    case IonicKind::crn: return "crn";
    case IonicKind::none: return "none";
  }
  return "none";
}

std::size_t ionic_kind_states(IonicKind kind) {
  if (kind == IonicKind::none) return 0;
  return kind == IonicKind::crn ? std::size_t(cell::crn::n_states) : std::size_t(cell::ttp06::n_states);
}

std::size_t IonicField::potential_index(IonicKind kind) {
  return kind == IonicKind::crn ? std::size_t(cell::crn::V) : std::size_t(cell::ttp06::V);
}

std::size_t IonicField::calcium_index(IonicKind kind) {
  return kind == IonicKind::crn ? std::size_t(cell::crn::ca_i) : std::size_t(cell::ttp06::ca_i);
}

IonicField::IonicField(const std::vector<IonicKind>& node_kind)
    : kind_(node_kind), slot_(node_kind.size(), 0), nodes_(4), states_(4) {
  ttp06_[0] = cell::Ttp06Parameters::for_cell_type(cell::Ttp06CellType::endo);
  ttp06_[1] = cell::Ttp06Parameters::for_cell_type(cell::Ttp06CellType::mid);
  ttp06_[2] = cell::Ttp06Parameters::for_cell_type(cell::Ttp06CellType::epi);
  for (std::size_t i = 0; i < kind_.size(); ++i) {
    if (kind_[i] == IonicKind::none) continue;
    const int g = static_cast<int>(kind_[i]);
    slot_[i] = nodes_[g].size();
    nodes_[g].push_back(i);
  }
  const cell::Ttp06CellType types[3] = {cell::Ttp06CellType::endo, cell::Ttp06CellType::mid,
                                        cell::Ttp06CellType::epi};
  for (int g = 0; g < 3; ++g) {
    const auto y0 = cell::ttp06_initial_state(types[g]);
    states_[g].resize(nodes_[g].size() * y0.size());
    for (std::size_t k = 0; k < nodes_[g].size(); ++k)
      for (std::size_t j = 0; j < y0.size(); ++j) states_[g][k * y0.size() + j] = y0[j];
  }
  const auto y0 = cell::crn_initial_state();
  states_[3].resize(nodes_[3].size() * y0.size());
  for (std::size_t k = 0; k < nodes_[3].size(); ++k)
    for (std::size_t j = 0; j < y0.size(); ++j) states_[3][k * y0.size() + j] = y0[j];
}

double* IonicField::state(std::size_t node) {
  const IonicKind k = kind_[node];
  if (k == IonicKind::none) return nullptr;
  const int g = static_cast<int>(k);
  return &states_[g][slot_[node] * ionic_kind_states(k)];
}

const double* IonicField::state(std::size_t node) const {
  return const_cast<IonicField*>(this)->state(node);
}

void IonicField::react(double dt, const double* v, const double* s, double* f) {
  for (std::size_t i = 0; i < kind_.size(); ++i)
    if (kind_[i] == IonicKind::none) f[i] = 0.0;
  // TTP06: blocks of kTtp06Block nodes transposed to structure-of-arrays for the vectorised step
  // (ttp06_block.hpp; the same step as ttp06_rush_larsen_step); a short last block is padded with
  // copies of its last node.
  constexpr std::size_t B = kTtp06Block, n = cell::ttp06::n_states;
  double block[n * B], stimulus[B];
  for (int g = 0; g < 3; ++g) {
    const cell::Ttp06Parameters& p = ttp06_[g];
    const std::vector<std::size_t>& nodes = nodes_[g];
    double* states = states_[g].data();
    for (std::size_t b0 = 0; b0 < nodes.size(); b0 += B) {
      const std::size_t nb = std::min(B, nodes.size() - b0);
      for (std::size_t k = 0; k < B; ++k) {
        const std::size_t slot = b0 + std::min(k, nb - 1), i = nodes[slot];
        const double* y = states + slot * n;
        for (std::size_t c = 0; c < n; ++c) block[c * B + k] = y[c];
        block[cell::ttp06::V * B + k] = v[i];
        stimulus[k] = -s[i];
      }
      ttp06_rush_larsen_block(p, block, nb, dt, stimulus);
      for (std::size_t k = 0; k < nb; ++k) {
        const std::size_t i = nodes[b0 + k];
        double* y = states + (b0 + k) * n;
        for (std::size_t c = 0; c < n; ++c) y[c] = block[c * B + k];
        f[i] = (y[cell::ttp06::V] - v[i]) / dt;
      }
    }
  }
  {
    const std::vector<std::size_t>& nodes = nodes_[3];
    double* y = states_[3].data();
    constexpr std::size_t n = cell::crn::n_states;
    for (std::size_t k = 0; k < nodes.size(); ++k, y += n) {
      const std::size_t i = nodes[k];
      y[cell::crn::V] = v[i];
      cell::crn_rush_larsen_step(crn_, y, dt, -s[i]);
      f[i] = (y[cell::crn::V] - v[i]) / dt;
    }
  }
}

double IonicField::ionic_current(IonicKind kind, const double* state) const {
  switch (kind) {
    case IonicKind::ttp06_endo:
    case IonicKind::ttp06_mid:
    case IonicKind::ttp06_epi:
      return cell::ttp06_evaluate(ttp06_[static_cast<int>(kind)], state, 0.0).currents.i_ion;
    case IonicKind::crn: return cell::crn_evaluate(crn_, state, 0.0).currents.i_ion;
    case IonicKind::none: return 0.0;
  }
  return 0.0;
}

}  // namespace heartemu::ep
