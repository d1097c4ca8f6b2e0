#pragma once
/// @file sensitivity.hpp
/// `heartemu sensitivity MODEL DESIGN.toml` (docs/emulators.md §5): Sobol indices of every
/// biomarker of the emulator over a parameter box. DESIGN.toml (a subset of the design format):
///   [design]  samples = 128 (N, base samples; a power of two)   bootstrap = 200   seed = 1
///   [fixed]   "circulation.R_AR_SYS" = 0.5                        (overrides of every query)
///   [[parameters]]  key = "lumped.rdq20.Koff"  min = 3.2  max = 5.0   (log = true: log-uniform)
/// N (d + 2) queries (sobol_indices.hpp); each query starts from the case's initial state. A box that
/// reaches beyond a model input's training range is run, with a warning (the emulator extrapolates).

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "surrogate/emulator_run.hpp"
#include "surrogate/sobol_indices.hpp"

namespace heartemu::surrogate {

struct SensitivityParameter {
  std::string key;
  double min = 0.0, max = 1.0;
  bool log = false;
};

struct SensitivitySpec {
  std::vector<SensitivityParameter> parameters;
  std::vector<std::string> fixed;
  std::size_t samples = 128;
  int bootstrap = 200;
  unsigned long long seed = 1;
  std::string label;  ///< the box file, for messages
};

SensitivitySpec load_sensitivity_spec(const std::string& path);
SensitivitySpec parse_sensitivity_spec(const std::string& text, const std::string& label);

struct SensitivityResult {
  std::vector<std::string> parameters;
  std::map<std::string, std::vector<SobolIndex>> indices;  ///< by biomarker
  int queries = 0;
  double wall_seconds = 0.0;
  std::vector<std::string> warnings;  ///< box edges beyond the training ranges
};

/// One warning per parameter (or fixed value) of `spec` beyond the training range of the model
/// input with its key ("KEY: the box [a, b] reaches beyond the training range [c, d]: ...").
std::vector<std::string> extrapolation_warnings(const EmulatorModel& model, const SensitivitySpec& spec);

/// The result's warnings are extrapolation_warnings (not printed here). The queries run on `threads` threads (query_parallel.hpp; 0: every hardware thread); the indices
/// do not depend on it beyond the lockstep Newton tolerance.
SensitivityResult run_sensitivity(const Emulator& emulator, const SensitivitySpec& spec, std::ostream& progress,
                                  int threads = 1);
/// sobol.json: {"parameters": [...], "queries": n, "warnings": [...], "indices": {biomarker: {key: {S1, S1_low, ...}}}}
std::string sensitivity_json(const SensitivityResult& r);
/// The report: one bar chart (S1 and ST with their intervals) per key biomarker; the warnings as notes.
std::string sensitivity_html(const SensitivityResult& r, const std::string& title);

}  // namespace heartemu::surrogate
