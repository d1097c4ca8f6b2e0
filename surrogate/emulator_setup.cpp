#include "surrogate/emulator_setup.hpp"

#include <cmath>

#include "core/case_file.hpp"
#include "core/case_kind.hpp"
#include "core/errors.hpp"
#include "core/text_format.hpp"

namespace heartemu::surrogate {

namespace {
RawCase base_case(const EmulatorModel& model) {
  if (model.kind != "lumped") throw InputError("emulator " + model.name + ": kind \"" + model.kind + "\" is not supported");
  return parse_case_text(model.base_case, model.case_label);
}

RawCase with_overrides(const EmulatorModel& model, RawCase raw, const std::vector<std::string>& overrides) {
  for (const auto& o : overrides) raw.apply_override(o);
  if (raw.kind != model.kind) {
    throw InputError(raw.label() + ": kind: expected \"" + model.kind + "\", got \"" + raw.kind + "\"");
  }
  return raw;
}
}  // namespace

ParameterRegistry emulated_registry(const EmulatorModel& model) {
  const RawCase raw = with_overrides(model, base_case(model), {});
  ParameterRegistry registry;
  lumped::declare_lumped_parameters(raw, registry);
  return registry;
}

EmulatedCase emulated_case(const EmulatorModel& model, const std::vector<std::string>& overrides) {
  return EmulatedCaseBuilder(model).build(model, overrides);
}

EmulatedCaseBuilder::EmulatedCaseBuilder(const EmulatorModel& model) : base_(base_case(model)) {}

EmulatedCase EmulatedCaseBuilder::build(const EmulatorModel& model, const std::vector<std::string>& overrides,
                                        bool case_text) {
  const RawCase raw = with_overrides(model, base_, overrides);
  const std::string layout = lumped::registry_layout(raw);
  auto it = registries_.find(layout);
  if (it == registries_.end()) {
    ParameterRegistry registry;
    lumped::declare_lumped_parameters(raw, registry);
    it = registries_.emplace(layout, std::move(registry)).first;
  }
  const ParameterRegistry& registry = it->second;
  const ParameterValues values = resolve_case(raw, registry);
  EmulatedCase ec;
  ec.setup = lumped::read_lumped_setup(raw, values);
  if (case_text) ec.resolved_case_text = resolved_case_text(model.kind, registry, values);
  numeric_parameter_vector(registry, values, ec.parameter_names, ec.parameter_values);
  for (const auto& in : model.inputs) {
    const double v = values.real(in.key);
    ec.inputs[in.key] = v;
    const double tol = 1e-9 * std::max(std::abs(in.min), std::abs(in.max));
    if (v < in.min - tol || v > in.max + tol) {
      ec.warnings.push_back(in.key + " = " + format_number(v) + " is outside the training range [" +
                            format_number(in.min) + ", " + format_number(in.max) + "]: the emulator extrapolates");
    }
  }
  {
    // Before the calcium transients are paced (a new T_HB would pace the ionic models for seconds).
    const double T = ec.setup.circulation.T_HB;
    const long steps = std::lround(T / model.dt);
    if (std::abs(steps * model.dt - T) > 1e-9 * T) {
      throw InputError("circulation.T_HB = " + format_number(T) + " s is not a multiple of the emulator step " +
                       format_number(model.dt) + " s");
    }
  }
  if (ec.setup.lumped.LV_segment_coupling == "series") {
    throw InputError("emulator " + model.name + ": lumped.LV_segment_coupling = \"series\" is not emulated (the segments "
                     "would not share one stretch); use \"shared\"");
  }
  for (const auto& net : model.chambers) {
    const auto it = ec.setup.lumped.chambers.find(net.name);
    if (it == ec.setup.lumped.chambers.end()) throw InputError("emulator " + model.name + ": case has no chamber " + net.name);
    ChamberWall w;
    w.geometry = it->second.geometry;
    w.passive = it->second.passive;
    w.passive.C_c = ec.setup.lumped.compression_C;
    w.passive.k_c = ec.setup.lumped.compression_k;
    w.passive.lambda_c = ec.setup.lumped.compression_lambda;
    w.rdq20 = ec.setup.lumped.chamber_rdq20(net.name);
    w.lengthening_detachment = !(net.name == "LV" && ec.setup.lumped.LV_lengthening_detachment == "none");
    ec.walls.push_back(w);
    ChamberQuery q;
    for (const auto& key : net.theta) {
      const ModelInput* in = model.input(key);
      if (!in) throw InputError("emulator " + model.name + ": theta key " + key + " is not a model input");
      q.theta_normalized.push_back(normalize_input(values.real(key), in->min, in->max));
    }
    for (const auto& a : net.activation) q.activation_time += a.weight * values.real(a.key);
    // The segments' activation times exactly as the FOM computes them (the spread and segment keys
    // of the net are inputs of the model, so they also enter θ̂ / the training ranges).
    q.segment_times = ec.setup.lumped.activation_times(net.name);
    q.calcium = lumped::steady_state_calcium(ec.setup.lumped.calcium_pacing(net.name, ec.setup.circulation.T_HB));
    q.rdq20 = w.rdq20;
    if (net.steady_input) q.steady = steady_permissivity_table(w.rdq20);
    ec.queries.push_back(q);
  }
  return ec;
}

}  // namespace heartemu::surrogate
