// End to end: `heartemu run` on the ep cases writes the output contract (biomarkers.json, series.csv,
// run.h5, report.html with the activation map) and the fields (fields/ep.xdmf + ep.h5,
// fields/activation.svg, and fields/calcium.h5 for reaction-eikonal with ep.calcium.write); the
// eikonal Land LV at h = 1 mm gives AT_epi_apex within 4 % of 5 ms (3.4 % measured at this h);
// an unknown ep key exits with status 2; `case keys` and `case template` list the [[ep.sites]] keys
// (ep.sites[i].*) and the template is a valid case.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "../../support/cli_run.hpp"

namespace fs = std::filesystem;

namespace {

int run(const std::string& arguments) { return heartemu::test_support::run_heartemu(arguments); }
std::string read(const fs::path& p) { return heartemu::test_support::read_file(p); }
/// Runs the CLI with stdout into `file`; returns the exit status.
int run_into(const std::string& arguments, const fs::path& file) {
  return heartemu::test_support::run_heartemu(arguments, file.string());
}
double json_number(const std::string& json, const std::string& key) {
  return heartemu::test_support::json_number_after(json, "\"" + key + "\"");
}

const std::string kSource = HEARTEMU_SOURCE_DIR;

}  // namespace

TEST(EpCli, EikonalLvWritesTheContractAndFields) {
  const fs::path out = fs::temp_directory_path() / "heartemu_ep_cli_lv";
  fs::remove_all(out);
  ASSERT_EQ(run("run " + kSource + "/cases/benchmarks/eikonal_lv.toml --set mesh.h=1.0 --out " + out.string()), 0);
  for (const char* f : {"biomarkers.json", "series.csv", "run.h5", "report.html", "fields/ep.xdmf", "fields/ep.h5",
                        "fields/activation.svg"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string json = read(out / "biomarkers.json");
  EXPECT_NEAR(json_number(json, "AT_epi_apex"), 5.0, 0.2);
  EXPECT_GT(json_number(json, "AT_epi_max"), json_number(json, "AT_epi_min"));
  EXPECT_NE(read(out / "report.html").find("Activation map"), std::string::npos);
  EXPECT_NE(read(out / "fields/ep.xdmf").find("activation_time"), std::string::npos);
  fs::remove_all(out);
}

TEST(EpCli, ReactionEikonalWritesCalcium) {
  const fs::path out = fs::temp_directory_path() / "heartemu_ep_cli_re";
  fs::remove_all(out);
  ASSERT_EQ(run("run " + kSource + "/cases/benchmarks/eikonal_lv.toml --set mesh.h=1.5 --set ep.method=reaction_eikonal "
                "--set ep.reaction_eikonal.t_end=50 --set ep.calcium.write=true --out " + out.string()),
            0);
  EXPECT_TRUE(fs::exists(out / "fields/calcium.h5"));
  const std::string csv = read(out / "series.csv");
  EXPECT_EQ(csv.rfind("t,Ca_mean,Ca_max", 0), 0u);
  fs::remove_all(out);
}

TEST(EpCli, UnknownKeyIsAnInputError) {
  EXPECT_EQ(run("run " + kSource + "/cases/benchmarks/niederer2011.toml --set ep.no_such_key=1 --out " +
                (fs::temp_directory_path() / "heartemu_ep_cli_bad").string()),
            2);
}

TEST(EpCli, KeysAndTemplateListTheImpulseSites) {
  const fs::path keys = fs::temp_directory_path() / "heartemu_ep_cli_keys.txt";
  ASSERT_EQ(run_into("case keys ep.sites", keys), 0) << read(keys);
  const std::string listed = read(keys);
  for (const char* k : {"name", "shape", "x", "y", "z", "radius", "boundary", "time", "duration", "current", "on"})
    EXPECT_NE(listed.find(std::string("ep.sites[0].") + k + "  "), std::string::npos) << k << "\n" << listed;
  EXPECT_NE(listed.find("[uA/mm^3]"), std::string::npos);
  const fs::path tmpl = fs::temp_directory_path() / "heartemu_ep_template.toml";
  ASSERT_EQ(run_into("case template ep", tmpl), 0) << read(tmpl);
  const std::string text = read(tmpl);
  const auto header = text.find("\n[[ep.sites]]\n");
  ASSERT_NE(header, std::string::npos) << text;
  for (const char* k : {"\nname = \"site0\"", "\nshape = \"sphere\"", "\nradius = ", "\ncurrent = 50"})
    EXPECT_NE(text.find(k, header), std::string::npos) << k;
  // The template (one example site) is itself a valid case.
  const fs::path check = fs::temp_directory_path() / "heartemu_ep_template_check.txt";
  EXPECT_EQ(run_into("case check " + tmpl.string(), check), 0) << read(check);
  fs::remove(keys);
  fs::remove(tmpl);
  fs::remove(check);
}
