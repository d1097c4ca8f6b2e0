// Model files (surrogate/emulator_model.hpp) and queries (emulator_run.hpp): a save/load round trip
// gives the identical file and identical outputs; the libtorch and Eigen evaluations of the network
// agree to 1e-6 (pointwise and over a whole closed-loop query); the emulated chamber's pressure is
// the one-fibre law of the FOM.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "core/errors.hpp"
#include "fom/lumped/one_fibre.hpp"
#include "surrogate/emulator_run.hpp"
#include "surrogate/emulator_setup.hpp"
#include "surrogate/latent_chamber.hpp"
#include "synthetic_model.hpp"

using namespace heartemu;
using namespace heartemu::surrogate;

namespace {
std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("heartemu_surrogate_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}
QueryOptions short_query() {
  QueryOptions o;
  o.max_beats = 3;
  return o;
}
}  // namespace

TEST(EmulatorModel, SaveLoadRoundTripIsIdentical) {
  const EmulatorModel m = synthetic::synthetic_model();
  const std::string path = temp_path("model.json");
  save_model(path, m);
  const EmulatorModel back = load_model(path);
  EXPECT_EQ(model_json(back), model_json(m));
  ASSERT_EQ(back.chambers.size(), 4u);
  EXPECT_EQ(back.chambers[0].layers[0].W, m.chambers[0].layers[0].W);  // bitwise
  const Emulator a(m), b(back);
  const auto qa = a.query({"lumped.rdq20.Koff=4.5"}, short_query());
  const auto qb = b.query({"lumped.rdq20.Koff=4.5"}, short_query());
  ASSERT_FALSE(qa.biomarkers.empty());
  EXPECT_EQ(qa.biomarkers, qb.biomarkers);
  EXPECT_EQ(qa.final_state, qb.final_state);
}

TEST(EmulatorModel, MalformedFilesAreInputErrors) {
  EXPECT_THROW(parse_model("{}", "x.json"), InputError);
  EXPECT_THROW(parse_model("not json", "x.json"), InputError);
  EXPECT_THROW(load_model("/nonexistent/model.json"), InputError);
  std::string text = model_json(synthetic::synthetic_model());
  text.replace(text.find("\"rows\": 8"), 9, "\"rows\": 9");
  EXPECT_THROW(parse_model(text, "x.json"), InputError);
}

TEST(EmulatorModel, TorchAndEigenAgreeTo1e6) {
  const EmulatorModel m = synthetic::synthetic_model();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (const auto& c : m.chambers) {
    const auto eigen = make_latent_rate(c, Backend::eigen);
    const auto torch = make_latent_rate(c, Backend::torch);
    for (int k = 0; k < 50; ++k) {
      std::vector<double> u(c.input_size()), a(2 * c.latent), b(2 * c.latent);
      for (double& v : u) v = U(rng);
      eigen->evaluate(u.data(), a.data());
      torch->evaluate(u.data(), b.data());
      for (int i = 0; i < 2 * c.latent; ++i) EXPECT_NEAR(a[i], b[i], 1e-6 * (1.0 + std::abs(b[i])));
    }
  }
  const Emulator e(m, Backend::eigen), t(m, Backend::torch);
  const auto qe = e.query({}, short_query());
  const auto qt = t.query({}, short_query());
  for (const auto& [k, v] : qe.biomarkers) EXPECT_NEAR(v, qt.biomarkers.at(k), 1e-6 * (1.0 + std::abs(v))) << k;
}

// The networks' tanh (simd_math.cpp: e/(e + 2), e = expm1(2x), in SIMD) against libm's, over the
// range the hidden layers see and beyond: within 1e-15 relative (a few ulp), odd, saturating to ±1.
TEST(EmulatorModel, VectorTanhWithinAFewUlpOfLibm) {
  std::vector<double> x;
  for (double v = -30.0; v <= 30.0; v += 1.0 / 1024.0 + 1e-7) x.push_back(v);
  for (double v = 1e-12; v < 1.0; v *= 1.7) x.push_back(v), x.push_back(-v);
  std::vector<double> t = x;
  tanh_in_place(t.data(), static_cast<int>(t.size()));
  double worst = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) worst = std::max(worst, std::abs(t[i] - std::tanh(x[i])) / std::abs(std::tanh(x[i])));
  EXPECT_LT(worst, 1e-15);
  std::vector<double> big = {40.0, -40.0, 1e300, -1e300};
  tanh_in_place(big.data(), 4);
  EXPECT_EQ(big, (std::vector<double>{1.0, -1.0, 1.0, -1.0}));
}

