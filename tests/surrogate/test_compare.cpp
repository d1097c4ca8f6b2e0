// `compare` (surrogate/compare.hpp): a run against itself has zero error; a known offset gives the
// expected relative errors; the compare.json table has the documented shape.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/io/run_writer.hpp"
#include "surrogate/compare.hpp"
#include "synthetic_model.hpp"
#include "training/json.hpp"

using namespace heartemu;
using namespace heartemu::surrogate;

TEST(Compare, RunAgainstItselfIsZeroError) {
  const Emulator e(synthetic::synthetic_model());
  QueryOptions o;
  o.max_beats = 2;
  const auto q = e.query({}, o);
  const auto dir = (std::filesystem::temp_directory_path() / ("heartemu_cmp_" + std::to_string(::getpid()))).string();
  write_run_output(dir, query_run_output(e, q, "synthetic.json"));
  const RunData a = read_run(dir);
  ASSERT_FALSE(a.biomarkers.empty());
  ASSERT_GT(a.series.rows(), 100u);
  const Comparison c = compare_pairs({{a, read_run(dir)}});
  ASSERT_FALSE(c.biomarkers.empty());
  ASSERT_FALSE(c.traces.empty());
  for (const auto& [k, s] : c.biomarkers) {
    EXPECT_EQ(s.max_rel, 0.0) << k;
    EXPECT_EQ(s.max_abs, 0.0) << k;
  }
  for (const auto& [k, s] : c.traces) EXPECT_EQ(s.max_rel, 0.0) << k;
  write_comparison(dir + "/cmp", c, "self");
  std::ifstream in(dir + "/cmp/compare.json");
  std::stringstream text;
  text << in.rdbuf();
  const auto j = training::parse_json(text.str());
  EXPECT_EQ(j.at("biomarkers").at("SV_LV").at("mean_rel").number, 0.0);
  EXPECT_EQ(j.at("biomarkers").at("SV_LV").at("max_rel").number, 0.0);
  EXPECT_TRUE(j.at("traces").is_object());
  std::filesystem::remove_all(dir);
}

TEST(Compare, RelativeErrorsOfKnownOffsets) {
  RunPair p1, p2;
  p1.a.biomarkers = {{"SV_LV", 82.0}};
  p1.b.biomarkers = {{"SV_LV", 80.0}};
  p2.a.biomarkers = {{"SV_LV", 79.0}};
  p2.b.biomarkers = {{"SV_LV", 80.0}};
  const auto c = compare_pairs({p1, p2});
  EXPECT_DOUBLE_EQ(c.biomarkers.at("SV_LV").max_rel, 0.025);
  EXPECT_DOUBLE_EQ(c.biomarkers.at("SV_LV").mean_rel, (0.025 + 0.0125) / 2);
  EXPECT_DOUBLE_EQ(c.biomarkers.at("SV_LV").max_abs, 2.0);
  // The page: the key biomarkers' mean and max relative errors in % as bars, every biomarker in
  // the table, no biomarker card (its reference ranges do not apply to errors).
  const std::string html = comparison_html(c, "offsets");
  EXPECT_NE(html.find("data-series=\"mean\" data-category=\"SV_LV\" data-value=\"1.875\""), std::string::npos);
  EXPECT_NE(html.find("data-series=\"max\" data-category=\"SV_LV\" data-value=\"2.500\""), std::string::npos);
  EXPECT_NE(html.find("<td>SV_LV</td>"), std::string::npos);
  EXPECT_EQ(html.find("id=\"biomarkers\""), std::string::npos);
}

// A pair whose emulator extrapolated is counted in the errors and named, and the errors without it
// are given apart; a candidate that did not reach a limit cycle is named.
TEST(Compare, ExtrapolatingAndNonPeriodicCandidatesAreNamedAndSplitOut) {
  RunPair p1, p2;
  p1.a.label = "in range";
  p1.a.biomarkers = {{"SV_LV", 81.0}};
  p1.b.biomarkers = {{"SV_LV", 80.0}};
  p2.a.label = "outside";
  p2.a.extrapolated = true;
  p2.a.periodic = false;
  p2.a.biomarkers = {{"SV_LV", 88.0}};
  p2.b.biomarkers = {{"SV_LV", 80.0}};
  const auto c = compare_pairs({p1, p2});
  EXPECT_DOUBLE_EQ(c.biomarkers.at("SV_LV").max_rel, 0.1);
  EXPECT_DOUBLE_EQ(c.biomarkers_in_range.at("SV_LV").max_rel, 0.0125);
  EXPECT_EQ(c.biomarkers_in_range.at("SV_LV").count, 1);
  ASSERT_EQ(c.extrapolated.size(), 1u);
  EXPECT_EQ(c.extrapolated[0], "outside");
  ASSERT_EQ(c.candidate_not_periodic.size(), 1u);
  const auto line = summary_line(c);
  EXPECT_NE(line.find("1 emulation(s) did not reach a limit cycle"), std::string::npos) << line;
  EXPECT_NE(line.find("without the 1 that extrapolate"), std::string::npos) << line;
  EXPECT_NE(line.find("SV_LV 1.25%"), std::string::npos) << line;
  const auto j = training::parse_json(comparison_json(c));
  EXPECT_EQ(j.at("biomarkers_in_range").at("SV_LV").at("max_rel").number, 0.0125);
  EXPECT_EQ(j.at("extrapolated").items.size(), 1u);
}
