#include "training/train/train.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <sstream>

#include "core/errors.hpp"
#include "core/heap_reuse.hpp"
#include "core/text_file.hpp"
#include "core/text_format.hpp"
#include "fom/lumped/one_fibre.hpp"
#include "surrogate/compare.hpp"
#include "surrogate/emulator_run.hpp"
#include "surrogate/emulator_setup.hpp"
#include "surrogate/latent_chamber.hpp"
#include "surrogate/query_parallel.hpp"
#include "surrogate/torch_plugin.hpp"
#include "training/dataset.hpp"
#include "training/sample_file.hpp"
#include "training/sha256.hpp"
#include "training/train/closed_loop_fit.hpp"
#include "training/train/permissivity_sensitivity.hpp"
#include "training/train/ru_response.hpp"

namespace heartemu::training {

namespace {

/// Linear interpolation of (t, v) at t_q (t increasing).
double interpolate(const std::vector<double>& t, const std::vector<double>& v, double tq) {
  if (tq <= t.front()) return v.front();
  if (tq >= t.back()) return v.back();
  const auto it = std::upper_bound(t.begin(), t.end(), tq);
  const std::size_t k = static_cast<std::size_t>(it - t.begin());
  const double a = (tq - t[k - 1]) / (t[k] - t[k - 1]);
  return (1 - a) * v[k - 1] + a * v[k];
}

/// out = the array's values (fallback for an entry of another type); unchanged when the key is absent.
template <typename T>
void assign_array(const toml::array* a, std::vector<T>& out, const T& fallback) {
  if (!a) return;
  out.clear();
  for (const auto& v : *a) out.push_back(v.value_or(fallback));
}

}  // namespace

TrainSpec parse_train_spec(const std::string& text, const std::string& label) {
  toml::table tbl;
  try {
    tbl = toml::parse(text, std::string_view(label));
  } catch (const toml::parse_error& e) {
    throw InputError(label + ": " + std::string(e.description()));
  }
  TrainSpec s;
  s.spec_text = text;
  const auto e = tbl["emulator"];
  s.name = e["name"].value_or(s.name);
  s.case_label = e["case_label"].value_or(s.case_label);
  s.dt = e["dt"].value_or(s.dt);
  s.latent = e["latent"].value_or(s.latent);
  s.hidden = e["hidden"].value_or(s.hidden);
  s.hidden_layers = e["hidden_layers"].value_or(s.hidden_layers);
  s.harmonics = e["harmonics"].value_or(s.harmonics);
  s.time_scale = e["time_scale"].value_or(s.time_scale);
  s.drive_scale = e["drive_scale"].value_or(s.drive_scale);
  s.drive_form = e["drive_form"].value_or(s.drive_form);
  if (s.drive_form != "capped" && s.drive_form != "log") {
    throw InputError(label + ": [emulator] drive_form must be \"capped\" or \"log\" (got \"" + s.drive_form + "\")");
  }
  s.steady_input = e["steady_input"].value_or(s.steady_input);
  s.steady_input_stretch = e["steady_input_stretch"].value_or(s.steady_input_stretch);
  if (s.steady_input_stretch != "live" && s.steady_input_stretch != "reference") {
    throw InputError(label + ": [emulator] steady_input_stretch must be \"live\" or \"reference\" (got \"" + s.steady_input_stretch + "\")");
  }
  assign_array(e["decays"].as_array(), s.decays, 0.0);
  const auto t = tbl["training"];
  s.seed = t["seed"].value_or<long long>(static_cast<long long>(s.seed));
  if (t["split_seed"]) {
    s.split_seed = t["split_seed"].value_or(-1LL);
    if (s.split_seed < 0) throw InputError(label + ": [training] split_seed must be an integer >= 0");
  }
  assign_array(t["screen_seeds"].as_array(), s.screen_seeds, -1LL);  // -1: not an integer
  s.screen_iterations = t["screen_iterations"].value_or(s.screen_iterations);
  if (!s.screen_seeds.empty() && s.screen_iterations < 1) {
    throw InputError(label + ": [training] screen_iterations must be >= 1");
  }
  for (long long v : s.screen_seeds) {
    if (v < 0) throw InputError(label + ": [training] screen_seeds must be >= 0");
  }
  s.warmup_beats = t["warmup_beats"].value_or(s.warmup_beats);
  s.adam_iterations = t["adam_iterations"].value_or(s.adam_iterations);
  s.learning_rate = t["learning_rate"].value_or(s.learning_rate);
  s.learning_rate_decay = t["learning_rate_decay"].value_or(s.learning_rate_decay);
  if (!(s.learning_rate_decay > 0.0) || s.learning_rate_decay > 1.0) {
    throw InputError(label + ": [training] learning_rate_decay must be in (0, 1]");
  }
  s.lbfgs_iterations = t["lbfgs_iterations"].value_or(s.lbfgs_iterations);
  s.patience = t["patience"].value_or(s.patience);
  s.validation_fraction = t["validation_fraction"].value_or(s.validation_fraction);
  s.test_fraction = t["test_fraction"].value_or(s.test_fraction);
  s.checkpoint_every = t["checkpoint_every"].value_or(s.checkpoint_every);
  s.include_not_periodic = t["include_not_periodic"].value_or(s.include_not_periodic);
  s.closed_loop_rounds = t["closed_loop_rounds"].value_or(s.closed_loop_rounds);
  s.closed_loop_iterations = t["closed_loop_iterations"].value_or(s.closed_loop_iterations);
  s.threads = t["threads"].value_or(s.threads);
  s.augment = t["augment"].value_or(s.augment);
  s.augment_stretch = t["augment_stretch"].value_or(s.augment_stretch);
  s.augment_shift = t["augment_shift"].value_or(s.augment_shift);
  assign_array(t["augment_keys"].as_array(), s.augment_keys, std::string());
  s.augment_stage = t["augment_stage"].value_or(s.augment_stage);
  if (s.augment_stage != "fit" && s.augment_stage != "closed_loop_fit") {
    throw InputError(label + ": [training] augment_stage must be \"fit\" or \"closed_loop_fit\" (got \"" + s.augment_stage + "\")");
  }
  if (s.augment < 0 || !(s.augment_stretch >= 0.0) || !(s.augment_shift >= 0.0)) {
    throw InputError(label + ": [training] augment, augment_stretch and augment_shift must be >= 0");
  }
  s.relative_floor = t["relative_floor"].value_or(s.relative_floor);
  s.relative_iterations = t["relative_iterations"].value_or(s.relative_iterations);
  s.biomarker_weight = t["biomarker_weight"].value_or(s.biomarker_weight);
  s.biomarker_iterations = t["biomarker_iterations"].value_or(s.biomarker_iterations);
  s.biomarker_diagonal = t["biomarker_diagonal"].value_or(s.biomarker_diagonal);
  s.biomarker_learning_rate = t["biomarker_learning_rate"].value_or(s.biomarker_learning_rate);
  s.initial_weights = t["initial_weights"].value_or(s.initial_weights);
  s.sensitivity_windows = t["sensitivity_windows"].value_or(s.sensitivity_windows);
  s.biomarker_rounds = t["biomarker_rounds"].value_or(s.biomarker_rounds);
  s.round_learning_rate = t["round_learning_rate"].value_or(s.round_learning_rate);
  s.closed_loop_fit_iterations = t["closed_loop_fit_iterations"].value_or(s.closed_loop_fit_iterations);
  s.closed_loop_fit_mse_weight = t["closed_loop_fit_mse_weight"].value_or(s.closed_loop_fit_mse_weight);
  s.closed_loop_fit_validation = t["closed_loop_fit_validation"].value_or(s.closed_loop_fit_validation);
  s.closed_loop_fit_early_stopping = t["closed_loop_fit_early_stopping"].value_or(s.closed_loop_fit_early_stopping);
  if (s.closed_loop_fit_early_stopping && s.closed_loop_fit_validation) {
    throw InputError(label + ": [training] closed_loop_fit_early_stopping needs the validation samples out of the fit "
                             "(closed_loop_fit_validation = false)");
  }
  s.closed_loop_fit_layers = t["closed_loop_fit_layers"].value_or(s.closed_loop_fit_layers);
  s.closed_loop_fit_bias_weight = t["closed_loop_fit_bias_weight"].value_or(s.closed_loop_fit_bias_weight);
  s.closed_loop_fit_trace_weight = t["closed_loop_fit_trace_weight"].value_or(s.closed_loop_fit_trace_weight);
  s.closed_loop_fit_trace_points = t["closed_loop_fit_trace_points"].value_or(s.closed_loop_fit_trace_points);
  if (!(s.closed_loop_fit_trace_weight >= 0.0) || !std::isfinite(s.closed_loop_fit_trace_weight) ||
      s.closed_loop_fit_trace_points < 1) {
    throw InputError(label + ": [training] closed_loop_fit_trace_weight must be >= 0 and closed_loop_fit_trace_points >= 1");
  }
  assign_array(t["closed_loop_fit_chambers"].as_array(), s.closed_loop_fit_chambers, std::string());
  if (const auto node = t["closed_loop_fit_biomarker_weights"]; node) {
    const toml::table* weights = node.as_table();
    if (!weights) throw InputError(label + ": [training] closed_loop_fit_biomarker_weights must be a table { name = weight }");
    const std::vector<std::string> fitted = ClosedLoopFitOptions{}.biomarkers;
    for (const auto& [name, value] : *weights) {
      const auto w = value.value<double>();
      const std::string key(name.str());
      if (std::find(fitted.begin(), fitted.end(), key) == fitted.end()) {
        throw InputError(label + ": [training] closed_loop_fit_biomarker_weights: " + key +
                         " is not a biomarker of the closed-loop fit (EDV, ESV, pmax of LV and RV, Qmax_AV, Qmax_PV)");
      }
      if (!w || !(*w >= 0.0) || !std::isfinite(*w)) {
        throw InputError(label + ": [training] closed_loop_fit_biomarker_weights." + key + " must be a number >= 0");
      }
      s.closed_loop_fit_biomarker_weights[key] = *w;
    }
  }
  if (s.closed_loop_fit_iterations < 0 || !(s.closed_loop_fit_mse_weight >= 0.0) || s.closed_loop_fit_layers < 1 ||
      !(s.closed_loop_fit_bias_weight >= 0.0)) {
    throw InputError(label + ": [training] closed_loop_fit_iterations >= 0, closed_loop_fit_mse_weight >= 0, "
                     "closed_loop_fit_bias_weight >= 0 and closed_loop_fit_layers >= 1");
  }
  assign_array(t["sensitivity_chambers"].as_array(), s.sensitivity_chambers, std::string());
  if (s.biomarker_weight < 0.0 || s.biomarker_diagonal < 0.0 || (s.biomarker_diagonal > 0.0 && s.biomarker_weight <= 0.0) ||
      s.sensitivity_windows < 1 || s.biomarker_iterations < 0 || s.biomarker_learning_rate <= 0.0 ||
      s.biomarker_rounds < 1 || s.round_learning_rate <= 0.0) {
    throw InputError(label + ": [training] biomarker_weight >= 0, biomarker_diagonal >= 0 (with biomarker_weight > 0), biomarker_iterations >= 0, biomarker_learning_rate > 0, "
                             "sensitivity_windows >= 1, biomarker_rounds >= 1 and round_learning_rate > 0");
  }
  if (s.closed_loop_rounds < 0 || s.closed_loop_iterations < 1 || s.relative_floor < 0.0 || s.relative_iterations < 1) {
    throw InputError(label + ": [training] closed_loop_rounds >= 0, closed_loop_iterations >= 1, relative_floor >= 0, "
                             "relative_iterations >= 1");
  }
  const toml::table* chambers = tbl["chambers"].as_table();
  if (!chambers || chambers->empty()) throw InputError(label + ": [chambers.<X>] tables are required");
  for (const auto& [name, node] : *chambers) {
    const toml::table* c = node.as_table();
    if (!c) throw InputError(label + ": chambers." + std::string(name.str()) + " must be a table");
    ChamberTrainSpec cs;
    assign_array((*c)["theta"].as_array(), cs.theta, std::string());
    if (const auto* a = (*c)["activation"].as_table()) {
      for (const auto& [k, w] : *a) cs.activation.push_back({std::string(k.str()), w.value_or(1.0)});
    }
    if (const auto* a = (*c)["spread"].as_table()) {
      for (const auto& [k, w] : *a) cs.spread.push_back({std::string(k.str()), w.value_or(1.0)});
    }
    cs.segments_key = (*c)["segments_key"].value_or(std::string());
    cs.latent = (*c)["latent"].value_or(0);
    if (cs.latent < 0) throw InputError(label + ": chambers." + std::string(name.str()) + ".latent must be >= 1 (or absent)");
    cs.hidden = (*c)["hidden"].value_or(0);
    if (cs.hidden < 0) throw InputError(label + ": chambers." + std::string(name.str()) + ".hidden must be >= 1 (or absent)");
    if (const auto steady = (*c)["steady_input"].value<bool>()) cs.steady_input = *steady ? 1 : 0;
    cs.drive_form = (*c)["drive_form"].value_or(std::string());
    if (!cs.drive_form.empty() && cs.drive_form != "capped" && cs.drive_form != "log") {
      throw InputError(label + ": chambers." + std::string(name.str()) + ".drive_form must be \"capped\" or \"log\" (got \"" +
                       cs.drive_form + "\")");
    }
    cs.segment_states = (*c)["segment_states"].value_or(false);
    cs.drive_scale = (*c)["drive_scale"].value_or(-1.0);
    if ((*c).contains("drive_scale") && cs.drive_scale < 0) {
      throw InputError(label + ": chambers." + std::string(name.str()) + ".drive_scale must be >= 0");
    }
    if ((*c).contains("tension_key")) {
      throw InputError(label + ": chambers." + std::string(name.str()) +
                       ".tension_key: removed in format 2 (the crossbridge parameters, a_XB included, are exact inputs)");
    }
    s.chambers[std::string(name.str())] = cs;
  }
  if (s.latent < 1 || s.hidden < 1 || s.hidden_layers < 1 || s.harmonics < 0 || s.dt <= 0 || s.time_scale <= 0 ||
      s.drive_scale < 0) {
    throw InputError(label + ": latent, hidden, hidden_layers >= 1, harmonics >= 0, dt > 0, time_scale > 0, drive_scale >= 0");
  }
  if (s.validation_fraction < 0 || s.test_fraction < 0 || s.validation_fraction + s.test_fraction >= 1) {
    throw InputError(label + ": validation_fraction + test_fraction must be in [0, 1)");
  }
  return s;
}

TrainSpec load_train_spec(const std::string& path) { return parse_train_spec(read_text_file(path), path); }

namespace {

TrainingStopped stopped_at_time_limit(const TrainSpec& spec, const TrainingSet& set, const std::string& where) {
  return TrainingStopped("train: stopped at the time limit (" + format_number(spec.time_limit_seconds) + " s) " + where +
                         "; the state is in " + set.resume_dir + ": run the same command with --resume to continue");
}

}  // namespace

TrainReport fit_chambers(const TrainSpec& spec, TrainingSet& set, std::ostream& progress, const std::string& checkpoint_path,
                         bool sensitivity_chambers_only) {
  // train_torch.cpp, in the torch module (surrogate/torch_plugin.hpp)
  using Fit = void (*)(const TrainSpec*, TrainingSet*, std::ostream*, const std::string*, bool, TrainReport*);
  static const auto fit = reinterpret_cast<Fit>(surrogate::torch_plugin_symbol("heartemu_torch_fit_chambers"));
  TrainReport report;
  ++set.fit_stage;
  fit(&spec, &set, &progress, &checkpoint_path, sensitivity_chambers_only, &report);
  if (set.stopped) throw stopped_at_time_limit(spec, set, "in fit " + std::to_string(set.fit_stage));
  return report;
}

namespace {

/// Appends to `to` the exogenous network inputs of one step at time t and stretch λ: one row of
/// features per latent instance (segment_states: per wall segment, each with its own calcium drive);
/// u: scratch of net.input_size() entries.
void append_step_inputs(std::vector<double>& to, std::vector<double>& u, const surrogate::ChamberNet& net,
                        const surrogate::ChamberQuery& q, double t, double T, double lambda) {
  const std::size_t instances = surrogate::latent_instances(net, q);
  for (std::size_t i = 0; i < instances; ++i) {
    if (net.segment_states) {
      surrogate::segment_inputs(net, q, t, T, lambda, i, u.data());
    } else {
      surrogate::chamber_inputs(net, q, t, T, lambda, u.data());
    }
    to.insert(to.end(), u.begin() + net.latent, u.end());
  }
}

/// Appends to `tr` the trajectory of chamber c under the stretch history λ (one beat, steps = λ.size()):
/// the network inputs and, as target, the FOM RU's response to it (ru_response.hpp).
void append_ru_trajectory(ChamberTrajectories& tr, const surrogate::ChamberNet& net, const surrogate::EmulatedCase& ec,
                          std::size_t c, const std::vector<double>& lambda, double dt, double T) {
  if (static_cast<int>(surrogate::latent_instances(net, ec.queries[c])) != tr.instances) {
    throw InputError("train: chamber " + net.name + ": another number of wall segments than the dataset's samples");
  }
  // Substeps of at most the FOM's 1 ms RU step (ru_response.hpp).
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt / 1e-3 - 1e-9)));
  const std::vector<double> P = ru_permissivity(ec.walls[c], ec.queries[c], lambda, dt, 3, substeps);
  std::vector<double> u(net.input_size());
  for (std::size_t k = 0; k < lambda.size(); ++k) {
    append_step_inputs(tr.exogenous, u, net, ec.queries[c], static_cast<double>(k) * dt, T, lambda[k]);
    tr.target.push_back(P[k]);
  }
}