TEST(EmulatedChamber, PressureIsTheOneFibreLawOfTheFom) {
  ChamberWall w;
  w.geometry = {140.0, 90.0};
  w.passive.C = 0.4;
  w.passive.k = 12.0;
  const double V = 120.0, Ta = 30.0;
  const double lambda = lumped::fibre_stretch(V, w.geometry);
  const double expected = (0.4 * std::expm1(12.0 * (lambda - 1.0)) + Ta) * std::log1p(140.0 / V) / 3.0 * 1000.0 / 133.322;
  EXPECT_NEAR(wall_pressure(w, V, Ta), expected, 1e-12 * expected);
}

TEST(EmulatorQuery, ValidatesOverridesAndReportsInputs) {
  const Emulator e(synthetic::synthetic_model());
  const auto q = e.query({"circulation.R_AR_SYS=0.6", "lumped.rdq20.Koff=6"}, short_query());
  EXPECT_EQ(q.beats, 4);  // 3 beats without convergence + the recorded one
  EXPECT_DOUBLE_EQ(q.inputs.at("lumped.rdq20.Koff"), 6.0);
  ASSERT_EQ(q.warnings.size(), 1u);  // Koff = 6 is outside [3.2, 5]
  EXPECT_TRUE(std::isfinite(q.biomarkers.at("SV_LV")));
  EXPECT_THROW(e.query({"lumped.rdq20.Kof=4"}), InputError);  // unknown key, as heartemu run
  EXPECT_THROW(e.query({"circulation.T_HB=0.8005"}), InputError);  // not a multiple of dt
}

// The builder that queries share (base case parsed once, one registry per layout) gives what the
// one-off emulated_case gives, also when an override changes the layout (another RDQ20 set: other
// defaults of lumped.rdq20.*) and back; a bad override is still an InputError.
TEST(EmulatorQuery, CaseBuilderEqualsTheOneOffEmulatedCase) {
  const EmulatorModel m = synthetic::synthetic_model();
  EmulatedCaseBuilder builder(m);
  const std::vector<std::vector<std::string>> queries = {
      {"circulation.R_AR_SYS=0.6"}, {"lumped.rdq20_set=B"}, {"lumped.rdq20.Koff=4.5"}, {"lumped.rdq20_set=B", "lumped.rdq20.Koff=4.5"}};
  for (const auto& ov : queries) {
    const EmulatedCase a = emulated_case(m, ov), b = builder.build(m, ov);
    EXPECT_EQ(a.resolved_case_text, b.resolved_case_text);
    EXPECT_EQ(a.parameter_names, b.parameter_names);
    EXPECT_EQ(a.parameter_values, b.parameter_values);
    EXPECT_EQ(a.inputs, b.inputs);
    EXPECT_EQ(builder.build(m, ov, false).resolved_case_text, "");
  }
  EXPECT_NE(emulated_case(m, {"lumped.rdq20_set=B"}).resolved_case_text, emulated_case(m, {}).resolved_case_text);
  EXPECT_THROW(builder.build(m, {"lumped.rdq20.Kof=4"}), InputError);
  EXPECT_THROW(builder.build(m, {"lumped.rdq20_set=F"}), InputError);
}

// The log form of the drive input (ChamberNet::log_drive): u = log(1 + d/d_s) with no cap, where the
// capped form stops at 1.5 d_s; the flag survives a save/load round trip and an old file (no key)
// loads as capped.
TEST(EmulatorModel, LogDriveInputAndRoundTrip) {
  EmulatorModel m = synthetic::synthetic_model();
  ChamberNet& net = m.chambers[0];
  const EmulatedCase ec = emulated_case(m, {});
  const ChamberQuery& q = ec.queries[0];
  const double lambda = 1.05;
  const double d = raw_calcium_drive(q, 3.0, lambda);  // [Ca] = 3 µM: far above K_d
  net.drive_scale = d / 4.0;
  EXPECT_DOUBLE_EQ(calcium_drive(net, q, 3.0, lambda), 1.5);  // capped at 1.5
  net.log_drive = true;
  EXPECT_NEAR(calcium_drive(net, q, 3.0, lambda), std::log(5.0), 1e-14);
  EXPECT_NEAR(calcium_drive(net, q, 0.0, lambda), 0.0, 1e-300);
  const std::string path = temp_path("log_drive.json");
  save_model(path, m);
  const EmulatorModel back = load_model(path);
  EXPECT_TRUE(back.chambers[0].log_drive);
  EXPECT_FALSE(back.chambers[1].log_drive);
  EXPECT_FALSE(synthetic::synthetic_model().chambers[0].log_drive);
  EXPECT_EQ(model_json(back), model_json(m));
}
