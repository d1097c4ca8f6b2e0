#pragma once
/// @file compare.hpp
/// `heartemu compare A B` (docs/emulators.md §6): per-biomarker absolute and relative errors (mean,
/// max over the pairs) and relative L2 errors of the last-beat traces, between two runs (output
/// folders of `heartemu run` or `query`) or between an emulator and the samples of a dataset.
/// A is the candidate, B the reference: rel = |a − b| / |b|, trace error ||a − b||₂ / ||b||₂ with a
/// interpolated linearly onto b's times.

#include <map>
#include <string>
#include <vector>

#include "core/output_files.hpp"
#include "surrogate/emulator_run.hpp"

namespace heartemu::surrogate {

struct RunData {
  std::string label;
  std::map<std::string, double> biomarkers;
  ColumnTable series;  ///< may be empty (then no trace errors)
  bool extrapolated = false;  ///< an emulator input was outside its training range (QueryResult::warnings)
  bool periodic = true;       ///< the run reached its limit cycle (an emulator query: QueryResult::converged)
};

struct RunPair {
  RunData a;  ///< candidate (emulator, run A)
  RunData b;  ///< reference (FOM, run B)
};

struct ErrorStats {
  double mean_abs = 0.0, max_abs = 0.0, mean_rel = 0.0, max_rel = 0.0;
  int count = 0;
};

struct Comparison {
  std::map<std::string, ErrorStats> biomarkers;
  std::map<std::string, ErrorStats> traces;  ///< relative L2 (mean_rel/max_rel)
  std::vector<RunPair> pairs;
  int failed = 0;  ///< pairs whose candidate has no biomarkers (an emulation that failed)
  /// FOM samples left out: runs that did not reach a limit cycle (training::reached_limit_cycle).
  std::vector<std::string> left_out;
  /// Pairs whose candidate extrapolated (RunData::extrapolated), and the biomarker errors of the others.
  std::vector<std::string> extrapolated;
  std::map<std::string, ErrorStats> biomarkers_in_range;
  /// Pairs whose candidate did not reach a limit cycle (its recorded beat is one of several).
  std::vector<std::string> candidate_not_periodic;
};

/// Reads biomarkers.json and series.csv of a run folder. InputError when biomarkers.json is missing.
RunData read_run(const std::string& directory);
/// Emulates one FOM sample (its overrides) and pairs it with the FOM's biomarkers and series.
RunPair emulate_sample(const Emulator& emulator, const std::vector<std::string>& overrides,
                       const std::map<std::string, double>& fom_biomarkers, const ColumnTable& fom_series,
                       const std::string& label);
/// Every ok sample of a dataset (or, with `test_split_only` and the model's own training dataset,
/// only the samples its training held out as test split), emulated and compared with the FOM
/// (compare_pairs); `left_out` names the samples whose FOM did not reach a limit cycle (their last
/// beat is one of several: no biomarkers to compare with).
Comparison compare_with_dataset(const Emulator& emulator, const std::string& dataset, bool test_split_only);

Comparison compare_pairs(const std::vector<RunPair>& pairs);
/// "<biomarker>.mean_rel", ".max_rel", "trace.<column>.max_rel", ... into `into`.
void store_errors(const Comparison& c, std::map<std::string, double>& into);
/// One line: max relative errors of the key biomarkers (EDV ESV SV pmax of LV RV, Qmax AV PV).
std::string summary_line(const Comparison& c);
/// The key biomarkers of the accuracy requirement.
const std::vector<std::string>& key_biomarkers();
/// compare.json: {"pairs": n, "biomarkers": {name: {mean_abs, max_abs, mean_rel, max_rel}}, "traces": {...}}
std::string comparison_json(const Comparison& c);
/// A self-contained HTML page: tables, and the PV loops of the first pairs.
std::string comparison_html(const Comparison& c, const std::string& title);
/// Writes DIR/compare.json and DIR/compare.html.
void write_comparison(const std::string& directory, const Comparison& c, const std::string& title);

}  // namespace heartemu::surrogate
