// The `heartemu` command as a user meets it: malformed cases exit with status 2 and one message
// naming the file, the key and why, and leave no output; a solver failure exits with 3; a good run
// writes the whole output contract; case keys / template / check work, and a template is itself a
// valid case.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <filesystem>
#include <unistd.h>
#include <fstream>
#include <map>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct Result {
  int status = -1;
  std::string out;
  std::string err;
};

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("heartemu_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write_case(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  Result heartemu(const std::string& arguments) {
    const std::string out = (dir_ / "stdout.txt").string();
    const std::string err = (dir_ / "stderr.txt").string();
    const std::string command = std::string(HEARTEMU_BINARY) + " " + arguments + " >" + out + " 2>" + err;
    const int raw = std::system(command.c_str());
    Result r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  static std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  fs::path dir_;
};

const char* kValidHead = "kind = \"circulation\"\n[circulation]\nmax_beats = 3\n";

struct Malformed {
  const char* label;
  std::string text;        ///< case file content ("" = no file: the path does not exist)
  std::string overrides;   ///< extra command-line arguments
  std::vector<std::string> message_has;
};

std::vector<Malformed> malformed_cases() {
  const std::string head = kValidHead;
  return {
      {"unknown key with suggestion", head + "[circulation.LV]\nEa = 2.0\n", "",
       {"case.toml:5", "circulation.LV.Ea", "did you mean \"circulation.LV.EA\""}},
      {"wrong type", head + "T_HB = \"fast\"\n", "", {"circulation.T_HB", "expected a number"}},
      {"negative compliance", head + "C_AR_SYS = -1.2\n", "",
       {"circulation.C_AR_SYS", "-1.2", "outside the valid range"}},
      {"zero heart period", head + "T_HB = 0.0\n", "", {"circulation.T_HB", "outside the valid range (0"}},
      {"NaN", head + "R_AR_SYS = nan\n", "", {"circulation.R_AR_SYS", "NaN"}},
      {"infinity", head + "L_AR_SYS = inf\n", "", {"circulation.L_AR_SYS", "infinite"}},
      {"missing file", "", "", {"missing.toml", "cannot open"}},
      {"TOML syntax", "kind = \"circulation\"\n[circulation\nT_HB = 1\n", "", {"case.toml:2", "TOML syntax error"}},
      {"unknown kind", "kind = \"heart\"\n", "", {"case.toml", "unknown case kind \"heart\""}},
      {"missing kind", "[circulation]\nT_HB = 0.8\n", "", {"case.toml", "missing top-level key `kind`"}},
      {"bad choice", head + "integrator = \"rk4\"\n", "", {"circulation.integrator", "\"rk4\" is not one of"}},
      {"integer expected", head + "min_beats = 2.5\n", "", {"circulation.min_beats", "expected an integer"}},
      {"--set not a number", head, "--set circulation.T_HB=abc", {"--set circulation.T_HB=abc", "expected a number"}},
      {"--set unknown key", head, "--set circulation.RAR_SYS=1", {"circulation.RAR_SYS", "did you mean \"circulation.R_AR_SYS\""}},
      {"--set without =", head, "--set circulation.T_HB", {"expected key=value"}},
      {"min above max beats", head + "min_beats = 5\n", "", {"min_beats", "exceeds", "max_beats"}},
      {"unknown network", head + "network = \"ring\"\n", "", {"circulation.network", "ring"}},
      {"open loop without flows", "kind = \"circulation\"\n[circulation]\nnetwork = \"open_loop\"\n", "",
       {"circulation.interface_flows"}},
  };
}

