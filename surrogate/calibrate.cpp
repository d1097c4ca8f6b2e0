#include "surrogate/calibrate.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/errors.hpp"
#include "core/text_file.hpp"
#include "core/text_format.hpp"
#include "training/samplers.hpp"

namespace heartemu::surrogate {

double BiomarkerTarget::misfit(double b) const {
  if (!std::isfinite(b)) return 1e6;
  if (!is_range) {
    const double r = (b - value) / tolerance;
    return r * r;
  }
  const double w = std::max(max - min, 1e-12);
  if (b < min) return ((min - b) / w) * ((min - b) / w);
  if (b > max) return ((b - max) / w) * ((b - max) / w);
  return 0.0;
}

CalibrationSpec parse_calibration_spec(const std::string& text, const std::string& label) {
  toml::table tbl;
  try {
    tbl = toml::parse(text, std::string_view(label));
  } catch (const toml::parse_error& e) {
    throw InputError(label + ": " + std::string(e.description()));
  }
  CalibrationSpec s;
  const toml::table* targets = tbl["targets"].as_table();
  if (!targets || targets->empty()) throw InputError(label + ": a [targets] table with at least one biomarker is required");
  for (const auto& [name, node] : *targets) {
    const toml::table* t = node.as_table();
    const std::string where = label + ": targets." + std::string(name.str());
    if (!t) throw InputError(where + ": expected { value = x, tolerance = y } or { min = a, max = b }");
    BiomarkerTarget b;
    b.name = std::string(name.str());
    if (t->contains("value")) {
      b.value = (*t)["value"].value_or(0.0);
      b.tolerance = (*t)["tolerance"].value_or(0.0);
      if (!(b.tolerance > 0)) throw InputError(where + ": tolerance must be > 0");
    } else if (t->contains("min") && t->contains("max")) {
      b.is_range = true;
      b.min = (*t)["min"].value_or(0.0);
      b.max = (*t)["max"].value_or(0.0);
      if (!(b.max > b.min)) throw InputError(where + ": min < max required");
    } else {
      throw InputError(where + ": expected { value = x, tolerance = y } or { min = a, max = b }");
    }
    s.targets.push_back(b);
  }
  const auto c = tbl["calibrate"];
  if (const auto* a = c["parameters"].as_array()) {
    for (const auto& k : *a) s.parameters.push_back(k.value_or(std::string()));
  }
  if (const auto* a = c["set"].as_array()) {
    for (const auto& k : *a) s.fixed.push_back(k.value_or(std::string()));
  }
  s.starts = c["starts"].value_or(s.starts);
  s.max_evaluations = c["max_evaluations"].value_or(s.max_evaluations);
  s.seed = c["seed"].value_or<long long>(static_cast<long long>(s.seed));
  s.tolerance = c["tolerance"].value_or(s.tolerance);
  if (s.starts < 1 || s.max_evaluations < 1) throw InputError(label + ": calibrate.starts and max_evaluations must be >= 1");
  return s;
}

CalibrationSpec load_calibration_spec(const std::string& path) {
  return parse_calibration_spec(read_text_file(path), path);
}

std::vector<double> nelder_mead(const std::function<double(const std::vector<double>&)>& f, std::vector<double> x0,
                                double step, int max_evaluations, double tolerance, double& best_value, int& evaluations) {
  const std::size_t d = x0.size();
  auto clamp = [](std::vector<double> x) {
    for (double& v : x) v = std::min(1.0, std::max(0.0, v));
    return x;
  };
  auto eval = [&](const std::vector<double>& x) {
    ++evaluations;
    return f(x);
  };
  std::vector<std::vector<double>> s{clamp(x0)};
  for (std::size_t i = 0; i < d; ++i) {
    std::vector<double> x = s[0];
    x[i] += (x[i] + step <= 1.0) ? step : -step;
    s.push_back(clamp(x));
  }
  std::vector<double> fv;
  for (const auto& x : s) fv.push_back(eval(x));
  const int start_evals = evaluations;
  while (evaluations - start_evals < max_evaluations) {
    std::vector<std::size_t> order(d + 1);
    for (std::size_t i = 0; i <= d; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return fv[a] < fv[b]; });
    std::vector<std::vector<double>> s2;
    std::vector<double> f2;
    for (auto i : order) s2.push_back(s[i]), f2.push_back(fv[i]);
    s = s2;
    fv = f2;
    if (fv[d] - fv[0] <= tolerance * (1.0 + std::abs(fv[0]))) break;
    std::vector<double> centroid(d, 0.0);
    for (std::size_t i = 0; i < d; ++i) {
      for (std::size_t j = 0; j < d; ++j) centroid[j] += s[i][j] / d;
    }
    auto along = [&](double a) {
      std::vector<double> x(d);
      for (std::size_t j = 0; j < d; ++j) x[j] = centroid[j] + a * (s[d][j] - centroid[j]);
      return clamp(x);
    };
    const auto xr = along(-1.0);
    const double fr = eval(xr);
    if (fr < fv[0]) {
      const auto xe = along(-2.0);
      const double fe = eval(xe);
      if (fe < fr) s[d] = xe, fv[d] = fe;
      else s[d] = xr, fv[d] = fr;
    } else if (fr < fv[d - 1]) {
      s[d] = xr, fv[d] = fr;
    } else {
      const bool outside = fr < fv[d];
      const auto xc = along(outside ? -0.5 : 0.5);
      const double fc = eval(xc);
      if (fc < (outside ? fr : fv[d])) {
        s[d] = xc, fv[d] = fc;
      } else {
        for (std::size_t i = 1; i <= d; ++i) {
          for (std::size_t j = 0; j < d; ++j) s[i][j] = s[0][j] + 0.5 * (s[i][j] - s[0][j]);
          fv[i] = eval(s[i]);
        }
      }
    }
  }
  const std::size_t best = static_cast<std::size_t>(std::min_element(fv.begin(), fv.end()) - fv.begin());
  best_value = fv[best];
  return s[best];
}

