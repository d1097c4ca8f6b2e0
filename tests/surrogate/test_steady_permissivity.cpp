// The quasi-steady RU permissivity input (surrogate/steady_permissivity.hpp, ChamberNet::steady_input):
// the table against the RDQ20-MF steady-state solver, the mean over segments, where chamber_inputs
// (training) and the query lane put it, and a model with it through save/load and torch/Eigen.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "fom/cell/rdq20_model.hpp"
#include "fom/lumped/one_fibre.hpp"
#include "surrogate/emulator_run.hpp"
#include "surrogate/emulator_setup.hpp"
#include "surrogate/query_lane.hpp"
#include "surrogate/steady_permissivity.hpp"
#include "synthetic_model.hpp"

using namespace heartemu;
using namespace heartemu::surrogate;

namespace {

double solver_permissivity(double d, const cell::Rdq20Parameters& p) {
  return cell::rdq20_raw_permissivity(
      cell::rdq20_steady_state(d * cell::rdq20_calcium_dissociation(p.SL_Kd_ref, p), p.SL_Kd_ref, 0.0, p));
}

}  // namespace

// Between the nodes (the steep part d ∈ [0.3, 2] included) the cubic stays within 2e-6 of the solver;
// beyond the last node (d = 19) it holds P_ss(19), where the RU are within 0.3 % of saturation.
TEST(SteadyPermissivity, TableAgreesWithTheSteadyStateSolver) {
  const cell::Rdq20Parameters p = cell::rdq20_human();
  const SteadyPermissivity table(p);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double d = k < 100 ? 3.0 * U(rng) : 19.0 * U(rng);
    worst = std::max(worst, std::abs(table(d) - solver_permissivity(d, p)));
  }
  EXPECT_LT(worst, 2e-6);
  EXPECT_NEAR(table(0.8), 0.5, 1e-6);  // half activation at d = 0.8 (Ca50/K_d ≈ 0.795 of the force, Rdq20Steady.OracleC_*)
  EXPECT_DOUBLE_EQ(table(-1.0), table(0.0));
  EXPECT_NEAR(table(0.0), solver_permissivity(0.0, p), 1e-12);
  EXPECT_DOUBLE_EQ(table(1e3), table(table.largest_drive()));
  EXPECT_NEAR(table(1e3), solver_permissivity(table.largest_drive(), p), 1e-9);
}

TEST(SteadyPermissivity, TablesAreSharedPerCooperativitySet) {
  cell::Rdq20Parameters p = cell::rdq20_human(), q = p;
  q.Koff *= 2.0;  // kinetics only: the same table
  q.Kd0 *= 1.1;
  EXPECT_EQ(steady_permissivity_table(p).get(), steady_permissivity_table(q).get());
  q.gamma *= 1.1;  // cooperativity: another steady state
  EXPECT_NE(steady_permissivity_table(p).get(), steady_permissivity_table(q).get());
  // (at d = 0.3: 0.0223 against 0.0266; at d = 0.8 both are 0.5, the symmetric point of the chain)
  EXPECT_GT(std::abs((*steady_permissivity_table(q))(0.3) - (*steady_permissivity_table(p))(0.3)), 1e-3);
}

// mean_i P_ss([Ca]_i / K_d(SL0 λ)): the mean of the segments' own steady states, not the steady state
// of their mean calcium (the steep Hill curve makes the two differ by tenths when the segments are
// at different points of the transient).
TEST(SteadyPermissivity, QuasiSteadyInputIsTheMeanOverTheSegments) {
  ChamberQuery q;
  q.rdq20 = cell::rdq20_human();
  q.steady = steady_permissivity_table(q.rdq20);
  q.segment_times = {0.0, 0.01, 0.02, 0.03};
  const double lambda = 1.05, Kd = cell::rdq20_calcium_dissociation(q.rdq20.SL0 * lambda, q.rdq20);
  const double c[4] = {0.1, 0.3, 0.6, 1.2};
  double mean_of_steady = 0.0, mean_c = 0.0;
  for (double ci : c) mean_of_steady += solver_permissivity(ci / Kd, q.rdq20) / 4.0, mean_c += ci / 4.0;
  EXPECT_NEAR(quasi_steady_permissivity(q, c, lambda), mean_of_steady, 2e-6);
  EXPECT_GT(std::abs(mean_of_steady - solver_permissivity(mean_c / Kd, q.rdq20)), 0.1);
}