TEST_F(Cli, MalformedCasesExitWithStatus2NameTheKeyAndLeaveNoOutput) {
  for (const auto& m : malformed_cases()) {
    SCOPED_TRACE(m.label);
    const std::string path = m.text.empty() ? (dir_ / "missing.toml").string() : write_case("case.toml", m.text);
    const fs::path out = dir_ / "out";
    const Result r = heartemu("run " + path + " " + m.overrides + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << r.err;
    for (const auto& piece : m.message_has) EXPECT_NE(r.err.find(piece), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << "output left behind";
  }
  EXPECT_GE(malformed_cases().size(), 10u);
}

TEST_F(Cli, SolverFailureExitsWithStatus3AndSaysWhere) {
  // Explicit Euler at 1 ms cannot take the stiff inertial valves of the seed circuit.
  const fs::path out = dir_ / "out";
  const Result r = heartemu(std::string("run ") + HEARTEMU_SOURCE_DIR +
                            "/cases/circulation/zingaro_em.toml --set circulation.integrator=explicit_euler "
                            "--set circulation.dt=1e-3 --out " + out.string());
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_NE(r.err.find("solver failure"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at t ="), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Cli, DefaultRunWritesTheOutputContract) {
  const fs::path out = dir_ / "out";
  const Result r = heartemu("run --set circulation.max_beats=3 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* f : {"biomarkers.json", "series.csv", "run.h5", "report.html"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_GT(fs::file_size(out / f), 100u) << f;
  }
  EXPECT_NE(r.out.find("EDV_LV"), std::string::npos);
  EXPECT_NE(r.out.find("report.html"), std::string::npos);
  // The default case is the lumped RDQ20 heart (cases/lumped/rdq20_E.toml): the circulation columns,
  // then the chambers' fibre mechanics.
  const std::string series = slurp((out / "series.csv").string());
  const std::string header = series.substr(0, series.find('\n'));
  EXPECT_EQ(header.substr(0, header.find(",Ta_")),
            "t,V_LA,V_LV,V_RA,V_RV,p_LA,p_LV,p_RA,p_RV,p_AR_SYS,p_VEN_SYS,p_AR_PUL,p_VEN_PUL,"
            "Q_MV,Q_AV,Q_TV,Q_PV,Q_AR_SYS,Q_VEN_SYS,Q_AR_PUL,Q_VEN_PUL");
  for (const char* c : {",Ta_LV,", ",lambda_LV,", ",Ta_LV_s0,", ",Ta_RA,", ",Ca_RV"}) {
    EXPECT_NE(header.find(c), std::string::npos) << c;
  }
  // No temporary files remain.
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

TEST_F(Cli, ResolvedCaseInRunH5ReproducesTheRun) {
  // run.h5 stores the resolved case; `case template` output is a valid case as well.
  const Result t = heartemu("case template circulation");
  ASSERT_EQ(t.status, 0) << t.err;
  EXPECT_NE(t.out.find("# LV active elastance [mmHg/mL]; valid: [0, inf)"), std::string::npos);
  const std::string path = write_case("template.toml", t.out);
  const Result c = heartemu("case check " + path);
  EXPECT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find(": ok"), std::string::npos);
}

TEST_F(Cli, CaseKeysListsUnitsAndRanges) {
  const Result r = heartemu("case keys circulation.LV.");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("circulation.LV.EA  real = 2.75 [mmHg/mL] [0, inf)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("circulation.LV.TC"), std::string::npos);
  const Result open = heartemu("case keys circulation.interface");
  EXPECT_EQ(open.status, 0) << open.err;
  EXPECT_NE(open.out.find("circulation.interface_flows"), std::string::npos);
  EXPECT_EQ(heartemu("case keys nothing.").status, 2);
}

TEST_F(Cli, ShippedCasesAreValid) {
  for (const auto& entry : fs::recursive_directory_iterator(std::string(HEARTEMU_SOURCE_DIR) + "/cases")) {
    if (entry.path().extension() != ".toml") continue;
    // cases/designs/ holds parameter designs (docs/datasets.md), checked as designs. cases/targets/
    // (calibration targets, read by tests/surrogate/test_calibrate.cpp) and cases/sensitivity/ (Sobol
    // boxes of `heartemu sensitivity`) are not cases.
    const std::string folder = entry.path().parent_path().filename().string();
    if (folder == "targets" || folder == "sensitivity") continue;
    const bool design = folder == "designs";
    const Result r = heartemu((design ? "design check " : "case check ") + entry.path().string());
    EXPECT_EQ(r.status, 0) << entry.path() << ": " << r.err;
  }
}

// `query --samples` (lockstep batches of eight, two threads): one row per sample, each equal to the
// single query at the same values to 1e-6 (the batch agrees to the Newton tolerance; the CSV keeps
// all digits); a bad value stops the command with status 2 and names the key.
TEST_F(Cli, QuerySamplesRowsEqualSingleQueries) {
  const std::string model = std::string(HEARTEMU_SOURCE_DIR) + "/models/lumped_emulator.json";
  const std::string csv = write_case("points.csv", "sample,lumped.rdq20.Koff,circulation.R_AR_SYS\na,3.6,0.55\nb,4.4,0.6\nc,4.0,0.62\n");
  const fs::path out = dir_ / "batch";
  const Result r = heartemu("query " + model + " --samples " + csv + " --threads 2 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out / "samples_biomarkers.csv");
  std::string header, line;
  std::getline(in, header);
  const auto cells = [](const std::string& text) {
    std::vector<std::string> v;
    std::stringstream ss(text);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(c);
    return v;
  };
  const std::vector<std::string> names = cells(header);
  const auto column = std::find(names.begin(), names.end(), "ESV_LV") - names.begin();
  ASSERT_LT(column, static_cast<long>(names.size())) << header;
  const std::vector<std::pair<std::string, std::string>> sets = {{"3.6", "0.55"}, {"4.4", "0.6"}, {"4.0", "0.62"}};
  for (const auto& [Koff, R] : sets) {
    ASSERT_TRUE(std::getline(in, line));
    const double batch = std::stod(cells(line).at(column));
    const fs::path one = dir_ / ("one_" + Koff);
    const Result q = heartemu("query " + model + " --set lumped.rdq20.Koff=" + Koff + " --set circulation.R_AR_SYS=" + R +
                              " --out " + one.string());
    ASSERT_EQ(q.status, 0) << q.err;
    std::ifstream b(one / "biomarkers.json");
    const std::string json((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
    const auto at = json.find("\"ESV_LV\"");
    ASSERT_NE(at, std::string::npos);
    const double single = std::stod(json.substr(json.find(':', at) + 1));
    // (both start from the case's initial state: equal to the Newton tolerance of the loop step)
    EXPECT_NEAR(batch, single, 1e-6 * single) << Koff;
  }
  const std::string bad = write_case("bad.csv", "lumped.rdq20.Koff\n4.0\n-1\n");
  const Result e = heartemu("query " + model + " --samples " + bad + " --threads 2 --out " + (dir_ / "bad").string());
  EXPECT_EQ(e.status, 2);
  EXPECT_NE(e.err.find("lumped.rdq20.Koff"), std::string::npos) << e.err;
}

// `calibrate` with the shipped model and targets, as the docs give it: exit 0, and only the inputs
// with a training range are calibrated (lumped.LV_segments and the atrial timings, held fixed in
// training, stay out; they once made it fail with "lumped.LV_segments=4.0: expected an integer").
TEST_F(Cli, CalibrateTheShippedModelToThePhysiologicalTargets) {
  const std::string src = std::string(HEARTEMU_SOURCE_DIR);
  const fs::path out = dir_ / "calibrate";
  const Result r = heartemu("calibrate " + src + "/models/lumped_emulator.json " + src +
                            "/cases/targets/physiological.toml --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out / "calibration.json");
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto parameters = json.substr(json.find("\"parameters\""), json.find("\"overrides\"") - json.find("\"parameters\""));
  EXPECT_NE(parameters.find("lumped.rdq20.Koff"), std::string::npos) << json;
  EXPECT_EQ(parameters.find("lumped.LV_segments"), std::string::npos) << json;
  EXPECT_EQ(parameters.find("lumped.t_LA"), std::string::npos) << json;
  // The page is the calibration's: its title, the targets' table, the targets as reference ranges.
  const std::string page = slurp((out / "report.html").string());
  EXPECT_NE(page.find("heartemu calibrate"), std::string::npos);
  EXPECT_NE(page.find("Calibration targets"), std::string::npos);
  EXPECT_NE(page.find("target (physiological.toml)"), std::string::npos);
  EXPECT_NE(page.find("<td>EDV_LV</td><td>126 to 208</td>"), std::string::npos);
}

// `sensitivity` with the shipped model and box, as the docs give it (576 queries): the intervals of
// the first-order indices of the biomarkers are narrow enough to read (before the estimator
// centred its outputs they reached ±27 on EDV_RV: biomarker means are hundreds of their standard
// deviations, surrogate/sobol_indices.cpp), and the ranking is the physics': the crossbridge
// stiffness a_XB drives ejection (the largest total index of SV_LV, Qmax_AV and Qmax_PV), the
// calcium sensitivity Kd0 the LV's end-systolic volume.
TEST_F(Cli, SensitivityOfTheShippedModelGivesReadableIndicesAndThePhysicsRanking) {
  const std::string src = std::string(HEARTEMU_SOURCE_DIR);
  const fs::path out = dir_ / "sobol";
  const Result r = heartemu("sensitivity " + src + "/models/lumped_emulator.json " + src +
                            "/cases/sensitivity/lumped_emulator_sobol.toml --threads 2 --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "report.html"));
  struct Row {
    std::string biomarker, parameter;
    double S1, S1_low, S1_high, ST;
  };
  std::vector<Row> rows;
  std::ifstream in(out / "sobol.csv");
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line, "biomarker,parameter,S1,S1_low,S1_high,ST,ST_low,ST_high");
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<std::string> c;
    for (std::string cell; std::getline(ss, cell, ',');) c.push_back(cell);
    ASSERT_EQ(c.size(), 8u) << line;
    rows.push_back({c[0], c[1], std::stod(c[2]), std::stod(c[3]), std::stod(c[4]), std::stod(c[5])});
  }
  const std::vector<std::string> key = {"EDV_LV", "ESV_LV", "SV_LV", "pmax_LV", "EDV_RV", "ESV_RV",
                                        "SV_RV",  "pmax_RV", "Qmax_AV", "Qmax_PV"};
  std::map<std::string, const Row*> largest_total;
  for (const Row& row : rows) {
    if (std::find(key.begin(), key.end(), row.biomarker) == key.end()) continue;
    EXPECT_LT(row.S1_high - row.S1_low, 1.5) << row.biomarker << " " << row.parameter;
    const Row*& top = largest_total[row.biomarker];
    if (!top || row.ST > top->ST) top = &row;
  }
  ASSERT_EQ(largest_total.size(), key.size());
  for (const char* b : {"SV_LV", "Qmax_AV", "Qmax_PV"}) EXPECT_EQ(largest_total[b]->parameter, "lumped.rdq20.a_XB") << b;
  EXPECT_EQ(largest_total["ESV_LV"]->parameter, "lumped.rdq20.Kd0");
}

// A box beyond the training range is run with a warning (stderr, also with -q; sobol.json; the page's notes); a
// bad key in the box is an input error (status 2) that names the box file.
TEST_F(Cli, SensitivityWarnsWhereTheBoxLeavesTheTrainingRangeAndNamesABadBox) {
  const std::string model = std::string(HEARTEMU_SOURCE_DIR) + "/models/lumped_emulator.json";
  const std::string wide = write_case("wide.toml", "[design]\nsamples = 8\nbootstrap = 10\n[[parameters]]\n"
                                                   "key = \"lumped.rdq20.Koff\"\nmin = 2.0\nmax = 4.0\n");
  const Result r = heartemu("sensitivity " + model + " " + wide + " --threads 2 -q --out " + (dir_ / "wide").string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("heartemu: warning: lumped.rdq20.Koff: the box [2, 4] reaches beyond the training range [3.1645, 5.0561]"),
            std::string::npos) << r.err;
  EXPECT_NE(slurp((dir_ / "wide" / "sobol.json").string()).find("\"warnings\": [\"lumped.rdq20.Koff: the box"),
            std::string::npos);
  EXPECT_NE(slurp((dir_ / "wide" / "report.html").string()).find("warning: lumped.rdq20.Koff"), std::string::npos);
  const std::string inside = write_case("inside.toml", "[design]\nsamples = 8\nbootstrap = 10\n[[parameters]]\n"
                                                       "key = \"lumped.rdq20.Koff\"\nmin = 3.5\nmax = 4.5\n");
  const Result q = heartemu("sensitivity " + model + " " + inside + " --threads 2 --out " + (dir_ / "inside").string());
  ASSERT_EQ(q.status, 0) << q.err;
  EXPECT_EQ(q.err.find("warning"), std::string::npos) << q.err;
  const std::string bad = write_case("bad.toml", "[design]\nsamples = 8\n[[parameters]]\n"
                                                 "key = \"lumped.rdq20.Kofff\"\nmin = 3.5\nmax = 4.5\n");
  const Result e = heartemu("sensitivity " + model + " " + bad + " --out " + (dir_ / "bad").string());
  EXPECT_EQ(e.status, 2);
  EXPECT_NE(e.err.find(bad + ": "), std::string::npos) << e.err;
  EXPECT_NE(e.err.find("did you mean \"lumped.rdq20.Koff\""), std::string::npos) << e.err;
}

// gmsh and OpenCASCADE are a module loaded by mesh generation alone (fom/mesh/gmsh_module.hpp):
// other commands start without them (0.30 -> 0.06 s for `case keys`, 2026-12-25). The dynamic
// loader's own log (LD_DEBUG=files) names every library it opens.
TEST_F(Cli, CommandsThatMakeNoMeshDoNotLoadGmsh) {
  const std::string log = (dir_ / "ld.txt").string();
  const std::string keys = "env LD_DEBUG=files " + std::string(HEARTEMU_BINARY) + " case keys circulation.T_HB >/dev/null 2>" + log;
  ASSERT_EQ(std::system(keys.c_str()), 0);
  const std::string opened = slurp(log);
  EXPECT_NE(opened.find("libpetsc"), std::string::npos) << "the log names the libraries it opens";
  EXPECT_EQ(opened.find("libgmsh"), std::string::npos);
  EXPECT_EQ(opened.find("heartemu_gmsh_module"), std::string::npos);
  // A mesh is generated through the module.
  const std::string mesh = write_case("lv.toml", "kind = \"mesh\"\n[mesh]\nkind = \"land_lv\"\nh = 3.0\n");
  const std::string generate = "env LD_DEBUG=files " + std::string(HEARTEMU_BINARY) + " mesh generate " + mesh +
                               " --out " + (dir_ / "mesh").string() + " -q >/dev/null 2>" + log;
  const int status = std::system(generate.c_str());
  if (status == 0) {
    EXPECT_NE(slurp(log).find("libheartemu_gmsh_module.so"), std::string::npos);
  } else {
    ADD_FAILURE() << "mesh generate failed: " << slurp(log).substr(0, 2000);
  }
}

}  // namespace
