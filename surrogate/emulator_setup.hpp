#pragma once
/// @file emulator_setup.hpp
/// The case an emulator query stands for: the model's base case with --set overrides, resolved and
/// validated by the emulated FOM kind's registry (so `heartemu run` of the same case with the same
/// overrides is the FOM answer), and what each emulated chamber takes from it.

#include <map>
#include <string>
#include <vector>

#include "fom/lumped/lumped_driver.hpp"
#include "surrogate/emulator_model.hpp"
#include "surrogate/latent_chamber.hpp"

namespace heartemu::surrogate {

struct EmulatedCase {
  lumped::LumpedSetup setup;
  std::vector<ChamberWall> walls;     ///< in model.chambers order
  std::vector<ChamberQuery> queries;  ///< in model.chambers order
  std::map<std::string, double> inputs;  ///< value of every model input
  std::vector<std::string> warnings;  ///< inputs outside their training range
  std::string resolved_case_text;
  std::vector<std::string> parameter_names;
  std::vector<double> parameter_values;
};

/// InputError when an override is malformed, names an unknown key or a value out of range, or when
/// the case is not of the model's kind.
EmulatedCase emulated_case(const EmulatorModel& model, const std::vector<std::string>& overrides);

/// emulated_case for many queries of one model: the base case is parsed once and the registry is
/// declared once per layout (lumped::registry_layout), which is ~0.2 ms of each query's ~1 ms of
/// set-up. The same result as emulated_case; resolved_case_text is left empty when `case_text` is
/// false (batch rows do not need it). `model` must be the one the builder was made for. Not
/// thread-safe: one per thread (each Emulator has its own).
class EmulatedCaseBuilder {
 public:
  explicit EmulatedCaseBuilder(const EmulatorModel& model);
  EmulatedCase build(const EmulatorModel& model, const std::vector<std::string>& overrides, bool case_text = true);

 private:
  RawCase base_;
  std::map<std::string, ParameterRegistry> registries_;  ///< by layout
};

/// The registry of the model's kind for its base case (keys, units, ranges, meanings).
ParameterRegistry emulated_registry(const EmulatorModel& model);

}  // namespace heartemu::surrogate
