// Unit and invariant tests of the circulation blocks and network: activation samples, valve laws,
// blood-volume conservation with every integrator, SV_LV = SV_RV at the limit cycle, open loop
// reproducing a closed loop fed with its interface flows.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "circulation_test_support.hpp"
#include "core/errors.hpp"
#include "core/hemodynamic_biomarkers.hpp"
#include "fom/circulation/open_loop.hpp"

namespace heartemu::circulation {
namespace {

// models.md §2.4 activation samples, T_HB = 0.8 s.
TEST(CosineActivation, LeftVentricleSamples) {
  const double T = 0.8, tC = 0.0, TC = 0.272, TR = 0.136;
  const double t[] = {0.0, 0.068, 0.136, 0.272, 0.34, 0.408};
  const double e[] = {0.0, 0.146447, 0.5, 1.0, 0.5, 0.0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(cosine_activation(t[i], T, tC, TC, TR), e[i], 1e-6) << t[i];
}

TEST(CosineActivation, LeftAtriumWrapsAcrossTheBeat) {
  const double T = 0.8, tC = 0.64, TC = 0.136, TR = 0.136;
  EXPECT_NEAR(cosine_activation(0.0, T, tC, TC, TR), 0.925109, 1e-6);
  EXPECT_NEAR(cosine_activation(0.05, T, tC, TC, TR), 0.430922, 1e-6);
  EXPECT_NEAR(cosine_activation(0.112, T, tC, TC, TR), 0.0, 1e-12);
  EXPECT_NEAR(cosine_activation(0.708, T, tC, TC, TR), 0.5, 1e-6);
  EXPECT_NEAR(cosine_activation(0.776, T, tC, TC, TR), 1.0, 1e-6);
}

// At the junction of the two windows e must be 1, not drop to 0 through round-off (a regression:
// t - (tC + TC) wrapped to T_HB - eps while t - tC was not below TC).
TEST(CosineActivation, NoGapBetweenContractionAndRelaxation) {
  const double T = 0.8, tC = 0.08, TC = 0.2, TR = 0.32;
  for (int beat = 0; beat < 200; ++beat) {
    for (double t : {beat * T + 0.28, beat * T + tC + TC}) {
      EXPECT_GT(cosine_activation(t, T, tC, TC, TR), 0.999) << "beat " << beat << " t " << t;
    }
  }
}

TEST(ValveResistance, SmoothLawLimitsAndMidpoint) {
  const ValveParameters v{0.0075, 75006.2};
  EXPECT_NEAR(valve_resistance(v, ValveLaw::smooth, 10.0) / v.R_min, 1.0, 0.01);
  EXPECT_NEAR(valve_resistance(v, ValveLaw::smooth, -10.0) / v.R_max, 1.0, 0.01);
  // At dp = 0 the blend is the geometric mean of R_min and R_max.
  EXPECT_NEAR(valve_resistance(v, ValveLaw::smooth, 0.0), std::sqrt(v.R_min * v.R_max), 1e-9);
  EXPECT_EQ(valve_resistance(v, ValveLaw::ideal, 0.0), v.R_min);
  EXPECT_EQ(valve_resistance(v, ValveLaw::ideal, -1e-12), v.R_max);
}

TEST(ValveResistance, SlopeIsTheDerivativeOfTheLaw) {
  const ValveParameters v{0.0075, 75006.2};
  const ValveLogResistances logs(v);
  for (double dp : {-0.05, -0.003, 0.0, 0.002, 0.04, 3.0}) {
    double R, dR;
    valve_resistance_and_slope(logs, ValveLaw::smooth, dp, R, dR);
    EXPECT_NEAR(R, valve_resistance(v, ValveLaw::smooth, dp), 1e-12 * R) << dp;
    const double e = 1e-7;
    const double fd = (valve_resistance(v, ValveLaw::smooth, dp + e) - valve_resistance(v, ValveLaw::smooth, dp - e)) / (2 * e);
    EXPECT_NEAR(dR, fd, 1e-5 * std::abs(fd) + 1e-9) << dp;
    valve_resistance_and_slope(logs, ValveLaw::ideal, dp, R, dR);
    EXPECT_NEAR(R, valve_resistance(v, ValveLaw::ideal, dp), 1e-12 * R) << dp;
    EXPECT_EQ(dR, 0.0);
  }
}

TEST(ClosedLoop, HasTheTwelveStatesOfRegazzoni2022) {
  auto s = testing::setup_from_case("");
  const Network n = build_network(s.description, s.parameters);
  const std::vector<std::string> expected = {"V_LA", "V_LV", "V_RA", "V_RV", "p_AR_SYS", "p_VEN_SYS",
                                             "p_AR_PUL", "p_VEN_PUL", "Q_AR_SYS", "Q_VEN_SYS",
                                             "Q_AR_PUL", "Q_VEN_PUL"};
  EXPECT_EQ(n.state_names(), expected);
  EXPECT_NEAR(n.total_volume(initial_state(n, s.parameters).data()), 3025.0, 1e-9);
}

class VolumeConservation : public ::testing::TestWithParam<std::string> {};

TEST_P(VolumeConservation, TwentyBeatsToOneInABillion) {
  auto s = testing::setup_from_case("[circulation]\nintegrator = \"" + GetParam() +
                                    "\"\nmin_beats = 20\nmax_beats = 20\n");
  const Network n = build_network(s.description, s.parameters);
  const BeatRunResult r = run_beats(n, initial_state(n, s.parameters), integration_settings(s.parameters));
  ASSERT_EQ(r.beats, 20);
  EXPECT_LT(std::fabs(r.final_volume - r.initial_volume) / r.initial_volume, 1e-9)
      << "drift " << r.final_volume - r.initial_volume << " mL";
}

INSTANTIATE_TEST_SUITE_P(Integrators, VolumeConservation,
                         ::testing::Values("cvode", "explicit_euler", "implicit_euler", "bdf2"));

TEST(ClosedLoop, StrokeVolumesOfBothVentriclesAgreeAtTheLimitCycle) {
  auto s = testing::setup_from_case("[circulation]\nmin_beats = 30\nmax_beats = 30\n");
  const Network n = build_network(s.description, s.parameters);
  const auto b = hemodynamic_biomarkers(run_beats(n, initial_state(n, s.parameters),
                                                  integration_settings(s.parameters)).last_beat);
  EXPECT_NEAR(b.at("SV_LV"), b.at("SV_RV"), 0.1);
  EXPECT_NEAR(b.at("SV_LV"), 75.36, 0.05);  // models.md §2.4 [A]
}

// The seed's EM circuit (R_upstream, valve inertances) with inertial valves: conservation and a
// sane limit cycle with the stiff inertial valve closure.
std::string seed_compartments(const std::string& circulation_keys = "") {
  return "[circulation]\n" + circulation_keys + R"(
R_upstream_AR_SYS = 0.048
R_upstream_AR_PUL = 0.0032116
R_AR_SYS = 0.48
C_AR_SYS = 1.5
R_AR_PUL = 0.032116
R_VEN_PUL = 0.035684
)";
}

std::string seed_circuit(const std::string& circulation_keys = "") {
  return seed_compartments(circulation_keys) + R"(
[circulation.AV]
R_min = 0.0355
L = 5e-4
[circulation.PV]
R_min = 0.0184
L = 5e-4
)";
}

TEST(OpenLoop, ReproducesTheArterialPressuresOfAClosedLoopFedWithItsFlows) {
  // 1. Closed loop at dt = 1e-4 s, recorded at every step.
  auto closed = testing::setup_from_case(seed_circuit("integrator = \"implicit_euler\"\ndt = 1e-4\n"
                                                      "output_dt = 1e-4\nmax_beats = 15\n"));
  const Network closed_network = build_network(closed.description, closed.parameters);
  const BeatRunResult r = run_beats(closed_network, initial_state(closed_network, closed.parameters),
                                    integration_settings(closed.parameters));
  const ColumnTable& beat = r.last_beat;
  ASSERT_GT(beat.rows(), 8000u);

  // 2. Open loop with the same compartments, started from the closed loop's beat-start state.
  auto open = testing::setup_from_case(seed_compartments(), "open_loop");
  Network open_network = build_network(open.description, open.parameters);
  std::vector<double> y0;
  for (const auto& name : open_network.state_names()) {
    y0.push_back(r.beat_start_state[closed_network.state_index(name)]);
  }
  auto flows_at = [&](std::size_t k) {
    return InterfaceFlows{beat.column("Q_AV")[k], beat.column("Q_PV")[k], beat.column("Q_VEN_SYS")[k],
                          beat.column("Q_VEN_PUL")[k]};
  };
  OpenLoopCirculation loop(open_network, y0, flows_at(0));
  const double dt = beat.column("t")[1] - beat.column("t")[0];
  double worst_sys = 0.0, worst_pul = 0.0, worst_outlet = 0.0, worst_inlet = 0.0;
  for (std::size_t k = 1; k < beat.rows(); ++k) {
    const InterfacePressures p = loop.step(dt, flows_at(k));
    worst_sys = std::max(worst_sys, std::fabs(loop.node_pressure("AR_SYS") - beat.column("p_AR_SYS")[k]));
    worst_pul = std::max(worst_pul, std::fabs(loop.node_pressure("AR_PUL") - beat.column("p_AR_PUL")[k]));
    worst_outlet = std::max(worst_outlet, std::fabs(p.p_out_LH - (beat.column("p_AR_SYS")[k] +
                                                                  0.048 * beat.column("Q_AV")[k])));
    // The inlet pressure of the open loop is the closed loop's atrial pressure.
    if (k > 10) worst_inlet = std::max(worst_inlet, std::fabs(p.p_LA_in - beat.column("p_LA")[k]));
  }
  // The issue asks 0.5 mmHg. Both loops take the same first-order step on the same linear
  // compartments, so the agreement is to round-off; a wrong interface equation shows at once.
  EXPECT_LT(worst_sys, 1e-6);
  EXPECT_LT(worst_pul, 1e-6);
  EXPECT_LT(worst_outlet, 1e-6);
  EXPECT_LT(worst_inlet, 1e-6);
  std::printf("open loop vs closed loop, max |dp|: AR_SYS %.2e, AR_PUL %.2e, LH outlet %.2e, "
              "LA inlet %.2e mmHg\n", worst_sys, worst_pul, worst_outlet, worst_inlet);
}

// A network declared as a block graph in the case file gives the same run as the preset it spells
// out (the svZeroD lesson: a decomposed model must be compared with the monolith).
TEST(CustomGraph, SpelledOutClosedLoopEqualsThePreset) {
  const std::string text =
      testing::read_text(std::string(HEARTEMU_SOURCE_DIR) + "/cases/circulation/custom_graph_regazzoni2022.toml");
  auto custom = testing::setup_from_case(text, "from_case");
  auto preset = testing::setup_from_case("");
  ASSERT_EQ(custom.description.name, "custom");
  const Network a = build_network(custom.description, custom.parameters);
  const Network b = build_network(preset.description, preset.parameters);
  ASSERT_EQ(a.state_names(), b.state_names());
  IntegrationSettings settings = integration_settings(preset.parameters);
  settings.max_beats = 3;
  const auto ra = run_beats(a, initial_state(a, custom.parameters), settings);
  const auto rb = run_beats(b, initial_state(b, preset.parameters), settings);
  for (std::size_t i = 0; i < ra.final_state.size(); ++i) {
    EXPECT_DOUBLE_EQ(ra.final_state[i], rb.final_state[i]) << a.state_names()[i];
  }
}

TEST(CustomGraph, BadGraphsAreInputErrorsNamingTheKey) {
  const std::string head = "[circulation]\nnetwork = \"custom\"\n";
  const std::string node = "[[circulation.graph.nodes]]\nname = \"LV\"\ntype = \"chamber\"\n";
  auto message = [&](const std::string& text) {
    try {
      testing::setup_from_case(text, "from_case");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(head).find("needs [[circulation.graph.nodes]]"), std::string::npos);
  EXPECT_NE(message(head + "[[circulation.graph.nodes]]\nname = \"LV\"\ntype = \"pump\"\n")
                .find("circulation.graph.nodes[0].type: \"pump\""),
            std::string::npos);
  EXPECT_NE(message(head + node + node).find("duplicate node \"LV\""), std::string::npos);
  EXPECT_NE(message(head + node +
                    "[[circulation.graph.branches]]\nname = \"AV\"\ntype = \"valve\"\nfrom = \"LV\"\nto = \"AO\"\n")
                .find("circulation.graph.branches[0].to: unknown node \"AO\""),
            std::string::npos);
  EXPECT_NE(message(head + "[[circulation.graph.nodes]]\nname = \"LV\"\ntype = \"chamber\"\ncolour = \"red\"\n")
                .find("unknown key \"circulation.graph.nodes[0].colour\""),
            std::string::npos);
}

// A chamber model that reproduces the elastance law and carries one internal state, the volume
// change integrated from the dV/dt the network hands it: the run must equal the elastance run, and
// the internal state must equal V - V(0) (so models receive the right volume rate).
class ElastanceAsModel : public ChamberModel {
 public:
  explicit ElastanceAsModel(ElastanceChamberParameters c, double T) : c_(c), T_(T) {}
  std::vector<std::string> state_names() const override { return {"dV"}; }
  void initial_state(double* x) const override { x[0] = 0.0; }
  double pressure(double t, double V, const double*) const override { return chamber_pressure(c_, t, T_, V); }
  void rhs(double, double, double dVdt, const double*, double* dxdt) const override { dxdt[0] = dVdt; }
  std::vector<std::string> output_names() const override { return {"E_model"}; }
  void outputs(double t, double, const double*, double* v) const override { v[0] = chamber_elastance(c_, t, T_); }

 private:
  ElastanceChamberParameters c_;
  double T_;
};

TEST(ChamberModel, ElastanceWrittenAsAModelEqualsTheElastanceChamber) {
  auto s = testing::setup_from_case("[circulation]\nmax_beats = 3\n");
  const Network plain = build_network(s.description, s.parameters);
  const int lv = plain.node_index("LV");
  auto model = std::make_shared<ElastanceAsModel>(s.parameters.nodes[lv].chamber, s.parameters.T_HB);
  const Network modelled = build_network(s.description, s.parameters, {{"LV", model}});
  ASSERT_EQ(modelled.n_states(), plain.n_states() + 1);
  EXPECT_EQ(modelled.state_names().back(), "LV.dV");
  const auto settings = integration_settings(s.parameters);
  const auto a = run_beats(plain, initial_state(plain, s.parameters), settings);
  const std::vector<double> y0 = initial_state(modelled, s.parameters);
  const auto b = run_beats(modelled, y0, settings);
  for (std::size_t i = 0; i < plain.n_states(); ++i) {
    EXPECT_NEAR(a.final_state[i], b.final_state[i], 1e-6 * std::max(1.0, std::fabs(a.final_state[i])))
        << plain.state_names()[i];
  }
  const int V = modelled.state_index("V_LV");
  EXPECT_NEAR(b.final_state.back(), b.final_state[V] - y0[V], 1e-6);
  ASSERT_TRUE(b.last_beat.has("E_model"));
}

}  // namespace
}  // namespace heartemu::circulation
