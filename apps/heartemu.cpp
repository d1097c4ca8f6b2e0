// heartemu: whole-heart simulation and emulation. This file only parses the command line; every
// subcommand is a library function in commands.cpp. Exit status: 0 ok, 2 input error, 3 solver
// failure, 1 internal error.
#include <CLI/CLI.hpp>

#include <iostream>

#include "apps/commands.hpp"
#include "apps/emulator_commands.hpp"
#include "apps/mesh_commands.hpp"
#include "apps/workflow_commands.hpp"
#include "core/errors.hpp"
#include "core/version.hpp"

int main(int argc, char** argv) {
  using namespace heartemu;
  CLI::App cli{"heartemu: whole-heart full-order models and emulators (Zingaro et al. chain)"};
  cli.require_subcommand(1);
  cli.set_version_flag("--version", std::string(kVersion) + " (" + kGitDescribe + ")");

  app::RunOptions run;
  auto* run_cmd = cli.add_subcommand("run", "Run a case and write the output contract into --out");
  run_cmd->add_option("case", run.case_path, "Case file (TOML); omitted: the embedded default case");
  run_cmd->add_option("--set", run.overrides, "Override a parameter: --set key=value (repeatable)");
  run_cmd->add_option("--out", run.out_dir, "Output directory (default out/<case name>)");
  run_cmd->add_flag("--quiet,-q", run.quiet, "Print nothing on success");

  auto* case_cmd = cli.add_subcommand("case", "Inspect case files and parameters");
  case_cmd->require_subcommand(1);
  std::string prefix;
  auto* keys_cmd = case_cmd->add_subcommand("keys", "List parameter keys (with unit, default, range)");
  keys_cmd->add_option("prefix", prefix, "Only keys starting with this prefix");
  std::string kind;
  std::vector<std::string> template_overrides;
  auto* template_cmd = case_cmd->add_subcommand("template", "Print a documented case with every key");
  template_cmd->add_option("kind", kind, "Case kind, e.g. circulation")->required();
  template_cmd->add_option("--set", template_overrides, "Structural choice, e.g. circulation.network=open_loop");
  std::string check_path;
  std::vector<std::string> check_overrides;
  auto* check_cmd = case_cmd->add_subcommand("check", "Validate a case file without running it");
  check_cmd->add_option("file", check_path, "Case file")->required();
  check_cmd->add_option("--set", check_overrides, "Override a parameter: --set key=value");

  // Designs, ensembles and datasets (apps/workflow_commands.cpp; docs/datasets.md, docs/cluster.md).
  auto* design_cmd = cli.add_subcommand("design", "Parameter designs: sample points, check a design");
  design_cmd->require_subcommand(1);
  std::string design_path, samples_out;
  auto* sample_cmd = design_cmd->add_subcommand("sample", "Write the design's sample points as CSV");
  sample_cmd->add_option("design", design_path, "Design file (TOML)")->required();
  sample_cmd->add_option("--out", samples_out, "CSV file (default: standard output)");
  auto* design_check_cmd = design_cmd->add_subcommand("check", "Validate a design against its case's parameters");
  design_check_cmd->add_option("design", design_path, "Design file (TOML)")->required();

  app::SnapshotsOptions snap;
  auto* snapshots_cmd = cli.add_subcommand(
      "snapshots", "Run the design's FOM case for every sample into a dataset (resumable; under mpirun: MPI ensemble)");
  snapshots_cmd->add_option("design", snap.design_path, "Design file (TOML)")->required();
  snapshots_cmd->add_option("--out", snap.out_dir, "Dataset folder (created; rerun the same command to resume)")
      ->required();
  snapshots_cmd->add_option("--ranks-per-sample", snap.ranks_per_sample, "MPI ranks per sample group (default 1)");
  snapshots_cmd->add_option("--shard", snap.shard, "Run only samples with index % N == i (job arrays): i/N");
  snapshots_cmd->add_flag("--retry-failed", snap.retry_failed, "Rerun samples recorded as failed");
  snapshots_cmd->add_option("--time-limit", snap.time_limit, "Seconds per sample (overrides the design; 0 = none)");
  snapshots_cmd->add_flag("--in-process", snap.in_process,
                          "Run samples in this process (no time limit, no crash isolation)");
  snapshots_cmd->add_flag("--quiet,-q", snap.quiet, "Print no summary");

  auto* dataset_cmd = cli.add_subcommand("dataset", "Inspect, validate, merge and export snapshot datasets");
  dataset_cmd->require_subcommand(1);
  std::string dataset_dir, dataset_out;
  std::vector<std::string> merge_inputs;
  bool export_series = false;
  auto* info_cmd = dataset_cmd->add_subcommand("info", "Summary of a dataset");
  info_cmd->add_option("dataset", dataset_dir, "Dataset folder")->required();
  auto* validate_cmd = dataset_cmd->add_subcommand("validate", "Verify every sample (exit 4 if any is missing or corrupt)");
  validate_cmd->add_option("dataset", dataset_dir, "Dataset folder")->required();
  auto* merge_cmd = dataset_cmd->add_subcommand("merge", "Unite datasets of the same design into --out");
  merge_cmd->add_option("inputs", merge_inputs, "Dataset folders")->required();
  merge_cmd->add_option("--out", dataset_out, "Target dataset folder")->required();
  auto* export_cmd = dataset_cmd->add_subcommand("export-csv", "Parameters and biomarkers (or --series) as CSV");
  export_cmd->add_option("dataset", dataset_dir, "Dataset folder")->required();
  export_cmd->add_option("--out", dataset_out, "CSV file (default: standard output)");
  export_cmd->add_flag("--series", export_series, "Last-beat series in long format instead of biomarkers");

  // Meshes (apps/mesh_commands.cpp; docs/geometry.md).
  auto* mesh_cmd = cli.add_subcommand("mesh", "Generate or import meshes: XDMF + mesh_info.json");
  mesh_cmd->require_subcommand(1);
  app::MeshGenerateOptions mesh_gen;
  auto* mesh_generate_cmd = mesh_cmd->add_subcommand("generate", "Build the mesh of a mesh case into --out");
  mesh_generate_cmd->add_option("case", mesh_gen.case_path, "Mesh case (TOML, kind = \"mesh\")")->required();
  mesh_generate_cmd->add_option("--set", mesh_gen.overrides, "Override a parameter: --set mesh.h=0.5 (repeatable)");
  mesh_generate_cmd->add_option("--out", mesh_gen.out_dir, "Output directory (default out/<case name>)");
  mesh_generate_cmd->add_flag("--quiet,-q", mesh_gen.quiet, "Print nothing on success");
  auto* mesh_template_cmd = mesh_cmd->add_subcommand("template", "Print a documented mesh case with every key");

  // Emulators (apps/emulator_commands.cpp; docs/emulators.md).
  app::TrainCommandOptions train_opt;
  auto* train_cmd = cli.add_subcommand("train", "Train an emulator on a snapshot dataset (libtorch)");
  train_cmd->add_option("spec", train_opt.spec, "Training spec (TOML)")->required();
  train_cmd->add_option("--data", train_opt.data, "Training dataset folder")->required();
  train_cmd->add_option("--out", train_opt.out, "Model file to write (JSON)")->required();
  train_cmd->add_option("--test", train_opt.test, "Held-out dataset: its closed-loop errors go into the model file");
  train_cmd->add_flag("--quiet,-q", train_opt.quiet, "Print no progress");
  train_cmd->add_flag("--resume", train_opt.resume,
                      "Continue an interrupted training of the same spec and dataset from MODEL.resume/");
  train_cmd->add_option("--time-limit", train_opt.time_limit_seconds,
                        "Wall-clock seconds after which the training stops at its next checkpoint, resumable "
                        "(exit status 5; then --resume)")
      ->check(CLI::NonNegativeNumber);
  train_cmd->add_option("--closed-loop-from", train_opt.closed_loop_from,
                        "MODEL.before_closed_loop of this spec's earlier stages (another closed_loop_fit_* setting): "
                        "run the closed-loop fit alone from it")
      ->check(CLI::ExistingFile);
  app::QueryCommandOptions query_opt;
  auto* query_cmd = cli.add_subcommand("query", "Run an emulator (live 0D circulation) and write the output contract");
  query_cmd->add_option("model", query_opt.model, "Model file")->required();
  query_cmd->add_option("--set", query_opt.overrides, "Override a parameter: --set key=value (repeatable)");
  query_cmd->add_option("--out", query_opt.out_dir, "Output directory (default out/query_<model>)");
  query_cmd->add_option("--samples", query_opt.samples, "CSV of points (header: keys): one row of biomarkers per sample");
  query_cmd->add_flag("--describe", query_opt.describe, "Print the model's inputs and emulated case as JSON");
  query_cmd->add_option("--backend", query_opt.backend, "Network evaluation: eigen (default) or torch");
  query_cmd->add_option("--threads", query_opt.threads, "Threads for --samples (default 0: every hardware thread)")->check(CLI::NonNegativeNumber);
  query_cmd->add_flag("--no-cycle-extrapolation", query_opt.no_cycle_extrapolation,
                      "Run every beat to the limit cycle, without the jump along its slowest mode (as the FOM)");
  query_cmd->add_flag("--quiet,-q", query_opt.quiet, "Print nothing on success but warnings (stderr)");
  app::CalibrateCommandOptions calibrate_opt;
  auto* calibrate_cmd = cli.add_subcommand("calibrate", "Fit emulator inputs to biomarker targets (Nelder-Mead, multi-start)");
  calibrate_cmd->add_option("model", calibrate_opt.model, "Model file")->required();
  calibrate_cmd->add_option("targets", calibrate_opt.targets, "Targets (TOML)")->required();
  calibrate_cmd->add_option("--set", calibrate_opt.overrides, "Fixed override of every query: --set key=value");
  calibrate_cmd->add_option("--out", calibrate_opt.out_dir, "Output directory (default out/calibrate_<targets>)");
  calibrate_cmd->add_flag("--verify", calibrate_opt.verify, "Run the FOM at the best parameters and compare");
  calibrate_cmd->add_flag("--quiet,-q", calibrate_opt.quiet, "Print nothing on success");
  app::SensitivityCommandOptions sensitivity_opt;
  sensitivity_opt.bootstrap = -1;
  auto* sensitivity_cmd = cli.add_subcommand("sensitivity", "Sobol indices (Saltelli, bootstrap) of every biomarker");
  sensitivity_cmd->add_option("model", sensitivity_opt.model, "Model file")->required();
  sensitivity_cmd->add_option("design", sensitivity_opt.design, "Parameter box (TOML)")->required();
  sensitivity_cmd->add_option("--out", sensitivity_opt.out_dir, "Output directory (default out/sensitivity_<design>)");
  sensitivity_cmd->add_option("--bootstrap", sensitivity_opt.bootstrap, "Bootstrap resamples (default: the design's, 200)");
  sensitivity_cmd->add_option("--threads", sensitivity_opt.threads, "Threads (default 0: every hardware thread)")
      ->check(CLI::NonNegativeNumber);
  sensitivity_cmd->add_flag("--quiet,-q", sensitivity_opt.quiet, "Print nothing on success but warnings (stderr)");
  app::CompareCommandOptions compare_opt;
  auto* compare_cmd = cli.add_subcommand("compare", "Errors of run A against run B, or of a model against a dataset");
  compare_cmd->add_option("a", compare_opt.a, "Run folder, or model file")->required();
  compare_cmd->add_option("b", compare_opt.b, "Run folder, or dataset folder")->required();
  compare_cmd->add_option("--out", compare_opt.out_dir, "Output directory (default out/compare)");
  compare_cmd->add_flag("--test-split", compare_opt.test_split, "Model vs its own dataset: only the test split");
  compare_cmd->add_flag("--quiet,-q", compare_opt.quiet, "Print nothing on success");

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli.exit(e);
    return code == 0 ? 0 : kExitInputError;
  }
  if (*run_cmd) return app::run_case(run, std::cout, std::cerr);
  if (*keys_cmd) return app::case_keys(prefix, std::cout, std::cerr);
  if (*template_cmd) return app::case_template(kind, template_overrides, std::cout, std::cerr);
  if (*check_cmd) return app::case_check(check_path, check_overrides, std::cout, std::cerr);
  if (*sample_cmd) return app::design_sample(design_path, samples_out, std::cout, std::cerr);
  if (*design_check_cmd) return app::design_check(design_path, std::cout, std::cerr);
  if (*snapshots_cmd) return app::snapshots(snap, std::cout, std::cerr);
  if (*info_cmd) return app::dataset_info(dataset_dir, std::cout, std::cerr);
  if (*validate_cmd) return app::dataset_validate(dataset_dir, std::cout, std::cerr);
  if (*merge_cmd) return app::dataset_merge(dataset_out, merge_inputs, std::cout, std::cerr);
  if (*export_cmd) return app::dataset_export_csv(dataset_dir, dataset_out, export_series, std::cout, std::cerr);
  if (*mesh_generate_cmd) return app::mesh_generate(mesh_gen, std::cout, std::cerr);
  if (*mesh_template_cmd) return app::mesh_template(std::cout, std::cerr);
  if (*train_cmd) return app::emulator_train(train_opt, std::cout, std::cerr);
  if (*query_cmd) return app::emulator_query(query_opt, std::cout, std::cerr);
  if (*calibrate_cmd) return app::emulator_calibrate(calibrate_opt, std::cout, std::cerr);
  if (*sensitivity_cmd) return app::emulator_sensitivity(sensitivity_opt, std::cout, std::cerr);
  if (*compare_cmd) return app::emulator_compare(compare_opt, std::cout, std::cerr);
  return kExitInputError;
}
