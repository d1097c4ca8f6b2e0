// End to end: `heartemu mesh generate` on the shipped cases writes the mesh, mesh_info.json (whose
// volumes match the analytic Land LV values within 1 %), the pictures and the resolved case; bad
// keys and values exit with status 2 and write nothing.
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
using heartemu::test_support::json_number_after;

const std::string kCases = std::string(HEARTEMU_SOURCE_DIR) + "/cases/mesh/";

}  // namespace

TEST(MeshGenerateCli, LandLvWritesMeshInfoAndFields) {
  const fs::path out = fs::path(HEARTEMU_BINARY_DIR) / "test_output" / "cli_land_lv";
  fs::remove_all(out);
  ASSERT_EQ(run("mesh generate " + kCases + "land_lv.toml --set fibers.method=ldrb --out " + out.string()), 0);
  for (const char* f : {"mesh.xdmf", "mesh.h5", "mesh.msh", "mesh_info.json", "preview.svg", "preview_fibers.svg",
                        "case.toml"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string info = read(out / "mesh_info.json");
  EXPECT_GT(json_number_after(info, "\"n_cells\""), 10000);
  EXPECT_NEAR(json_number_after(info, R"("cavity_volume_mL": \{"LV")"), 2.49213, 0.01 * 2.49213);
  EXPECT_NEAR(json_number_after(info, R"("region_volume_mL": \{"LV")"), 3.23473, 0.01 * 3.23473);
  EXPECT_GT(json_number_after(info, "\"min_dihedral_angle_deg\""), 5.0);
  EXPECT_NE(read(out / "mesh.xdmf").find("Name=\"fiber\" AttributeType=\"Vector\""), std::string::npos);
}

TEST(MeshGenerateCli, SlabAndBiventricleCases) {
  const fs::path out = fs::path(HEARTEMU_BINARY_DIR) / "test_output" / "cli_slab";
  ASSERT_EQ(run("mesh generate " + kCases + "niederer_slab.toml --out " + out.string()), 0);
  const std::string info = read(out / "mesh_info.json");
  EXPECT_NEAR(json_number_after(info, R"("region_volume_mL": \{"slab")"), 0.42, 1e-12);  // 20 × 7 × 3 mm³
  EXPECT_EQ(json_number_after(info, "\"n_cells\""), 6 * 40 * 14 * 6);
  const fs::path biv = fs::path(HEARTEMU_BINARY_DIR) / "test_output" / "cli_biv";
  ASSERT_EQ(run("mesh generate " + kCases + "biventricle.toml --set mesh.h=2 --out " + biv.string()), 0);
  EXPECT_GT(json_number_after(read(biv / "mesh_info.json"), R"("RV")"), 0.0);
}

TEST(MeshGenerateCli, InputErrorsExitTwo) {
  const fs::path out = fs::path(HEARTEMU_BINARY_DIR) / "test_output" / "cli_bad";
  fs::remove_all(out);
  EXPECT_EQ(run("mesh generate " + kCases + "land_lv.toml --set mesh.hh=1 --out " + out.string()), 2);
  EXPECT_EQ(run("mesh generate " + kCases + "land_lv.toml --set mesh.h=0 --out " + out.string()), 2);
  EXPECT_EQ(run("mesh generate " + kCases + "land_lv.toml --set mesh.kind=torus --out " + out.string()), 2);
  EXPECT_EQ(run("mesh generate " + kCases + "land_lv.toml --set mesh.lv.endo_rs=12 --out " + out.string()), 2);
  EXPECT_EQ(run("mesh generate " + kCases + "import_msh.toml --out " + out.string()), 2);  // heart.msh absent
  EXPECT_EQ(run("mesh generate " + kCases + "niederer_slab.toml --set fibers.method=ldrb --out " + out.string()), 2);
  EXPECT_EQ(run("mesh generate /nonexistent.toml --out " + out.string()), 2);
  EXPECT_FALSE(fs::exists(out / "mesh_info.json"));
}