/// The bookkeeping of an added (not dataset) trajectory set: split, no sample index, no biomarkers.
void append_added_entry(TrainingSet& set, int split, const std::vector<std::string>& overrides) {
  set.split.push_back(split);
  set.sample_index.push_back(-1);
  set.overrides.push_back(overrides);
  set.biomarkers.emplace_back();
}

}  // namespace

int augment_training_set(const TrainSpec& spec, TrainingSet& set) {
  if (spec.augment <= 0) return 0;
  const surrogate::EmulatorModel& m = set.model;
  const auto& lambdas = set.stretch;
  const double T = set.beat_period;
  std::vector<std::size_t> train;
  for (std::size_t s = 0; s < set.split.size(); ++s) {
    if (set.split[s] == 0 && set.sample_index[s] >= 0) train.push_back(s);
  }
  for (const auto& key : spec.augment_keys) {
    const auto in = std::find_if(m.inputs.begin(), m.inputs.end(), [&](const auto& i) { return i.key == key; });
    if (in == m.inputs.end() || !(in->max > in->min)) {
      throw InputError("train: augment_keys: " + key + " is not an input the training design varies");
    }
  }
  auto redrawn = [&](const surrogate::ModelInput& in) {
    if (!spec.augment_keys.empty()) {
      return std::find(spec.augment_keys.begin(), spec.augment_keys.end(), in.key) != spec.augment_keys.end();
    }
    // The inputs the RU respond to: the learned keys and the RDQ20 keys (Kd0), not a_XB.
    const bool ru_key = in.learned || (in.key.rfind("lumped.rdq20.", 0) == 0 && in.key != "lumped.rdq20.a_XB");
    return ru_key && in.max > in.min && in.key != "lumped.LV_segments";
  };
  std::mt19937_64 rng(spec.seed ^ 0x5eedULL);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int added = 0;
  for (std::size_t s : train) {
    for (int a = 0; a < spec.augment; ++a) {
      std::vector<std::string> overrides = set.overrides[s];
      for (const auto& in : m.inputs) {
        if (redrawn(in)) overrides.push_back(in.key + "=" + format_number_exact(in.min + U(rng) * (in.max - in.min)));
      }
      const surrogate::EmulatedCase ec = surrogate::emulated_case(m, overrides);
      for (std::size_t c = 0; c < m.chambers.size(); ++c) {
        const surrogate::ChamberNet& net = m.chambers[c];
        ChamberTrajectories& tr = set.chambers[c];
        const std::vector<double>& l0 = lambdas[c][s];
        double mean = 0.0;
        for (double v : l0) mean += v / static_cast<double>(l0.size());
        const double scale = 1.0 + spec.augment_stretch * (2.0 * U(rng) - 1.0),
                     shift = spec.augment_shift * (2.0 * U(rng) - 1.0);
        std::vector<double> l(l0.size());
        for (std::size_t k = 0; k < l.size(); ++k) l[k] = mean + scale * (l0[k] - mean) + shift;
        append_ru_trajectory(tr, net, ec, c, l, m.dt, T);
      }
      append_added_entry(set, 0, overrides);
      ++added;
    }
  }
  return added;
}