CalibrationResult calibrate(const Emulator& emulator, const CalibrationSpec& spec, std::ostream& progress) {
  const auto start = std::chrono::steady_clock::now();
  const EmulatorModel& m = emulator.model();
  std::vector<const ModelInput*> params;
  // The free inputs: those with a training range (a key the design held fixed, such as
  // lumped.LV_segments or the atrial timings, has min = max and stays at its value).
  if (spec.parameters.empty()) {
    for (const auto& in : m.inputs) {
      if (in.max > in.min) params.push_back(&in);
    }
  } else {
    for (const auto& k : spec.parameters) {
      const ModelInput* in = m.input(k);
      if (!in) throw InputError("calibrate: " + k + " is not an input of emulator " + m.name);
      if (!(in->max > in->min)) {
        throw InputError("calibrate: " + k + " has no training range (held at " + format_number(in->min) +
                         " in training): nothing to calibrate");
      }
      params.push_back(in);
    }
  }
  if (params.empty()) throw InputError("calibrate: emulator " + m.name + " has no input with a training range");
  const std::size_t d = params.size();
  auto overrides_at = [&](const std::vector<double>& x) {
    std::vector<std::string> o = spec.fixed;
    for (std::size_t i = 0; i < d; ++i) {
      o.push_back(params[i]->key + "=" + format_number_exact(params[i]->min + x[i] * (params[i]->max - params[i]->min)));
    }
    return o;
  };
  CalibrationResult result;
  std::vector<double> warm;
  QueryOptions opts;
  opts.case_text = false;
  auto misfit = [&](const std::vector<double>& x) {
    opts.initial_state = warm;
    QueryResult q;
    try {
      q = emulator.query(overrides_at(x), opts);
    } catch (const SolverError&) {
      return 1e6;
    }
    warm = q.final_state;
    double f = 0.0;
    for (const auto& t : spec.targets) {
      const auto it = q.biomarkers.find(t.name);
      if (it == q.biomarkers.end()) throw InputError("calibrate: the emulator has no biomarker " + t.name);
      f += t.misfit(it->second);
    }
    return f;
  };
  // Starts: the base case, then a maximin Latin hypercube.
  std::vector<std::vector<double>> starts;
  std::vector<double> base(d);
  for (std::size_t i = 0; i < d; ++i) {
    const auto* p = params[i];
    base[i] = p->max > p->min ? std::min(1.0, std::max(0.0, (p->reference - p->min) / (p->max - p->min))) : 0.5;
  }
  starts.push_back(base);
  if (spec.starts > 1) {
    for (const auto& x : training::latin_hypercube(spec.starts - 1, d, spec.seed, 16)) starts.push_back(x);
  }
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> best_x = base;
  for (std::size_t s = 0; s < starts.size(); ++s) {
    double value = 0.0;
    int evals = 0;
    const auto x = nelder_mead(misfit, starts[s], 0.15, spec.max_evaluations, spec.tolerance, value, evals);
    result.evaluations += evals;
    result.start_misfits.push_back(value);
    progress << "calibrate: start " << s + 1 << "/" << starts.size() << ": misfit " << format_number(value) << " after "
             << evals << " queries\n" << std::flush;
    if (value < best) best = value, best_x = x;
  }
  result.misfit = best;
  result.overrides = overrides_at(best_x);
  for (std::size_t i = 0; i < d; ++i) result.parameters[params[i]->key] = params[i]->min + best_x[i] * (params[i]->max - params[i]->min);
  result.biomarkers = emulator.query(result.overrides).biomarkers;
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace heartemu::surrogate
