// `heartemu design`, `snapshots` and `dataset` as a user runs them: exit statuses, messages, the
// files left; one SIGKILL at a random moment then a resume gives the complete, uncorrupted dataset.
#include <gtest/gtest.h>

#include <random>

#include "training_test_support.hpp"

namespace heartemu::training {
namespace {

using test::Result;

class SnapshotsCli : public test::ScratchTest {
 protected:
  Result heartemu(const std::string& args) { return test::run_command(test::heartemu_binary() + " " + args, dir_.string()); }
};

TEST_F(SnapshotsCli, DesignSampleWritesTheCsvAndCheckReportsErrors) {
  const std::string d = file("d.toml", test::small_design(5));
  Result r = heartemu("design sample " + d);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("sample,circulation.LV.EA,circulation.R_AR_SYS,circulation.T_HB,circulation.LV.TC\n0,", 0), 0u) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 6);
  r = heartemu("design sample " + d + " --out " + path("s.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(test::slurp(path("s.csv")), heartemu("design sample " + d).out);  // reproducible
  r = heartemu("design check " + d);
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("0 of 5 samples do not validate"), std::string::npos) << r.out;
  const std::string bad = file("bad.toml", test::small_design(5) + "[[parameters]]\nkey = \"circulation.LV.EAx\"\nmin = 1\nmax = 2\n");
  r = heartemu("design check " + bad);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("did you mean \"circulation.LV.EA\""), std::string::npos) << r.err;
  r = heartemu("design sample " + path("missing.toml"));
  EXPECT_EQ(r.status, 2);
}