namespace {

/// One closed-loop round's trajectories (TrainSpec::closed_loop_rounds): per training and validation sample, the
/// emulator's own limit-cycle stretch history of each chamber and the FOM RU's response to it.
/// Returns how many samples were added (a query that fails is skipped).
int add_closed_loop_trajectories(TrainingSet& set, int steps, double T) {
  const surrogate::EmulatorModel& m = set.model;
  const surrogate::Emulator emulator(m);
  const std::size_t n = set.split.size();
  int added = 0;
  for (std::size_t s = 0; s < n; ++s) {
    // Dataset samples of the training and validation splits (the validation loss of the continued
    // fit then weighs the loop's stretch histories too).
    if (set.split[s] > 1 || set.sample_index[s] < 0) continue;
    surrogate::QueryResult r;
    try {
      r = emulator.query(set.overrides[s]);
    } catch (const SolverError&) {
      continue;
    }
    const surrogate::EmulatedCase ec = surrogate::emulated_case(m, set.overrides[s]);
    for (std::size_t c = 0; c < m.chambers.size(); ++c) {
      const surrogate::ChamberNet& net = m.chambers[c];
      const std::vector<double>& column = r.last_beat.column("lambda_" + net.name);
      const std::vector<double> lambda(column.begin(), column.begin() + steps);  // t = k dt, k < steps
      append_ru_trajectory(set.chambers[c], net, ec, c, lambda, m.dt, T);
    }
    append_added_entry(set, set.split[s], set.overrides[s]);
    ++added;
  }
  return added;
}

/// The sampled ranges [min, max] of a design as written ([[parameters]] key, min, max). Not
/// load_design: that resolves the design's base case from the design's own folder, which a dataset
/// folder is not (the dataset keeps its copy of the case), and the ranges were validated when the
/// dataset was made.
std::map<std::string, std::pair<double, double>> design_ranges(const std::string& design_text, const std::string& label) {
  std::map<std::string, std::pair<double, double>> ranges;
  toml::table t;
  try {
    t = toml::parse(design_text, label);
  } catch (const toml::parse_error& e) {
    throw InputError(label + ": " + std::string(e.description()));
  }
  if (const auto* params = t["parameters"].as_array()) {
    for (const auto& node : *params) {
      const auto* p = node.as_table();
      if (!p) continue;
      const auto key = (*p)["key"].value<std::string>();
      const auto lo = (*p)["min"].value<double>(), hi = (*p)["max"].value<double>();
      if (key && lo && hi) ranges[*key] = {*lo, *hi};
    }
  }
  return ranges;
}

}  // namespace

