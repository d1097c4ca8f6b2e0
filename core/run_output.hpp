#pragma once
/// @file run_output.hpp
/// What every run, full-order or emulated, hands to the output writer (architecture.md §7):
///   OUT/biomarkers.json  OUT/series.csv  OUT/run.h5  OUT/report.html  (OUT/fields/ for 3D runs)

#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "core/output_files.hpp"
#include "core/report/html_report.hpp"

namespace heartemu {

struct RunOutput {
  std::string kind;                 ///< case kind, e.g. "circulation"
  std::string case_path;            ///< case file as given ("" for none)
  std::string case_text;            ///< the case file as written
  std::vector<std::string> overrides;  ///< --set assignments, in order
  std::string resolved_case_text;   ///< every key with its value (reproduces the run)
  std::vector<std::string> parameter_names;   ///< numeric parameters, registry order
  std::vector<double> parameter_values;
  ColumnTable series;               ///< last heartbeat (or the whole run for cell protocols)
  std::map<std::string, double> biomarkers;
  std::map<std::string, double> solver_statistics;  ///< e.g. beats, steps, rhs_evaluations
  std::map<std::string, std::vector<double>> extra_series;  ///< e.g. cycle change per beat
  std::string start_time;           ///< ISO 8601 UTC
  std::string end_time;
  int ranks = 1;
  /// This process's MPI rank: under mpirun only rank 0 writes the output files and prints the summary
  /// (set by kinds that run on MPI_COMM_WORLD; the others run serially on each process).
  int rank = 0;
  report::ReportPage report;
  /// Optional: writes the 3D fields of the run into OUT/fields (called by the CLI after the contract files).
  std::function<void(const std::string& fields_directory)> write_fields;
};

/// The current time as ISO 8601 UTC ("2026-12-12T21:31:09Z").
std::string utc_now();

}  // namespace heartemu
