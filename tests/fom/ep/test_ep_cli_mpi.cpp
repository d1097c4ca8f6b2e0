// `mpirun -n 2 heartemu run` on the Niederer slab (dx 0.5 mm, first 5 ms): rank 0 alone writes the output
// contract and prints the summary, so the files are complete (the biomarkers of the gathered activation
// times, not the empty ones of rank 1) and the summary appears once. Label mpi.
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

std::string read(const fs::path& p) { return heartemu::test_support::read_file(p); }

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

}  // namespace

TEST(EpCliMpi, TwoRanksWriteTheOutputOnceFromRankZero) {
  const fs::path out = fs::temp_directory_path() / "heartemu_ep_cli_mpi";
  fs::remove_all(out);
  const fs::path log = fs::temp_directory_path() / "heartemu_ep_cli_mpi.log";
  const std::string command = std::string(HEARTEMU_MPIEXEC) + " --allow-run-as-root --oversubscribe -n 2 " +
                              HEARTEMU_EXE + " run " + HEARTEMU_SOURCE_DIR +
                              "/cases/benchmarks/niederer2011.toml --set mesh.h=0.5 --set ep.dt=0.05 --set ep.t_end=5 "
                              "--out " + out.string() + " > " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  const std::string printed = read(log);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << printed;
  // The summary (biomarker table and report path) is printed by one rank.
  EXPECT_EQ(count(printed, "report: "), 1u) << printed;
  EXPECT_EQ(count(printed, "AT_P1 "), 1u) << printed;
  for (const char* f : {"biomarkers.json", "series.csv", "run.h5", "report.html", "fields/ep.xdmf", "fields/ep.h5",
                        "fields/activation.svg"})
    EXPECT_TRUE(fs::exists(out / f) && fs::file_size(out / f) > 0) << f;
  // Complete: P1 (1.29 ms at dx 0.5, dt 0.05) activated within 5 ms, the run on 2 ranks.
  const std::string json = read(out / "biomarkers.json");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(json, m, std::regex(R"("AT_P1"\s*:\s*([-+0-9.eE]+))"))) << json;
  EXPECT_NEAR(std::stod(m[1]), 1.29, 0.05);
  const std::string csv = read(out / "series.csv");
  EXPECT_EQ(csv.rfind("t,V_mean", 0), 0u);
  EXPECT_GE(count(csv, "\n"), 11u);  // header and t = 0, 0.5, ..., 5 ms (ep.output.interval 0.5 ms)
  EXPECT_NE(read(out / "report.html").find("Activation map"), std::string::npos);
  fs::remove_all(out);
  fs::remove(log);
}