TrainingSet build_training_set(const TrainSpec& spec, const std::string& dataset_dir) {
  TrainingSet set;
  DatasetPaths paths{dataset_dir};
  const DatasetIdentity id = read_identity(paths.identity());
  if (id.kind != "lumped") throw InputError(dataset_dir + ": dataset kind \"" + id.kind + "\": only lumped datasets are supported");
  surrogate::EmulatorModel& m = set.model;
  m.name = spec.name;
  m.kind = id.kind;
  m.base_case = read_text_file(paths.base_case());
  m.case_label = spec.case_label.empty() ? paths.base_case() : spec.case_label;
  m.dt = spec.dt;
  m.dataset = {{"path", dataset_dir},           {"design_name", id.design_name}, {"design_sha256", id.design_sha256},
               {"case_sha256", id.case_sha256}, {"code_version", id.code_version}, {"created", id.created}};
  for (const auto& X : lumped::lumped_chambers()) {
    const auto it = spec.chambers.find(X);
    if (it == spec.chambers.end()) throw InputError("train spec: [chambers." + X + "] is missing");
    surrogate::ChamberNet net;
    net.name = X;
    net.theta = it->second.theta;
    net.activation = it->second.activation;
    net.spread = it->second.spread;
    net.segments_key = it->second.segments_key;
    net.decays = spec.decays;
    net.latent = it->second.latent > 0 ? it->second.latent : spec.latent;
    net.steady_input = it->second.steady_input >= 0 ? it->second.steady_input == 1 : spec.steady_input;
    net.steady_reference = net.steady_input && spec.steady_input_stretch == "reference";
    net.log_drive = (it->second.drive_form.empty() ? spec.drive_form : it->second.drive_form) == "log";
    // (0: the training maximum, set with the trajectories below)
    net.drive_scale = it->second.drive_scale >= 0 ? it->second.drive_scale : spec.drive_scale;
    net.segment_states = it->second.segment_states;
    net.harmonics = spec.harmonics;
    net.time_scale = spec.time_scale;
    m.chambers.push_back(net);
  }
  // The samples, in index order.
  // Samples whose FOM did not reach a limit cycle are left out: their last beat is one of several
  // (the lumped heart's period-2 alternans at high contractility), so neither the one-beat warm-up of
  // the teacher-forced loss nor the closed-loop biomarkers mean anything for them.
  std::vector<SampleData> samples;
  for (const auto& [index, entry] : read_all_manifests(paths)) {
    if (entry.status != kStatusOk) continue;
    SampleData s = read_sample(dataset_dir + "/" + entry.file, true);
    if (!reached_limit_cycle(s)) {
      set.not_periodic.push_back(index);
      if (!spec.include_not_periodic) continue;
    }
    samples.push_back(std::move(s));
    set.sample_index.push_back(index);
  }
  if (samples.size() < 2) {
    throw InputError(dataset_dir + ": fewer than 2 ok samples" +
                     (set.not_periodic.empty() ? std::string()
                                               : " that reached a limit cycle (" + std::to_string(set.not_periodic.size()) +
                                                     " did not: [training] include_not_periodic = true keeps them)"));
  }
  // Input keys and their training ranges.
  const ParameterRegistry registry = surrogate::emulated_registry(m);
  std::vector<std::string> keys;
  auto add_key = [&](const std::string& k) {
    if (!k.empty() && std::find(keys.begin(), keys.end(), k) == keys.end()) keys.push_back(k);
  };
  for (const auto& c : m.chambers) {
    for (const auto& k : c.theta) add_key(k);
    for (const auto& a : c.activation) add_key(a.key);
    for (const auto& a : c.spread) add_key(a.key);
    add_key(c.segments_key);
  }
  const surrogate::EmulatedCase base = [&] {
    surrogate::EmulatorModel probe = m;
    for (const auto& k : keys) {
      const ParameterSpec* ps = registry.find(k);
      if (!ps) throw InputError("train spec: unknown key " + k + " (nearest: " + registry.nearest_key(k) + ")");
      probe.inputs.push_back({k, ps->unit, 0.0, 1.0, 0.0, ps->meaning});
    }
    probe.chambers.clear();
    return surrogate::emulated_case(probe, {});
  }();
  for (const auto& k : keys) {
    const ParameterSpec* ps = registry.find(k);
    m.inputs.push_back({k, ps->unit, 1e300, -1e300, base.inputs.at(k), ps->meaning});
  }
  // Exact inputs: numeric keys the design varied that no network reads (a_XB, circulation, ...),
  // listed with their training ranges for calibrate, sensitivity and --describe.
  {
    const auto& names0 = samples.front().parameter_names;
    for (std::size_t j = 0; j < names0.size(); ++j) {
      if (std::find(keys.begin(), keys.end(), names0[j]) != keys.end()) continue;
      bool varies = false;
      for (const auto& s : samples) {
        if (s.parameter_names.size() == names0.size() && s.parameter_values[j] != samples.front().parameter_values[j]) varies = true;
      }
      const ParameterSpec* ps = registry.find(names0[j]);
      if (!varies || !ps) continue;
      const auto at = std::find(base.parameter_names.begin(), base.parameter_names.end(), names0[j]);
      const double reference = at == base.parameter_names.end() ? samples.front().parameter_values[j]
                                                                 : base.parameter_values[static_cast<std::size_t>(at - base.parameter_names.begin())];
      m.inputs.push_back({names0[j], ps->unit, 1e300, -1e300, reference, ps->meaning, false});
    }
  }
  for (const auto& s : samples) {
    set.overrides.push_back(s.record.overrides);
    set.biomarkers.push_back(s.biomarkers);
    const auto& names = s.parameter_names;
    for (auto& in : m.inputs) {
      const auto it = std::find(names.begin(), names.end(), in.key);
      if (it == names.end()) throw InputError(dataset_dir + ": sample without parameter " + in.key);
      const double v = s.parameter_values[static_cast<std::size_t>(it - names.begin())];
      in.min = std::min(in.min, v);
      in.max = std::max(in.max, v);
    }
  }
  // The training range of a sampled key is the design's box (the samples fill it: a Latin hypercube
  // leaves up to one stratum uncovered at each face, and the base case may sit on a face), or the
  // samples' span where that is wider.
  const auto box = design_ranges(read_text_file(paths.design()), paths.design());
  for (auto& in : m.inputs) {
    const auto it = box.find(in.key);
    if (it == box.end()) continue;
    in.min = std::min(in.min, it->second.first);
    in.max = std::max(in.max, it->second.second);
  }
  // Split (seeded Fisher-Yates over the ok samples).
  const std::size_t n = samples.size();
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::mt19937_64 rng(spec.split_seed >= 0 ? static_cast<unsigned long long>(spec.split_seed) : spec.seed);
  for (std::size_t i = n - 1; i > 0; --i) std::swap(order[i], order[rng() % (i + 1)]);
  const std::size_t n_val = static_cast<std::size_t>(std::lround(spec.validation_fraction * n));
  const std::size_t n_test = static_cast<std::size_t>(std::lround(spec.test_fraction * n));
  set.split.assign(n, 0);
  for (std::size_t i = 0; i < n_val; ++i) set.split[order[i]] = 1;
  for (std::size_t i = n_val; i < n_val + n_test; ++i) set.split[order[i]] = 2;
  // Trajectories.
  const std::vector<surrogate::EmulatedCase> cases = [&] {
    std::vector<surrogate::EmulatedCase> v;
    for (const auto& o : set.overrides) v.push_back(surrogate::emulated_case(m, o));
    return v;
  }();
  const double T = cases.front().setup.circulation.T_HB;
  const int steps = static_cast<int>(std::lround(T / m.dt));
  for (const auto& c : cases) {
    if (std::abs(c.setup.circulation.T_HB - T) > 1e-12) throw InputError(dataset_dir + ": T_HB varies across samples");
  }
  std::vector<std::vector<std::vector<double>>> lambdas, volumes;  // [chamber][sample][step]
  for (std::size_t c = 0; c < m.chambers.size(); ++c) {
    surrogate::ChamberNet& net = m.chambers[c];
    ChamberTrajectories tr;
    tr.steps = steps;
    tr.features = net.input_size() - net.latent;
    const std::string X = net.name;
    std::vector<std::vector<double>> lambda(n, std::vector<double>(steps)), P(n, std::vector<double>(steps)),
        V(n, std::vector<double>(steps));
    double scale = 0.0, d_max = 0.0;
    tr.instances = static_cast<int>(surrogate::latent_instances(net, cases.front().queries[c]));
    for (std::size_t s = 0; s < n; ++s) {
      if (static_cast<int>(surrogate::latent_instances(net, cases[s].queries[c])) != tr.instances) {
        throw InputError(dataset_dir + ": chamber " + X + " has segment_states and its number of wall segments varies across samples");
      }
      const ColumnTable& ser = samples[s].series;
      if (!ser.has("t") || !ser.has("V_" + X) || !ser.has("P_" + X)) {
        throw InputError(dataset_dir + ": sample " + std::to_string(set.sample_index[s]) + " has no V_" + X + "/P_" + X +
                         " series (datasets written before the permissivity output: regenerate with `heartemu snapshots`)");
      }
      for (int k = 0; k < steps; ++k) {
        const double tk = k * m.dt;
        V[s][k] = interpolate(ser.column("t"), ser.column("V_" + X), tk);
        lambda[s][k] = lumped::fibre_stretch(V[s][k], cases[s].walls[c].geometry);
        P[s][k] = interpolate(ser.column("t"), ser.column("P_" + X), tk);
        scale = std::max(scale, std::abs(P[s][k]));
        const surrogate::ChamberQuery& q = cases[s].queries[c];
        if (net.segment_states) {  // the largest segment drive
          for (double ti : q.segment_times) d_max = std::max(d_max, surrogate::raw_calcium_drive(q, (*q.calcium)(tk - ti), lambda[s][k]));
        } else {
          d_max = std::max(d_max, surrogate::raw_calcium_drive(q, surrogate::mean_calcium(q, tk), lambda[s][k]));
        }
      }
    }
    net.permissivity_scale = scale > 0 ? scale : 1.0;
    if (!(net.drive_scale > 0)) net.drive_scale = d_max > 0 ? d_max : 1.0;
    tr.exogenous.reserve(n * steps * tr.instances * tr.features);
    tr.target.resize(n * steps);
    std::vector<double> u(net.input_size());
    for (std::size_t s = 0; s < n; ++s) {
      for (int k = 0; k < steps; ++k) {
        append_step_inputs(tr.exogenous, u, net, cases[s].queries[c], k * m.dt, T, lambda[s][k]);
        tr.target[s * steps + k] = P[s][k];
      }
    }
    set.chambers.push_back(std::move(tr));
    lambdas.push_back(std::move(lambda));
    volumes.push_back(std::move(V));
  }
  set.stretch = std::move(lambdas);
  set.volume = std::move(volumes);
  set.beat_period = T;
  if (spec.augment_stage == "fit") augment_training_set(spec, set);
  return set;
}