TEST_F(SnapshotsCli, SnapshotsInfoValidateExport) {
  const std::string d = file("d.toml", test::small_design(5));
  Result r = heartemu("snapshots " + d + " --out " + path("ds"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("5 ok, 0 failed; 0 reused, 5 run"), std::string::npos) << r.out;
  r = heartemu("snapshots " + d + " --out " + path("ds"));
  EXPECT_NE(r.out.find("5 reused, 0 run"), std::string::npos) << r.out;
  r = heartemu("dataset validate " + path("ds"));
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("valid: 5 samples, 5 ok"), std::string::npos) << r.out;
  r = heartemu("dataset info " + path("ds"));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("present      5 (5 ok), 0 missing"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("circulation.R_AR_SYS  ["), std::string::npos) << r.out;
  // Four beats from the case's initial state are not a limit cycle: info says so, per sample.
  EXPECT_NE(r.out.find("limit cycle  0 of 5 ok samples reached it (not periodic, left out by train and compare: 0 1 2 3 4)"),
            std::string::npos) << r.out;
  r = heartemu("dataset export-csv " + path("ds") + " --out " + path("bio.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = test::slurp(path("bio.csv"));
  EXPECT_EQ(csv.rfind("sample,status,circulation.LV.EA,circulation.R_AR_SYS,circulation.T_HB,circulation.LV.TC,EDV_LA", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);
  r = heartemu("dataset export-csv " + path("ds") + " --series");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out.rfind("sample,t,", 0), 0u);
  EXPECT_GT(std::count(r.out.begin(), r.out.end(), '\n'), 500);
  // Input errors.
  EXPECT_EQ(heartemu("snapshots " + d + " --out " + path("x") + " --shard 3/2").status, 2);
  EXPECT_EQ(heartemu("snapshots " + d + " --out " + path("x") + " --ranks-per-sample 2").status, 2);
  EXPECT_EQ(heartemu("dataset validate " + path("nothing")).status, 2);
}

TEST_F(SnapshotsCli, ValidateDetectsTruncatedAndTamperedSamples) {
  const std::string d = file("d.toml", test::small_design(4));
  ASSERT_EQ(heartemu("snapshots " + d + " --out " + path("ds")).status, 0);
  const auto bio = test::all_biomarkers(path("ds"), 4);
  test::fs::resize_file(path("ds/samples/sample_000001.h5"), test::fs::file_size(path("ds/samples/sample_000001.h5")) / 3);
  ASSERT_TRUE(test::flip_stored_double(path("ds/samples/sample_000003.h5"), bio.at(3).at("pmax_LV")));
  Result r = heartemu("dataset validate " + path("ds"));
  EXPECT_EQ(r.status, 4) << r.out;
  EXPECT_NE(r.out.find("sample_000001.h5: corrupt"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("sample_000003.h5: corrupt: content checksum mismatch"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("INVALID"), std::string::npos);
  // A byte changed where no dataset value lives is still caught by the manifest's file checksum.
  ASSERT_EQ(heartemu("snapshots " + d + " --out " + path("ds")).status, 0);  // repairs both
  EXPECT_EQ(heartemu("dataset validate " + path("ds")).status, 0);
  std::string bytes = test::slurp(path("ds/samples/sample_000000.h5"));
  bytes.back() = static_cast<char>(bytes.back() ^ 0x80);
  test::write_text(path("ds/samples/sample_000000.h5"), bytes);
  r = heartemu("dataset validate " + path("ds"));
  EXPECT_EQ(r.status, 4) << r.out;
  EXPECT_NE(r.out.find("sample_000000.h5"), std::string::npos) << r.out;
  // Missing samples make the dataset incomplete.
  test::fs::remove(path("ds/samples/sample_000002.h5"));
  r = heartemu("dataset validate " + path("ds"));
  EXPECT_NE(r.out.find("sample_000002.h5: missing"), std::string::npos) << r.out;
}

TEST_F(SnapshotsCli, KilledAtARandomMomentThenResumedGivesTheCompleteDataset) {
  const std::string d = file("d.toml", test::small_design(10));
  ASSERT_EQ(heartemu("snapshots " + d + " --out " + path("reference") + " -q").status, 0);
  const auto reference = test::all_biomarkers(path("reference"), 10);
  std::random_device device;
  const unsigned seed = device();
  std::mt19937 rng(seed);
  const double delay = std::uniform_real_distribution<double>(0.02, 0.6)(rng);
  SCOPED_TRACE("kill after " + std::to_string(delay) + " s (seed " + std::to_string(seed) + ")");
  test::run_and_kill(test::heartemu_binary() + " snapshots " + d + " --out " + path("ds"), std::chrono::duration<double>(delay));
  Result r = heartemu("snapshots " + d + " --out " + path("ds"));
  ASSERT_EQ(r.status, 0) << r.err;
  r = heartemu("dataset validate " + path("ds"));
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;  // no leftover or unlisted file
  test::expect_identical(reference, test::all_biomarkers(path("ds"), 10));
  const Manifest m = parse_manifest(test::slurp(path("ds/manifest.json")));
  ASSERT_EQ(m.entries.size(), 10u);
  for (std::size_t i = 0; i < m.entries.size(); ++i) EXPECT_EQ(m.entries[i].index, static_cast<long long>(i));
}

TEST_F(SnapshotsCli, MergeUnitesShardFolders) {
  const std::string d = file("d.toml", test::small_design(5));
  ASSERT_EQ(heartemu("snapshots " + d + " --out " + path("a") + " --shard 0/2 -q").status, 0);
  ASSERT_EQ(heartemu("snapshots " + d + " --out " + path("b") + " --shard 1/2 -q").status, 0);
  EXPECT_EQ(heartemu("dataset validate " + path("a")).status, 4);
  Result r = heartemu("dataset merge " + path("a") + " " + path("b") + " --out " + path("m"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("5 of 5 samples"), std::string::npos) << r.out;
  EXPECT_EQ(heartemu("dataset validate " + path("m")).status, 0);
}

TEST_F(SnapshotsCli, CompareLeavesOutSamplesThatDidNotReachALimitCycle) {
  // Two lumped-heart samples of three beats at most: one with a loose limit-cycle tolerance (reached),
  // one with a tight one (not reached: its last beat is not the limit cycle's).
  const std::string points = file("p.csv", "circulation.cycle_tolerance\n0.5\n1e-9\n");
  const std::string d = file("d.toml", "[design]\nname = \"t_lc\"\ncase = \"" + std::string(HEARTEMU_SOURCE_DIR) +
                                           "/cases/lumped/rdq20_E.toml\"\nsampler = \"csv\"\npoints = \"" + points +
                                           "\"\n\n[fixed]\n\"circulation.max_beats\" = 3\n");
  ASSERT_EQ(heartemu("snapshots " + d + " --out " + path("ds") + " -q").status, 0);
  Result r = heartemu("dataset info " + path("ds"));
  EXPECT_NE(r.out.find("limit cycle  1 of 2 ok samples reached it (not periodic, left out by train and compare: 1)"),
            std::string::npos) << r.out;
  r = heartemu("compare " + std::string(HEARTEMU_SOURCE_DIR) + "/models/lumped_emulator.json " + path("ds") + " --out " + path("cmp"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("1 pairs (0 emulations failed, 1 FOM samples not periodic, left out)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("t_lc sample 1 left out: the FOM did not reach a limit cycle"), std::string::npos) << r.err;
  EXPECT_NE(test::slurp(path("cmp/compare.json")).find("\"left_out_not_periodic\": [\"t_lc sample 1\"]"), std::string::npos);
  // train leaves it out too: one periodic sample is not enough to train on, and it says why.
  const std::string spec = file("s.toml", "[emulator]\nname = \"t\"\n[chambers.LV]\n[chambers.RV]\n[chambers.LA]\n[chambers.RA]\n[training]\nadam_iterations = 1\n");
  r = heartemu("train " + spec + " --data " + path("ds") + " --out " + path("m.json"));
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("fewer than 2 ok samples that reached a limit cycle (1 did not"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace heartemu::training
