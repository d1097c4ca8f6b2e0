#pragma once
/// @file sample_file.hpp
/// One HDF5 file per sample of a dataset: the run.h5 layout of core/io/run_writer.hpp (case, resolved
/// case, parameters, last-beat series, biomarkers, solver statistics) plus a /sample group with the
/// sample's identity, outcome and provenance. Layout reference: docs/datasets.md.
///
///   /sample                      attributes: index, status, message, kind, design_name,
///                                design_sha256, case_sha256, host, ranks, attempt, wall_seconds,
///                                time_limit, start_time, end_time, content_sha256
///   /sample/point_names, /sample/point    the design's values for this sample
///   /sample/overrides            "key=value" applied to the base case (reproduces the run)
///
/// A failed sample has the same file with status != "ok", its message, and empty series and
/// biomarkers. `content_sha256` is the SHA-256 of the file's logical content (h5::content_sha256,
/// without that attribute): a truncated or altered file fails verify_sample_file.
///
/// Files are written atomically: to "<name>.part-<pid>", flushed to disk, then renamed.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/output_files.hpp"
#include "core/run_output.hpp"

namespace heartemu::training {

/// Outcomes of a sample.
inline constexpr const char* kStatusOk = "ok";
inline constexpr const char* kStatusFailed = "failed";    ///< solver failure (divergence, NaN)
inline constexpr const char* kStatusInvalid = "invalid";  ///< the sample's case does not validate
inline constexpr const char* kStatusTimeout = "timeout";  ///< exceeded the time limit per sample
inline constexpr const char* kStatusCrashed = "crashed";  ///< the sample's process died (signal, internal error)

struct SampleRecord {
  long long index = 0;
  std::string status = kStatusOk;
  std::string message;
  std::string kind;
  std::string design_name;
  std::string design_sha256;
  std::string case_sha256;
  std::vector<std::string> point_names;
  std::vector<double> point;
  std::vector<std::string> overrides;
  std::string host;
  long long ranks = 1;
  long long attempt = 1;
  double wall_seconds = 0.0;
  double time_limit = 0.0;
  std::string start_time;
  std::string end_time;
  std::string content_sha256;  ///< filled by write_sample_file and read_sample_record
};

/// The file name of sample `index` inside DATASET/samples: "sample_000042.h5".
std::string sample_file_name(long long index);

/// Writes run + record atomically at `path`; returns the SHA-256 of the file's bytes.
/// Throws std::runtime_error on an I/O failure.
std::string write_sample_file(const std::string& path, const RunOutput& run, const SampleRecord& record);

struct SampleCheck {
  bool ok = false;
  std::string problem;   ///< why it failed the check ("" when ok)
  SampleRecord record;   ///< when readable
  std::string file_sha256;
  std::uintmax_t bytes = 0;
};

/// Opens the file, recomputes its content hash and compares it with the stored one; also returns
/// the SHA-256 of the file's bytes. Never throws: problems are reported in the result.
SampleCheck verify_sample_file(const std::string& path);

/// Reads /sample. std::runtime_error when unreadable.
SampleRecord read_sample_record(const std::string& path);

struct SampleData {
  SampleRecord record;
  std::map<std::string, double> biomarkers;
  std::vector<std::string> parameter_names;
  std::vector<double> parameter_values;
  std::map<std::string, double> solver;
  ColumnTable series;  ///< empty unless asked for
};

SampleData read_sample(const std::string& path, bool with_series);

/// Whether the run reached its limit cycle (solver statistic "converged" of the circulation and
/// lumped kinds; true for kinds that do not report one). A non-periodic run (e.g. the lumped heart's
/// period-2 alternans at high contractility) has no limit-cycle biomarkers: its last beat is one of
/// several, so `train` and `compare` leave it out.
inline bool reached_limit_cycle(const SampleData& s) {
  const auto it = s.solver.find("converged");
  return it == s.solver.end() || it->second != 0.0;
}

}  // namespace heartemu::training