std::vector<double> teacher_forced_error(const surrogate::ChamberNet& net, const ChamberTrajectories& tr, std::size_t s,
                                         int warmup, double dt) {
  const surrogate::ExportedLatentRate rate(net);
  const int m = net.latent, nf = tr.features, steps = tr.steps;
  const std::size_t I = static_cast<std::size_t>(tr.instances);
  std::vector<double> z(I * m, 0.0), u(m + nf), out(2 * m), delta(steps, 0.0);
  for (int w = 0; w <= warmup; ++w) {
    for (int k = 0; k < steps; ++k) {
      if (w == warmup) delta[k] = surrogate::permissivity_readout(z.data(), I, m) - tr.target[s * steps + k];
      for (std::size_t i = 0; i < I; ++i) {
        double* zi = z.data() + i * m;
        std::copy(zi, zi + m, u.begin());
        std::copy_n(tr.exogenous.begin() + ((s * steps + k) * I + i) * nf, nf, u.begin() + m);
        rate.evaluate(u.data(), out.data());
        surrogate::gated_update(net, out.data(), dt, zi);
      }
    }
  }
  return delta;
}

namespace {

/// The chamber weights of another model (TrainSpec::initial_weights, closed_loop_from), checked against
/// this set's chambers; `label` names where they come from in the error.
void start_from_weights(TrainingSet& set, const surrogate::EmulatorModel& from, const std::string& label) {
  for (auto& net : set.model.chambers) {
    const surrogate::ChamberNet& other = from.chamber(net.name);
    if (other.input_size() != net.input_size() || other.latent != net.latent || other.drive_scale != net.drive_scale ||
        other.log_drive != net.log_drive || other.steady_input != net.steady_input || other.steady_reference != net.steady_reference ||
        other.segment_states != net.segment_states || other.layers.empty()) {
      throw InputError(label + ": chamber " + net.name +
                       " has other inputs, latent size or drive scale than this spec and dataset, or no weights");
    }
    net.layers = other.layers;
  }
}

/// The settings of every stage after the first fit: a constant learning rate (learning_rate_decay
/// is of the first fit only).
TrainSpec constant_rate(TrainSpec spec) {
  spec.learning_rate_decay = 1.0;
  return spec;
}

/// The same stage on the squared error of P̄ alone: no relative floor, no biomarker term.
TrainSpec p_error_only(TrainSpec spec) {
  spec.relative_floor = 0.0;
  spec.biomarker_weight = 0.0;
  return spec;
}

/// The sensitivity options of a spec's biomarker term (windows and chambers; the rest default).
SensitivityOptions sensitivity_options(const TrainSpec& spec) {
  SensitivityOptions o;
  o.windows = spec.sensitivity_windows;
  o.chambers = spec.sensitivity_chambers;
  return o;
}

/// The first line of MODEL.sensitivity.csv: what the stored sensitivities were measured for.
std::string sensitivity_key(const TrainingSet& set, const SensitivityOptions& o) {
  std::string key = "# heartemu permissivity sensitivities v1; design " + set.model.dataset.at("design_sha256") + "; case " +
                    set.model.dataset.at("case_sha256") + "; dt " + format_number(set.model.dt) + "; windows " +
                    std::to_string(o.windows) + "; step " + format_number(o.step) + "; tolerance " +
                    format_number(o.cycle_tolerance) + "; chambers";
  for (const auto& c : o.chambers) key += " " + c;
  key += "; biomarkers";
  for (const auto& b : o.biomarkers) key += " " + b;
  return key;
}

using SensitivityRows = std::map<long long, std::vector<double>>;  // dataset index -> [chamber][biomarker][window]

/// The rows of `cache` when its first line is `key` (else none); rows of another length are skipped.
SensitivityRows read_sensitivity_cache(const std::string& cache, const std::string& key, std::size_t row_size) {
  SensitivityRows rows;
  std::ifstream in(cache);
  std::string line;
  if (!in || !std::getline(in, line) || line != key) return rows;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    long long index = 0;
    char comma = 0;
    ls >> index;
    std::vector<double> g;
    double v = 0.0;
    while (ls >> comma >> v) g.push_back(v);
    if (g.size() == row_size) rows[index] = std::move(g);
  }
  return rows;
}

void write_sensitivity_cache(const std::string& cache, const std::string& key, const SensitivityRows& rows) {
  std::ofstream out(cache);
  out << key << "\n";
  out.precision(17);
  for (const auto& [index, g] : rows) {
    out << index;
    for (double v : g) out << "," << v;
    out << "\n";
  }
}

