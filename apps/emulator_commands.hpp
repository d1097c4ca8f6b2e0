#pragma once
/// @file emulator_commands.hpp
/// The emulator subcommands (docs/emulators.md, docs/cli.md): train, query, calibrate, sensitivity,
/// compare. Each returns the exit status (0 ok, 2 input error, 3 solver failure).

#include <ostream>
#include <string>
#include <vector>

namespace heartemu::app {

struct TrainCommandOptions {
  std::string spec, data, out, test;
  bool quiet = false;
  bool resume = false;              ///< continue from MODEL.resume/ (TrainSpec::resume)
  double time_limit_seconds = -1.0;  ///< stop resumably after this wall time (TrainSpec::time_limit_seconds)
  std::string closed_loop_from;      ///< run the closed-loop fit alone from this file (TrainSpec::closed_loop_from)
};
/// Exit status of `heartemu train` stopped at its --time-limit (the state is kept: rerun with --resume).
inline constexpr int kExitTrainingStopped = 5;
int emulator_train(const TrainCommandOptions& o, std::ostream& out, std::ostream& err);

struct QueryCommandOptions {
  std::string model;
  std::vector<std::string> overrides;
  std::string out_dir;
  std::string samples;  ///< CSV of points (header: keys; optional first column "sample")
  bool describe = false;
  std::string backend = "eigen";
  int threads = 0;  ///< for --samples; 0: every hardware thread
  bool no_cycle_extrapolation = false;  ///< QueryOptions::extrapolate_limit_cycle = false
  bool quiet = false;
};
int emulator_query(const QueryCommandOptions& o, std::ostream& out, std::ostream& err);

struct CalibrateCommandOptions {
  std::string model, targets, out_dir;
  std::vector<std::string> overrides;  ///< fixed overrides (added to the spec's `set`)
  bool verify = false;
  bool quiet = false;
};
int emulator_calibrate(const CalibrateCommandOptions& o, std::ostream& out, std::ostream& err);

struct SensitivityCommandOptions {
  std::string model, design, out_dir;
  int bootstrap = 200;
  int threads = 0;  ///< 0: every hardware thread
  bool quiet = false;
};
int emulator_sensitivity(const SensitivityCommandOptions& o, std::ostream& out, std::ostream& err);

struct CompareCommandOptions {
  std::string a, b, out_dir;
  bool test_split = false;
  bool quiet = false;
};
int emulator_compare(const CompareCommandOptions& o, std::ostream& out, std::ostream& err);

}  // namespace heartemu::app