// Training (chamber_inputs) and the query lane build the same u, the quasi-steady input right after
// the drive and the known inputs after it; without steady_input the layout is as before.
TEST(SteadyPermissivity, TrainingAndQueryInputsAgree) {
  for (int mode : {0, 1, 2}) {  // none, at the live stretch, at the reference length
    const bool steady = mode > 0;
    EmulatorModel m = synthetic::synthetic_model(5, steady);
    for (auto& net : m.chambers) net.steady_reference = mode == 2;
    const EmulatedCase ec = emulated_case(m, {"lumped.LV_spread=0.06"});
    QueryOptions o;
    o.max_beats = 1;
    QueryLane lane(m, {"lumped.LV_spread=0.06"}, o);
    for (std::size_t c = 0; c < m.chambers.size(); ++c) {
      const ChamberNet& net = m.chambers[c];
      EXPECT_EQ(net.input_size(), net.latent + (steady ? 2 : 1) + net.known_size());
      const double lambda = lumped::fibre_stretch(ec.setup.circulation.initial.at("V_" + net.name), ec.walls[c].geometry);
      std::vector<double> a(net.input_size()), b(net.input_size());
      lane.network_input(c, 0, a.data());
      chamber_inputs(net, ec.queries[c], 0.0, ec.setup.circulation.T_HB, lambda, b.data());
      for (int j = net.latent; j < net.input_size(); ++j) EXPECT_NEAR(a[j], b[j], 1e-14) << net.name << " entry " << j;
      if (steady) {
        std::vector<double> ca;
        for (double t : ec.queries[c].segment_times) ca.push_back((*ec.queries[c].calcium)(-t));
        EXPECT_NEAR(b[net.latent + 1], quasi_steady_permissivity(ec.queries[c], ca.data(), mode == 2 ? 1.0 : lambda), 1e-15);
        EXPECT_GT(b[net.latent + 1], 0.0);
      }
    }
  }
}

TEST(SteadyPermissivity, ModelWithTheInputRoundTripsAndTorchAgrees) {
  EmulatorModel m = synthetic::synthetic_model(5, true);
  m.chambers[1].steady_reference = true;
  const std::string text = model_json(m);
  EXPECT_NE(text.find("\"steady_input\": true"), std::string::npos);
  const EmulatorModel back = parse_model(text, "steady.json");
  EXPECT_EQ(model_json(back), text);
  EXPECT_TRUE(back.chambers[0].steady_input);
  EXPECT_FALSE(back.chambers[0].steady_reference);
  EXPECT_TRUE(back.chambers[1].steady_reference);
  // A file without the key (models before it) reads as false.
  EXPECT_FALSE(parse_model(model_json(synthetic::synthetic_model()), "old.json").chambers[0].steady_input);
  QueryOptions o;
  o.max_beats = 3;
  const Emulator e(back, Backend::eigen), t(back, Backend::torch), first(m, Backend::eigen);
  const auto qe = e.query({}, o), qt = t.query({}, o), q0 = first.query({}, o);
  ASSERT_FALSE(qe.biomarkers.empty());
  EXPECT_EQ(qe.biomarkers, q0.biomarkers);
  for (const auto& [k, v] : qe.biomarkers) EXPECT_NEAR(v, qt.biomarkers.at(k), 1e-6 * (1.0 + std::abs(v))) << k;
}
