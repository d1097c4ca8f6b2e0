// The node-grouped ionic field against the cell models' own Rush–Larsen step, and the
// reaction-eikonal transients: the shifted single-cell evaluation equals the per-node integration
// (up to the sub-step phase of the trigger), and each transient peaks after its activation time.
#include <gtest/gtest.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "fom/ep/ionic_field.hpp"
#include "fom/ep/reaction_eikonal.hpp"
#include "fom/ep/ttp06_block.hpp"

using namespace heartemu;

TEST(IonicField, ReactEqualsTheModelStep) {
  const std::vector<ep::IonicKind> kinds = {ep::IonicKind::ttp06_epi, ep::IonicKind::crn, ep::IonicKind::none,
                                            ep::IonicKind::ttp06_endo, ep::IonicKind::ttp06_mid};
  ep::IonicField field(kinds);
  std::vector<double> v = {-85.0, -81.0, 0.0, -86.0, -85.5}, s = {10.0, 5.0, 0.0, 0.0, 1.0}, f(5);
  field.react(0.02, v.data(), s.data(), f.data());
  // Reference: the same steps through the models.
  cell::Ttp06Model epi(cell::Ttp06CellType::epi), endo(cell::Ttp06CellType::endo), mid(cell::Ttp06CellType::mid);
  cell::CrnModel crn;
  const cell::IonicModel* models[5] = {&epi, &crn, nullptr, &endo, &mid};
  for (int i = 0; i < 5; ++i) {
    if (!models[i]) {
      EXPECT_EQ(field.state(i), nullptr);
      EXPECT_EQ(f[i], 0.0);
      continue;
    }
    std::vector<double> y = models[i]->initial_state();
    y[models[i]->membrane_potential_index()] = v[i];
    const double I = models[i]->ionic_current(y.data());
    EXPECT_NEAR(f[i], -I + s[i], 1e-9 * (1 + std::abs(I)));
    models[i]->step(y.data(), 0.02, -s[i]);
    for (std::size_t k = 0; k < y.size(); ++k) EXPECT_NEAR(field.state(i)[k], y[k], 1e-12 * (1 + std::abs(y[k])));
  }
}

TEST(IonicField, VectorisedBlockEqualsTheNodeWiseStep) {
  // States along a paced action potential (upstroke, plateau, repolarisation, rest; V both sides of the
  // -40 mV switch of the Na gates) for each cell type, with and without stimulus: one block step
  // against ttp06_rush_larsen_step node by node.
  const cell::Ttp06CellType types[3] = {cell::Ttp06CellType::endo, cell::Ttp06CellType::mid,
                                        cell::Ttp06CellType::epi};
  constexpr std::size_t B = ep::kTtp06Block, n = cell::ttp06::n_states;
  double worst = 0.0;
  for (const auto type : types) {
    const auto p = cell::Ttp06Parameters::for_cell_type(type);
    auto y = cell::ttp06_initial_state(type);
    std::vector<std::array<double, n>> samples;
    for (int k = 0; k < 40000; ++k) {
      cell::ttp06_rush_larsen_step(p, y.data(), 0.01, k < 100 ? -52.0 : 0.0);
      if (k % 97 == 0) samples.push_back(y);
    }
    for (std::size_t b0 = 0; b0 + B <= samples.size(); b0 += B) {
      double block[n * B], stimulus[B];
      for (std::size_t k = 0; k < B; ++k) {
        for (std::size_t c = 0; c < n; ++c) block[c * B + k] = samples[b0 + k][c];
        stimulus[k] = k % 3 == 0 ? -52.0 : 0.0;
      }
      ep::ttp06_rush_larsen_block(p, block, B, 0.02, stimulus);
      for (std::size_t k = 0; k < B; ++k) {
        auto ref = samples[b0 + k];
        cell::ttp06_rush_larsen_step(p, ref.data(), 0.02, stimulus[k]);
        for (std::size_t c = 0; c < n; ++c)
          worst = std::max(worst, std::abs(block[c * B + k] - ref[c]) / (1.0 + std::abs(ref[c])));
      }
    }
  }
  std::printf("block vs node-wise TTP06 step: max relative difference %.3g\n", worst);
  EXPECT_LE(worst, 1e-12);
}

TEST(ReactionEikonal, ShiftedEqualsPerNode) {
  const std::vector<ep::IonicKind> kinds = {ep::IonicKind::ttp06_epi, ep::IonicKind::ttp06_endo,
                                            ep::IonicKind::crn, ep::IonicKind::ttp06_epi, ep::IonicKind::none};
  const std::vector<double> at = {0.0, 12.5, 30.0, 47.3, 5.0};
  ep::ReactionEikonalOptions o;
  o.dt = 0.05;
  o.t_end = 400.0;
  o.interval = 1.0;
  auto t0 = std::chrono::steady_clock::now();
  const auto shifted = ep::reaction_eikonal(kinds, at, o);
  const double t_shift = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.mode = "per_node";
  t0 = std::chrono::steady_clock::now();
  const auto direct = ep::reaction_eikonal(kinds, at, o);
  const double t_direct = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("shifted %.3f s, per node %.3f s for %zu nodes\n", t_shift, t_direct, kinds.size());
  ASSERT_EQ(shifted.n_samples, 401u);
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    double peak = 0, t_peak = 0, worst = 0;
    for (std::size_t k = 0; k < shifted.n_samples; ++k) {
      if (shifted.at(k, i) > peak) { peak = shifted.at(k, i); t_peak = k * o.interval; }
      worst = std::max(worst, std::abs(shifted.at(k, i) - direct.at(k, i)));
    }
    if (kinds[i] == ep::IonicKind::none) {
      EXPECT_EQ(peak, 0.0);
      continue;
    }
    // The trigger phase differs by < dt: a few per cent of the peak at the steepest upstroke.
    EXPECT_LT(worst, 0.08 * peak) << "node " << i;
    EXPECT_GT(t_peak, at[i]);
    EXPECT_LT(t_peak, at[i] + 100.0);
    EXPECT_GT(peak, 0.3);  // µM: a calcium transient
  }
}
