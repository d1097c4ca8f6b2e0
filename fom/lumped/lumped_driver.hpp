#pragma once
/// @file lumped_driver.hpp
/// The `lumped` case kind: the Regazzoni 2022 closed loop (fom/circulation) with its four
/// elastance chambers replaced by RDQ20-driven one-fibre chambers (rdq20_chamber.hpp), run to its
/// limit cycle and written into the output contract with its report.
///
/// The same setup is available to tests and benchmarks without the CLI: lumped_setup() resolves a
/// case text (with --set-style overrides) exactly as `heartemu run` does, build_lumped_heart()
/// assembles the network and its initial state, run_lumped() runs the beats.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/case_kind.hpp"
#include "fom/circulation/circulation_parameters.hpp"
#include "fom/circulation/time_integration.hpp"
#include "fom/lumped/block_preconditioner.hpp"
#include "fom/lumped/lumped_parameters.hpp"
#include "fom/lumped/partitioned_scheme.hpp"
#include "fom/lumped/rdq20_chamber.hpp"

namespace heartemu::lumped {

CaseKind lumped_case_kind();

/// All parameters of a lumped case.
struct LumpedSetup {
  circulation::NetworkDescription description;
  circulation::CirculationParameters circulation;
  LumpedParameters lumped;
};

/// Declares the lumped kind's keys for a raw case (used by the case kind and by lumped_setup).
void declare_lumped_parameters(const RawCase& raw, ParameterRegistry& registry);
/// What the declared keys depend on (the circulation network and the chambers' RDQ20 set names):
/// cases with the same layout declare the same registry (lets a caller declare it once).
std::string registry_layout(const RawCase& raw);
/// Reads a resolved lumped case.
LumpedSetup read_lumped_setup(const RawCase& raw, const ParameterValues& values);
/// Parses `case_text` (a TOML case of kind "lumped"), applies `overrides` ("key=value"), validates
/// and reads it. InputError as `heartemu run` would report it.
LumpedSetup lumped_setup(const std::string& case_text, const std::vector<std::string>& overrides = {},
                         const std::string& label = "lumped.toml");
/// The same from a case file.
LumpedSetup lumped_setup_from_file(const std::string& path, const std::vector<std::string>& overrides = {});

/// The assembled model: the network (chambers replaced) and its initial state.
struct LumpedHeart {
  std::map<std::string, std::shared_ptr<const Rdq20Chamber>> chambers;
  std::unique_ptr<circulation::Network> network;
  std::vector<double> initial_state;
  circulation::IntegrationSettings settings;  ///< CVODE with GMRES and `preconditioner` (or dense)
  std::shared_ptr<BlockPreconditioner> preconditioner;  ///< null with the dense solver
  /// The fixed-step scheme (lumped.integrator = "partitioned"); null with CVODE. run_lumped uses it
  /// at settings.dt = lumped.dt.
  std::shared_ptr<PartitionedScheme> partitioned;
};
/// Paces (or fetches from the cache) the calcium transients and builds the model.
LumpedHeart build_lumped_heart(const LumpedSetup& setup);

struct LumpedRun {
  circulation::BeatRunResult beats;
  std::map<std::string, double> biomarkers;
};
/// Runs the beats to the limit cycle and computes the biomarkers of the last beat.
LumpedRun run_lumped(const LumpedHeart& heart, const circulation::BeatProgress& progress = {});
/// The same from the state y0 at t = 0 with these settings (benchmarks, restarts).
LumpedRun run_lumped(const LumpedHeart& heart, const std::vector<double>& y0,
                     const circulation::IntegrationSettings& settings,
                     const circulation::BeatProgress& progress = {});

}  // namespace heartemu::lumped
