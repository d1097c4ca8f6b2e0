#pragma once
/// @file case_kind.hpp
/// A case kind is what a case file's `kind` names: it declares the parameters that a given raw case
/// has (they may depend on structural choices such as the network preset) and runs it into the
/// output contract. New full-order models and emulators plug in by adding a kind.

#include <functional>
#include <string>
#include <vector>

#include "core/case_file.hpp"
#include "core/parameter_registry.hpp"
#include "core/progress.hpp"
#include "core/run_output.hpp"

namespace heartemu {

struct CaseKind {
  std::string name;
  std::string description;
  /// Declares the parameters of `raw` (structural keys such as a preset are read from it first).
  std::function<void(const RawCase& raw, ParameterRegistry& registry)> declare;
  /// Runs a validated case. Throws SolverError on numerical failure.
  std::function<RunOutput(const RawCase& raw, const ParameterValues& values, ProgressLine& progress)> run;
  /// Variants listed by `heartemu case keys` and `template` (e.g. "circulation.network=open_loop").
  std::vector<std::string> variants;
  /// One example row of each array of tables (e.g. "ep.sites[0].name=site0"): a raw case without rows
  /// declares none of the row's keys, so `case keys` and `case template` apply these to list them.
  std::vector<std::string> array_examples;
};

/// Numeric parameters (real and integer) in registry order, for run.h5 and designs.
void numeric_parameter_vector(const ParameterRegistry& registry, const ParameterValues& values,
                              std::vector<std::string>& names, std::vector<double>& numbers);

}  // namespace heartemu