/// Fills ChamberTrajectories::sensitivity of the spec's sensitivity chambers (TrainSpec::biomarker_weight):
/// measured for the training and validation samples that reached a limit cycle, or read back from
/// `cache` when it holds them for the same dataset and options; written there after measuring.
void attach_sensitivities(const TrainSpec& spec, TrainingSet& set, const std::string& cache, std::ostream& progress) {
  const SensitivityOptions o = sensitivity_options(spec);
  std::vector<std::size_t> chamber_index;  // sensitivity chamber -> model chamber ([training] sensitivity_chambers)
  for (const auto& name : o.chambers) chamber_index.push_back(set.model.chamber_index(name));
  const std::size_t nb = o.biomarkers.size(), J = static_cast<std::size_t>(o.windows), per_chamber = nb * J;
  const std::string key = sensitivity_key(set, o);
  SensitivityRows rows = read_sensitivity_cache(cache, key, o.chambers.size() * per_chamber);
  std::vector<std::size_t> todo;
  for (std::size_t s = 0; s < set.split.size(); ++s) {
    const long long index = set.sample_index[s];
    if (index < 0 || set.split[s] == 2 || rows.count(index)) continue;
    if (std::find(set.not_periodic.begin(), set.not_periodic.end(), index) != set.not_periodic.end()) continue;
    todo.push_back(s);
  }
  if (!todo.empty()) {
    progress << "train: permissivity sensitivities of " << todo.size() << " samples (" << 1 + 1 + o.chambers.size() * J
             << " RU-oracle runs each; kept in " << cache << ")\n" << std::flush;
    std::mutex mutex;
    std::size_t done = 0;
    std::string input_error;  // an InputError of a worker, rethrown after the join
    surrogate::for_each_with_emulator(set.model, todo.size(), spec.threads, [&](const surrogate::Emulator& emulator, std::size_t i) {
      const std::size_t s = todo[i];
      PermissivitySensitivity r;
      try {
        r = permissivity_sensitivity(emulator, set.overrides[s], o);
      } catch (const SolverError&) {  // no sensitivities: the sample gets no biomarker term (said below)
      } catch (const InputError& e) {
        std::lock_guard<std::mutex> lock(mutex);
        if (input_error.empty()) input_error = e.what();
        return false;
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      progress << "train: sensitivities " << done << "/" << todo.size() << ": sample " << set.sample_index[s]
               << (r.ok() ? " (" + std::to_string(r.base_beats) + " beats to the limit cycle, " +
                                format_number(r.wall_seconds) + " s)"
                          : " has no oracle limit cycle: no biomarker term")
               << "\n" << std::flush;
      rows[set.sample_index[s]] = r.ok() ? r.g : std::vector<double>(o.chambers.size() * per_chamber, 0.0);
      return true;
    });
    if (!input_error.empty()) throw InputError(input_error);
    write_sensitivity_cache(cache, key, rows);
  }
  for (std::size_t ci = 0; ci < o.chambers.size(); ++ci) {
    ChamberTrajectories& tr = set.chambers[chamber_index[ci]];
    tr.sensitivity_biomarkers = static_cast<int>(nb);
    tr.sensitivity_windows = static_cast<int>(J);
    tr.sensitivity.assign(set.split.size() * per_chamber, 0.0);
    for (std::size_t s = 0; s < set.split.size(); ++s) {
      const auto row = rows.find(set.sample_index[s]);
      if (set.sample_index[s] < 0 || set.split[s] == 2 || row == rows.end()) continue;
      std::copy(row->second.begin() + ci * per_chamber, row->second.begin() + (ci + 1) * per_chamber,
                tr.sensitivity.begin() + s * per_chamber);
    }
  }
}

/// The chamber whose network a biomarker's error is charged to in TrainSpec::biomarker_rounds: the
/// ventricle of *_LV / *_RV, of its outflow valve for Qmax_AV / Qmax_PV; "" for none.
std::string biomarker_owner(const std::string& b) {
  if (b == "Qmax_AV") return "LV";
  if (b == "Qmax_PV") return "RV";
  const auto u = b.rfind('_');
  return u == std::string::npos ? "" : b.substr(u + 1);
}

/// One sample's terms of a biomarker round (relinearize_sensitivities): the sensitivities at the
/// closed loop with the current network's teacher-forced errors δ₀ added to the oracle, the
/// emulator's closed-loop errors e_b and the linear prediction Σ_c G_c·Aδ₀_c. ok = false when the
/// emulator or the perturbed oracle does not reach a limit cycle.
struct RoundTerms {
  bool ok = false;
  std::vector<double> g, error, linear;  // [chamber][biomarker][window], [biomarker], [biomarker]
};

RoundTerms round_terms(const surrogate::Emulator& emulator, const TrainingSet& set, std::size_t s, const SensitivityOptions& o,
                       const std::vector<std::size_t>& chamber_index, int warmup_beats) {
  const std::size_t nb = o.biomarkers.size(), J = static_cast<std::size_t>(o.windows), per_chamber = nb * J;
  std::vector<std::vector<double>> base(set.model.chambers.size());
  for (std::size_t c = 0; c < base.size(); ++c) {
    base[c] = teacher_forced_error(set.model.chambers[c], set.chambers[c], s, warmup_beats, set.model.dt);
  }
  RoundTerms r;
  const auto q = emulator.query(sensitivity_overrides(set.overrides[s], o), {});
  const auto g = permissivity_sensitivity(emulator, set.overrides[s], o, base);
  if (!q.converged || !g.ok()) return r;
  r.ok = true;
  r.g = g.g;
  r.error.resize(nb);
  r.linear.assign(nb, 0.0);
  for (std::size_t b = 0; b < nb; ++b) r.error[b] = q.biomarkers.at(o.biomarkers[b]) / set.biomarkers[s].at(o.biomarkers[b]) - 1.0;
  for (std::size_t ci = 0; ci < chamber_index.size(); ++ci) {
    const std::vector<double> mean = window_means(base[chamber_index[ci]], o.windows);
    for (std::size_t b = 0; b < nb; ++b) {
      for (std::size_t j = 0; j < J; ++j) r.linear[b] += r.g[ci * per_chamber + b * J + j] * mean[j];
    }
  }
  return r;
}

/// TrainSpec::biomarker_rounds, one relinearization: for every training and validation sample that
/// has sensitivities, the teacher-forced errors δ₀ of the current weights, the emulator's closed-
/// loop errors e_b, and the sensitivities again with δ₀ added to the oracle; then
/// tr.sensitivity = those g and tr.sensitivity_offset = e_b − Σ_c G_c·Aδ₀_c for the chamber's own
/// biomarkers. A sample whose emulator or perturbed oracle does not reach a limit cycle keeps its
/// previous round's terms.
void relinearize_sensitivities(const TrainSpec& spec, TrainingSet& set, int round, std::ostream& progress) {
  const SensitivityOptions o = sensitivity_options(spec);
  std::vector<std::size_t> chamber_index;
  for (const auto& name : o.chambers) chamber_index.push_back(set.model.chamber_index(name));
  const std::size_t nb = o.biomarkers.size(), J = static_cast<std::size_t>(o.windows), per_chamber = nb * J;
  std::vector<std::size_t> todo;
  for (std::size_t s = 0; s < set.split.size(); ++s) {
    const auto& g = set.chambers[chamber_index.front()].sensitivity;
    if (set.split[s] == 2 || set.sample_index[s] < 0 || (s + 1) * per_chamber > g.size()) continue;
    if (std::any_of(g.begin() + s * per_chamber, g.begin() + (s + 1) * per_chamber, [](double v) { return v != 0.0; })) {
      todo.push_back(s);
    }
  }
  progress << "train: biomarker round " << round << "/" << spec.biomarker_rounds << ": sensitivities of " << todo.size()
           << " samples at the current network's closed loop\n" << std::flush;
  std::vector<RoundTerms> results(todo.size());
  std::mutex mutex;
  std::size_t done = 0;
  surrogate::for_each_with_emulator(set.model, todo.size(), spec.threads, [&](const surrogate::Emulator& emulator, std::size_t i) {
    const std::size_t s = todo[i];
    RoundTerms& r = results[i];
    try {
      r = round_terms(emulator, set, s, o, chamber_index, spec.warmup_beats);
    } catch (const SolverError&) {  // keeps the previous round's terms (said below)
    }
    std::lock_guard<std::mutex> lock(mutex);
    ++done;
    if (!r.ok) {
      progress << "train: round " << round << " sample " << set.sample_index[s]
               << ": no limit cycle of the emulator or the perturbed oracle; previous terms kept\n" << std::flush;
    } else if (done % 10 == 0 || done == todo.size()) {
      progress << "train: round " << round << " sensitivities " << done << "/" << todo.size() << "\n" << std::flush;
    }
    return true;
  });
  // Install, and say how large the closed-loop errors are and how much of them is not linear.
  for (const std::size_t c : chamber_index) set.chambers[c].sensitivity_offset.resize(set.split.size() * nb, 0.0);
  std::vector<double> worst(nb, 0.0), worst_rest(nb, 0.0);
  for (std::size_t i = 0; i < todo.size(); ++i) {
    const RoundTerms& r = results[i];
    if (!r.ok) continue;
    const std::size_t s = todo[i];
    for (std::size_t ci = 0; ci < chamber_index.size(); ++ci) {
      ChamberTrajectories& tr = set.chambers[chamber_index[ci]];
      std::copy(r.g.begin() + ci * per_chamber, r.g.begin() + (ci + 1) * per_chamber, tr.sensitivity.begin() + s * per_chamber);
      for (std::size_t b = 0; b < nb; ++b) {
        const bool own = biomarker_owner(o.biomarkers[b]) == o.chambers[ci];
        tr.sensitivity_offset[s * nb + b] = own ? r.error[b] - r.linear[b] : 0.0;
      }
    }
    for (std::size_t b = 0; b < nb; ++b) {
      worst[b] = std::max(worst[b], std::abs(r.error[b]));
      worst_rest[b] = std::max(worst_rest[b], std::abs(r.error[b] - r.linear[b]));
    }
  }
  progress << "train: round " << round << ": closed-loop errors of the training and validation samples, max rel:";
  for (std::size_t b = 0; b < nb; ++b) progress << " " << o.biomarkers[b] << " " << format_number(100.0 * worst[b]) << "%";
  progress << "; not explained by the linear terms:";
  for (std::size_t b = 0; b < nb; ++b) progress << " " << o.biomarkers[b] << " " << format_number(100.0 * worst_rest[b]) << "%";
  progress << "\n" << std::flush;
}

}  // namespace

namespace {

/// TrainingSet's resumable state in out_path.resume/ (TrainSpec::resume): without --resume any old
/// state is cleared; with it, the state must be of the same spec text and dataset (its `identity`).
void prepare_resume_state(const TrainSpec& spec, const std::string& dataset_dir, const std::string& out_path,
                          TrainingSet& set, std::ostream& progress) {
  if (spec.checkpoint_every <= 0) {
    if (spec.resume) throw InputError("train --resume: the spec sets checkpoint_every = 0, so no state was kept");
    if (spec.time_limit_seconds >= 0.0) {
      throw InputError("train --time-limit: the spec sets checkpoint_every = 0, so no state could be kept to resume from");
    }
    return;
  }
  namespace fs = std::filesystem;
  set.resume_dir = out_path + ".resume";
  const std::string identity = spec.spec_text + "\n[dataset] " + fs::absolute(dataset_dir).lexically_normal().string() + "\n";
  const std::string identity_path = set.resume_dir + "/identity";
  if (spec.resume) {
    if (!fs::exists(identity_path)) {
      throw InputError("train --resume: no saved state in " + set.resume_dir + " (run without --resume to start)");
    }
    if (read_text_file(identity_path) != identity) {
      throw InputError("train --resume: " + set.resume_dir + " was written by another spec or dataset " +
                       "(run without --resume to start over)");
    }
    progress << "train: resuming from " << set.resume_dir << "\n";
    return;
  }
  std::error_code ec;
  fs::remove_all(set.resume_dir, ec);
  fs::create_directories(set.resume_dir, ec);
  std::ofstream(identity_path, std::ios::binary) << identity;
  if (!fs::exists(identity_path)) throw InputError("train: cannot write " + identity_path);
}

/// The stages before the closed-loop fit (docs/emulators.md §2): the teacher-forced fit of P̄, the
/// biomarker term and its rounds, the relative fine-tuning.
TrainReport fit_earlier_stages(const TrainSpec& spec, TrainingSet& set, const std::string& out_path,
                               const std::string& sensitivity_path, std::ostream& progress) {
  if (!spec.initial_weights.empty()) {
    start_from_weights(set, surrogate::load_model(spec.initial_weights), "[training] initial_weights = " + spec.initial_weights);
  }
  if (spec.biomarker_weight > 0.0) attach_sensitivities(spec, set, sensitivity_path, progress);
  TrainReport report = fit_chambers(p_error_only(spec), set, progress, out_path + ".checkpoint");
  const TrainSpec mse_spec = constant_rate(p_error_only(spec));
  if (spec.biomarker_weight > 0.0) {
    TrainSpec biomarker_spec = mse_spec;
    biomarker_spec.biomarker_weight = spec.biomarker_weight;
    biomarker_spec.biomarker_diagonal = spec.biomarker_diagonal;
    biomarker_spec.adam_iterations = spec.biomarker_iterations;
    biomarker_spec.learning_rate = spec.biomarker_learning_rate;
    progress << "train: biomarker fine-tuning (weight " << format_number(spec.biomarker_weight) << ")\n";
    report = fit_chambers(biomarker_spec, set, progress, out_path + ".checkpoint");
    TrainSpec round_spec = biomarker_spec;
    round_spec.learning_rate = spec.round_learning_rate;
    for (int round = 2; round <= spec.biomarker_rounds; ++round) {
      relinearize_sensitivities(spec, set, round, progress);
      const TrainReport r = fit_chambers(round_spec, set, progress, out_path + ".checkpoint", true);
      for (const auto& [k, v] : r.final_loss) report.final_loss[k] = v;
      report.wall_seconds += r.wall_seconds;
    }
  }
  if (spec.relative_floor > 0.0) {
    TrainSpec relative_spec = constant_rate(spec);
    relative_spec.adam_iterations = spec.relative_iterations;
    progress << "train: relative fine-tuning (floor " << format_number(spec.relative_floor) << ")\n";
    report = fit_chambers(relative_spec, set, progress, out_path + ".checkpoint");
  }
  return report;
}

/// What the stages before the closed-loop fit depend on: the spec without the [training] keys of the
/// closed-loop fit and of the stages after it (closed_loop_*), and the dataset's design. Stored in
/// MODEL.before_closed_loop, checked by `train --closed-loop-from`.
std::string earlier_stages_identity(const TrainSpec& spec, const TrainingSet& set) {
  toml::table t = toml::parse(spec.spec_text);
  if (toml::table* training = t["training"].as_table()) {
    std::vector<std::string> later;
    for (auto&& [key, value] : *training) {
      if (key.str().rfind("closed_loop_", 0) == 0) later.emplace_back(key.str());
    }
    for (const auto& key : later) training->erase(key);
  }
  std::ostringstream text;
  text << t << "\n[dataset design] " << set.model.dataset.at("design_sha256") << "\n";
  return sha256_hex(text.str());
}

/// TrainSpec::closed_loop_from: the weights the earlier stages left, from a MODEL.before_closed_loop
/// of this spec's earlier stages (its identity checked where the file has one). Returns what the
/// model file records of it.
std::map<std::string, std::string> start_from_earlier_stages(const TrainSpec& spec, TrainingSet& set,
                                                             std::ostream& progress) {
  const std::string& path = spec.closed_loop_from;
  if (spec.closed_loop_fit_iterations <= 0) {
    throw InputError("train --closed-loop-from: the spec has no closed-loop fit (closed_loop_fit_iterations = 0)");
  }
  const surrogate::EmulatorModel from = surrogate::load_model(path);
  const auto stored = from.training.find("earlier_stages_identity");
  if (stored == from.training.end()) {
    progress << "train: warning: " << path << " does not record the stages that wrote it (written before heartemu "
             << "stored their identity): not checked against this spec\n";
  } else if (stored->second != earlier_stages_identity(spec, set)) {
    throw InputError("train --closed-loop-from " + path + ": written by earlier stages of another spec or dataset "
                     "(the spec's keys other than [training] closed_loop_*, or the dataset's design, differ)");
  }
  start_from_weights(set, from, "train --closed-loop-from " + path);
  progress << "train: the earlier stages' weights from " << path << "; closed-loop fit only\n";
  return {{"closed_loop_from", path},
          {"closed_loop_from_sha256", sha256_file(path)},
          {"closed_loop_from_checked", stored == from.training.end() ? "no" : "yes"}};
}

/// One seed's pipeline (train_emulator without the screen); the sensitivities are read from (or
/// measured into) sensitivity_path.
surrogate::EmulatorModel train_one_seed(const TrainSpec& spec, const std::string& dataset_dir, const std::string& out_path,
                                        const std::string& sensitivity_path, const std::string& test_dataset,
                                        std::ostream& progress) {
  const auto start = std::chrono::steady_clock::now();
  TrainingSet set = build_training_set(spec, dataset_dir);
  prepare_resume_state(spec, dataset_dir, out_path, set, progress);
  int counts[3] = {0, 0, 0};
  for (int s : set.split) ++counts[s];
  const long augmented = std::count(set.sample_index.begin(), set.sample_index.end(), -1LL);
  progress << "train: " << set.sample_index.size() - augmented << " ok samples (" << counts[0] - augmented << " train + "
           << augmented << " RU-augmented, " << counts[1] << " validation, " << counts[2] << " test)";
  if (!set.not_periodic.empty()) {
    progress << (spec.include_not_periodic ? "; including " : "; left out ") << set.not_periodic.size()
             << " that did not reach a limit cycle:";
    for (long long i : set.not_periodic) progress << " " << i;
  }
  progress << "\n";
  TrainReport report;
  std::map<std::string, std::string> earlier_stages_from;  // TrainSpec::closed_loop_from
  if (spec.closed_loop_from.empty()) {
    report = fit_earlier_stages(spec, set, out_path, sensitivity_path, progress);
  } else {
    earlier_stages_from = start_from_earlier_stages(spec, set, progress);
    // Closed-loop rounds after the relative fine-tuning keep its biomarker term (below).
    if (spec.closed_loop_rounds > 0 && spec.relative_floor > 0.0 && spec.biomarker_weight > 0.0) {
      attach_sensitivities(spec, set, sensitivity_path, progress);
    }
  }
  int closed_loop_augmented = 0;
  double closed_loop_validation_objective = std::numeric_limits<double>::quiet_NaN();  // ClosedLoopFitReport
  if (spec.closed_loop_fit_iterations > 0 && spec.past_time_limit()) {
    throw stopped_at_time_limit(spec, set, "before the closed-loop fit");
  }
  if (spec.closed_loop_fit_iterations > 0) {
    ClosedLoopFitOptions o;
    o.iterations = spec.closed_loop_fit_iterations;
    o.chambers = spec.closed_loop_fit_chambers;
    o.mse_weight = spec.closed_loop_fit_mse_weight;
    o.include_validation = spec.closed_loop_fit_validation;
    o.early_stopping = spec.closed_loop_fit_early_stopping;
    o.layers = spec.closed_loop_fit_layers;
    o.bias_weight = spec.closed_loop_fit_bias_weight;
    o.trace_weight = spec.closed_loop_fit_trace_weight;
    o.trace_points = spec.closed_loop_fit_trace_points;
    if (!spec.closed_loop_fit_biomarker_weights.empty()) {
      for (const auto& b : o.biomarkers) {
        const auto it = spec.closed_loop_fit_biomarker_weights.find(b);
        o.biomarker_weights.push_back(it == spec.closed_loop_fit_biomarker_weights.end() ? 1.0 : it->second);
      }
    }
    o.warmup_beats = spec.warmup_beats;
    o.threads = spec.threads;
    o.checkpoint_path = out_path + ".checkpoint";
    // The model as the earlier stages left it, with their identity: other closed-loop settings can
    // start from it (`train --closed-loop-from`) instead of repeating them.
    if (spec.closed_loop_from.empty()) {
      set.model.training["earlier_stages_identity"] = earlier_stages_identity(spec, set);
      surrogate::save_model(out_path + ".before_closed_loop", set.model);
    }
    if (spec.augment_stage == "closed_loop_fit" && spec.augment > 0) {
      closed_loop_augmented = augment_training_set(spec, set);
      progress << "train: " << closed_loop_augmented << " RU-augmented trajectories for the closed-loop fit's teacher-forced term\n";
    }
    progress << "train: closed-loop fit (" << o.iterations << " Levenberg-Marquardt iterations; the model before it: "
             << (spec.closed_loop_from.empty() ? out_path + ".before_closed_loop" : spec.closed_loop_from) << ")\n";
    const ClosedLoopFitReport r = closed_loop_fit(set, o, progress);
    report.wall_seconds += r.wall_seconds;
    closed_loop_validation_objective = r.validation_objective_after;
  }
  if (spec.closed_loop_rounds > 0) {
    const int steps = set.chambers.front().steps;
    const double T = steps * set.model.dt;
    // The P̄ error alone unless the relative fine-tuning ran (then its loss).
    TrainSpec round_spec = constant_rate(spec.relative_floor > 0.0 ? spec : p_error_only(spec));
    round_spec.adam_iterations = spec.closed_loop_iterations;
    // The closed-loop test errors before each round (progress only; the model file stores the final ones).
    auto test_errors = [&](const std::string& when) {
      if (test_dataset.empty()) return;
      const auto cmp = surrogate::compare_with_dataset(surrogate::Emulator(set.model), test_dataset, false);
      progress << "train: closed-loop test " << when << ": " << surrogate::summary_line(cmp) << "\n";
    };
    for (int round = 1; round <= spec.closed_loop_rounds; ++round) {
      test_errors("before round " + std::to_string(round));
      const int added = add_closed_loop_trajectories(set, steps, T);
      progress << "train: closed-loop round " << round << "/" << spec.closed_loop_rounds << ": " << added
               << " trajectories from the emulator's own stretch histories\n";
      report = fit_chambers(round_spec, set, progress, out_path + ".checkpoint");
    }
  }
  surrogate::EmulatorModel& m = set.model;
  for (const auto& [k, v] : report.final_loss) m.errors["teacher_forced_loss"][k] = v;
  if (std::isfinite(closed_loop_validation_objective)) {
    m.errors["closed_loop_fit"]["validation_objective"] = closed_loop_validation_objective;
  }
  m.training = {{"spec", spec.spec_text},
                {"seed", std::to_string(spec.seed)},
                {"train_samples", std::to_string(counts[0] - augmented)},
                {"augmented_trajectories", std::to_string(augmented + closed_loop_augmented)},
                {"augment_stage", spec.augment_stage},
                {"closed_loop_rounds", std::to_string(spec.closed_loop_rounds)},
                {"closed_loop_fit_iterations", std::to_string(spec.closed_loop_fit_iterations)},
                // With it the validation errors below are of samples the closed-loop fit saw.
                {"closed_loop_fit_samples", spec.closed_loop_fit_iterations == 0 ? "none"
                                            : spec.closed_loop_fit_validation ? "train+validation" : "train"},
                {"biomarker_rounds", std::to_string(spec.biomarker_weight > 0.0 ? spec.biomarker_rounds : 0)},
                {"closed_loop_trajectories",
                 std::to_string(std::count(set.sample_index.begin(), set.sample_index.end(), -1LL) - augmented -
                                closed_loop_augmented)},
                {"validation_samples", std::to_string(counts[1])},
                {spec.include_not_periodic ? "included_not_periodic" : "left_out_not_periodic",
                 std::to_string(set.not_periodic.size())},
                {"test_samples", std::to_string(counts[2])},
                {"fit_wall_seconds", format_number(report.wall_seconds)}};
  std::string split_text;
  for (std::size_t i = 0; i < set.split.size(); ++i) {
    if (set.sample_index[i] < 0) continue;  // augmented trajectories (train.hpp)
    split_text += (split_text.empty() ? "" : ",") + std::to_string(set.sample_index[i]) + ":" + "tvs"[set.split[i]];
  }
  m.training.insert(earlier_stages_from.begin(), earlier_stages_from.end());
  m.training["split"] = split_text;  // index:t(rain)/v(alidation)/s (test)
  if (spec.split_seed >= 0) m.training["split_seed"] = std::to_string(spec.split_seed);
  surrogate::save_model(out_path, m);  // before the closed-loop checks, which may fail
  // Closed-loop errors: the emulator with the live 0D circulation against the FOM.
  const surrogate::Emulator emulator(m);
  for (int which : {1, 2}) {
    std::vector<surrogate::RunPair> pairs;
    for (std::size_t i = 0; i < set.split.size(); ++i) {
      if (set.split[i] != which || set.sample_index[i] < 0) continue;  // dataset samples only
      if (std::find(set.not_periodic.begin(), set.not_periodic.end(), set.sample_index[i]) != set.not_periodic.end()) {
        continue;  // included in training (include_not_periodic), but no limit-cycle biomarkers
      }
      try {
        pairs.push_back(surrogate::emulate_sample(emulator, set.overrides[i], set.biomarkers[i], ColumnTable{},
                                                  "sample " + std::to_string(set.sample_index[i])));
      } catch (const SolverError& e) {
        surrogate::RunPair p;
        p.a.label = std::string("emulator FAILED: ") + e.what();
        p.b.biomarkers = set.biomarkers[i];
        pairs.push_back(p);
      }
    }
    if (pairs.empty()) continue;
    const auto cmp = surrogate::compare_pairs(pairs);
    surrogate::store_errors(cmp, m.errors[which == 1 ? "validation" : "test_split"]);
    progress << "train: closed-loop " << (which == 1 ? "validation" : "test split") << ": "
             << surrogate::summary_line(cmp) << "\n";
  }
  if (!test_dataset.empty()) {
    const auto cmp = surrogate::compare_with_dataset(emulator, test_dataset, false);
    surrogate::store_errors(cmp, m.errors["test"]);
    m.dataset["test_path"] = test_dataset;
    m.dataset["test_design_sha256"] = read_identity(DatasetPaths{test_dataset}.identity()).design_sha256;
    progress << "train: closed-loop test (" << test_dataset << "): " << surrogate::summary_line(cmp) << "\n";
  }
  m.training["wall_seconds"] =
      format_number(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  surrogate::save_model(out_path, m);
  if (!set.resume_dir.empty()) {  // the model is written: its resumable state has served
    std::error_code ec;
    std::filesystem::remove_all(set.resume_dir, ec);
  }
  return m;
}

}  // namespace

surrogate::EmulatorModel train_emulator(const TrainSpec& spec, const std::string& dataset_dir, const std::string& out_path,
                                        const std::string& test_dataset, std::ostream& progress) {
  keep_freed_heap_for_reuse();  // each Adam iteration allocates and frees the same large tensors
  const std::string sensitivity_path = out_path + ".sensitivity.csv";
  if (!spec.closed_loop_from.empty() && (!spec.screen_seeds.empty() || spec.resume)) {
    throw InputError("train --closed-loop-from: not with a seed screen (screen_seeds) or --resume, which rerun or "
                     "continue the earlier stages");
  }
  if (spec.screen_seeds.empty()) return train_one_seed(spec, dataset_dir, out_path, sensitivity_path, test_dataset, progress);
  if (spec.closed_loop_fit_iterations <= 0 || spec.validation_fraction <= 0.0) {
    throw InputError("train: screen_seeds needs the closed-loop fit (closed_loop_fit_iterations > 0) and validation "
                     "samples (validation_fraction > 0) to hold apart from it");
  }
  // The seed screen: the same split for every seed (split_seed, else the spec's seed), the validation
  // samples held apart from a short closed-loop fit; its objective on them ranks the seeds.
  TrainSpec screen = spec;
  screen.screen_seeds.clear();
  screen.split_seed = spec.split_seed >= 0 ? spec.split_seed : static_cast<long long>(spec.seed);
  screen.closed_loop_fit_validation = false;
  screen.closed_loop_fit_early_stopping = false;
  screen.closed_loop_fit_iterations = spec.screen_iterations;
  std::string ranking;
  long long best_seed = -1;
  double best = 0.0;
  for (long long seed : spec.screen_seeds) {
    screen.seed = static_cast<unsigned long long>(seed);
    const std::string path = out_path + ".screen_" + std::to_string(seed);
    progress << "train: seed screen: seed " << seed << " (" << screen.screen_iterations
             << " closed-loop iterations, validation held apart; model " << path << ")\n" << std::flush;
    const auto m = train_one_seed(screen, dataset_dir, path, sensitivity_path, "", progress);
    // No objective: a validation sample without an emulator limit cycle (or none with a FOM one).
    const auto cl = m.errors.find("closed_loop_fit");
    const bool has = cl != m.errors.end() && cl->second.count("validation_objective");
    const double v = has ? cl->second.at("validation_objective") : std::numeric_limits<double>::infinity();
    progress << "train: seed screen: seed " << seed << ": held-apart validation objective "
             << (has ? format_number(v) : std::string("none (a validation sample without an emulator limit cycle)")) << "\n";
    ranking += (ranking.empty() ? "" : ",") + std::to_string(seed) + ":" + (has ? format_number(v) : std::string("none"));
    if (has && (best_seed < 0 || v < best)) best_seed = seed, best = v;
  }
  if (best_seed < 0) throw SolverError("train: seed screen: no seed has a held-apart validation objective (" + ranking + ")");
  progress << "train: seed screen: seed " << best_seed << " has the lowest held-apart objective (" << ranking
           << "); training it as the spec says\n";
  // The chosen seed's stages before the closed-loop fit repeat its screen run's (same seed and split,
  // a few minutes): run whole, the model's report and checkpoints are those of one ordinary training.
  TrainSpec chosen = spec;
  chosen.screen_seeds.clear();
  chosen.seed = static_cast<unsigned long long>(best_seed);
  chosen.split_seed = screen.split_seed;
  auto m = train_one_seed(chosen, dataset_dir, out_path, sensitivity_path, test_dataset, progress);
  m.training["screen"] = ranking;  // seed:held-apart validation objective, in the order screened
  m.training["screen_iterations"] = std::to_string(spec.screen_iterations);
  surrogate::save_model(out_path, m);
  return m;
}

}  // namespace heartemu::training
