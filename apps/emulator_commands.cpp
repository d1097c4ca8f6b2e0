#include "apps/emulator_commands.hpp"
#include "apps/guarded.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <chrono>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "apps/commands.hpp"
#include "core/errors.hpp"
#include "core/hemodynamic_biomarkers.hpp"
#include "core/io/run_writer.hpp"
#include "core/report/html_report.hpp"
#include "core/output_files.hpp"
#include "core/text_file.hpp"
#include "core/text_format.hpp"
#include "surrogate/calibrate.hpp"
#include "surrogate/compare.hpp"
#include "surrogate/emulator_run.hpp"
#include "surrogate/query_parallel.hpp"
#include "surrogate/emulator_setup.hpp"
#include "surrogate/sensitivity.hpp"
#include "training/train/train.hpp"

namespace heartemu::app {

namespace {

std::string default_out(const std::string& out_dir, const std::string& what, const std::string& path) {
  if (!out_dir.empty()) return out_dir;
  return "out/" + what + "_" + std::filesystem::path(path).stem().string();
}

void print_map(const std::map<std::string, double>& m, std::ostream& out) {
  for (const auto& name : biomarker_display_order(m)) {
    out << "  " << name << " = " << format_number(m.at(name)) << " " << biomarker_unit(name) << "\n";
  }
}

std::string describe_json(const surrogate::EmulatorModel& m, const std::string& path) {
  std::ostringstream o;
  o << "{\n  \"model\": " << quote_string(path) << ",\n  \"name\": " << quote_string(m.name) << ",\n  \"kind\": "
    << quote_string(m.kind) << ",\n  \"emulates\": {\"case\": " << quote_string(m.case_label)
    << ", \"check\": " << quote_string("heartemu run " + m.case_label + " --set <the same key=value as the query>")
    << "},\n  \"inputs\": [";
  for (std::size_t i = 0; i < m.inputs.size(); ++i) {
    const auto& in = m.inputs[i];
    o << (i ? ",\n" : "\n") << "    {\"key\": " << quote_string(in.key) << ", \"unit\": " << quote_string(in.unit)
      << ", \"training_range\": [" << format_number_exact(in.min) << ", " << format_number_exact(in.max)
      << "], \"reference\": " << format_number_exact(in.reference) << ", \"meaning\": " << quote_string(in.meaning)
      << ", \"learned\": " << (in.learned ? "true" : "false") << "}";
  }
  o << "\n  ],\n  \"free_inputs\": " << quote_string("every other key of kind " + m.kind +
                                                     " (heartemu case keys): the crossbridge parameters and the wall are exact, and circulation.* runs live; "
                                                     "inputs with learned = false are such exact keys that the training design varied")
    << ",\n  \"chambers\": [";
  for (std::size_t c = 0; c < m.chambers.size(); ++c) {
    const auto& ch = m.chambers[c];
    o << (c ? ", " : "") << "{\"name\": " << quote_string(ch.name) << ", \"latent\": " << ch.latent
      << (ch.segment_states ? ", \"segment_states\": true" : "") << ", \"theta\": [";
    for (std::size_t k = 0; k < ch.theta.size(); ++k) o << (k ? ", " : "") << quote_string(ch.theta[k]);
    o << "]}";
  }
  o << "],\n  \"dt\": " << format_number_exact(m.dt) << ",\n  \"dataset\": {";
  bool first = true;
  for (const auto& [k, v] : m.dataset) o << (first ? "" : ", ") << quote_string(k) << ": " << quote_string(v), first = false;
  o << "},\n  \"errors\": {";
  first = true;
  for (const auto& [split, metrics] : m.errors) {
    o << (first ? "\n" : ",\n") << "    " << quote_string(split) << ": {";
    bool f2 = true;
    for (const auto& [k, v] : metrics) o << (f2 ? "" : ", ") << quote_string(k) << ": " << format_number_exact(v), f2 = false;
    o << "}";
    first = false;
  }
  o << (first ? "}" : "\n  }") << "\n}\n";
  return o.str();
}

/// Rows of a points CSV: header keys (optional first column "sample"), then values.
void read_points(const std::string& path, std::vector<std::string>& keys, std::vector<std::vector<std::string>>& rows,
                 std::vector<std::string>& labels) {
  std::istringstream in(read_text_file(path));
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty");
  keys = split(line, ',');
  for (auto& k : keys) k.erase(std::remove(k.begin(), k.end(), '\r'), k.end());
  const bool labelled = !keys.empty() && keys.front() == "sample";
  if (labelled) keys.erase(keys.begin());
  int n = 0;
  while (std::getline(in, line)) {
    line.erase(std::remove(line.begin(), line.end(), '\r'), line.end());
    if (line.empty()) continue;
    auto cells = split(line, ',');
    std::string label = std::to_string(n++);
    if (labelled) label = cells.front(), cells.erase(cells.begin());
    if (cells.size() != keys.size()) throw InputError(path + ": row " + label + " has " + std::to_string(cells.size()) + " values for " + std::to_string(keys.size()) + " keys");
    rows.push_back(cells);
    labels.push_back(label);
  }
}

}  // namespace

int emulator_train(const TrainCommandOptions& o, std::ostream& out, std::ostream& err) {
  return guarded(err, [&]() {
    training::TrainSpec spec = training::load_train_spec(o.spec);
    spec.resume = o.resume;
    spec.time_limit_seconds = o.time_limit_seconds;
    spec.closed_loop_from = o.closed_loop_from;
    std::ostringstream quiet;
    std::ostream& progress = o.quiet ? static_cast<std::ostream&>(quiet) : err;
    surrogate::EmulatorModel m;
    try {
      m = training::train_emulator(spec, o.data, o.out, o.test, progress);
    } catch (const training::TrainingStopped& e) {
      err << "heartemu: " << e.what() << "\n";
      return kExitTrainingStopped;
    }
    if (!o.quiet) out << "model: " << o.out << " (" << m.chambers.size() << " chambers, " << m.inputs.size() << " inputs)\n";
    return 0;
  });
}

int emulator_query(const QueryCommandOptions& o, std::ostream& out, std::ostream& err) {
  return guarded(err, [&]() {
    surrogate::EmulatorModel model = surrogate::load_model(o.model);
    if (o.describe) {
      out << describe_json(model, o.model);
      return 0;
    }
    const surrogate::Backend backend = surrogate::parse_backend(o.backend);
    const std::string dir = default_out(o.out_dir, "query", o.model);
    surrogate::QueryOptions options;
    options.extrapolate_limit_cycle = !o.no_cycle_extrapolation;
    if (o.samples.empty()) {
      const surrogate::Emulator emulator(model, backend);
      const surrogate::QueryResult r = emulator.query(o.overrides, options);
      for (const auto& w : r.warnings) err << "heartemu: warning: " << w << "\n";
      try {
        write_run_output(dir, surrogate::query_run_output(emulator, r, o.model));
      } catch (const std::runtime_error& e) {
        throw InputError(std::string("cannot write the output: ") + e.what());
      }
      if (!o.quiet) {
        print_map(r.biomarkers, out);
        out << "\n" << r.beats << " beats" << (r.converged ? (r.unstable_cycle ? " (unstable limit cycle)" : " (limit cycle)") : " (NOT converged)")
            << (r.extrapolations > 0 ? ", " + std::to_string(r.extrapolations) + " extrapolation(s)" : std::string()) << ", "
            << format_number(1e3 * r.seconds_per_beat) << " ms per heartbeat ("
            << format_number(r.T_HB / r.seconds_per_beat) << "x real time; "
            << (r.dedicated_stepper ? "dedicated loop step, " : "generic circulation step, ")
            << format_number(static_cast<double>(r.newton_iterations) / std::max(1L, r.steps)) << " Newton iterations per step)\nreport: "
            << std::filesystem::absolute(dir + "/report.html").lexically_normal().string() << "\n";
      }
      return 0;
    }
    // Batch: one row of biomarkers per sample.
    std::vector<std::string> keys, labels;
    std::vector<std::vector<std::string>> rows;
    read_points(o.samples, keys, rows, labels);
    const int threads = surrogate::query_threads(o.threads, rows.size());
    const auto t0 = std::chrono::steady_clock::now();
    // Every query starts from the case's initial state, so a row does not depend on the other rows
    // or on --threads (query_parallel.hpp; a warm start from the previous query saved 7 % of the
    // beats but moved a row by up to the limit-cycle tolerance's reach, 0.2 mL of EDV_LA).
    std::vector<std::vector<std::string>> sets;
    for (const auto& row : rows) {
      std::vector<std::string> ov = o.overrides;
      for (std::size_t k = 0; k < keys.size(); ++k) ov.push_back(keys[k] + "=" + row[k]);
      sets.push_back(std::move(ov));
    }
    const surrogate::Emulator emulator(model, backend);
    std::vector<std::string> errors;
    options.case_text = false;  // (the rows are the biomarkers)
    const std::vector<surrogate::QueryResult> results = surrogate::query_in_parallel(emulator, sets, threads, errors, options);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::vector<std::string> names;
    long beats = 0;
    for (const auto& r : results) {
      beats += r.beats;
      if (names.empty() && !r.biomarkers.empty()) names = biomarker_display_order(r.biomarkers);
    }
    std::string csv = "sample";
    for (const auto& k : keys) csv += "," + k;
    for (const auto& n : names) csv += "," + n;
    csv += ",beats,converged,unstable_cycle\n";
    for (std::size_t i = 0; i < rows.size(); ++i) {
      csv += labels[i];
      for (const auto& c : rows[i]) csv += "," + c;
      for (const auto& n : names) {
        const auto it = results[i].biomarkers.find(n);
        csv += "," + (it == results[i].biomarkers.end() ? std::string() : format_number_exact(it->second));
      }
      csv += "," + std::to_string(results[i].beats) + "," + (results[i].converged ? "1" : "0") + "," +
             (results[i].unstable_cycle ? "1" : "0") + "\n";
      if (!errors[i].empty()) err << "heartemu: sample " << labels[i] << " failed: " << errors[i] << "\n";
    }
    make_directories(dir);
    write_file_atomic(dir + "/samples_biomarkers.csv", csv);
    const double T = results.empty() ? 0.0 : results.front().T_HB;
    std::ostringstream timing;
    timing << "{\"samples\": " << rows.size() << ", \"threads\": " << threads << ", \"beats\": " << beats
           << ", \"wall_seconds\": " << format_number_exact(wall) << ", \"beats_per_second\": "
           << format_number_exact(beats / wall) << ", \"ms_per_beat\": " << format_number_exact(1e3 * wall / std::max(1L, beats))
           << ", \"real_time_factor\": " << format_number_exact(T * beats / wall) << "}\n";
    write_file_atomic(dir + "/timing.json", timing.str());
    if (!o.quiet) {
      out << rows.size() << " samples, " << beats << " heartbeats in " << format_number(wall) << " s on " << threads
          << " thread(s): " << format_number(beats / wall) << " beats/s, " << format_number(1e3 * wall / std::max(1L, beats))
          << " ms per heartbeat\nbiomarkers: " << dir << "/samples_biomarkers.csv\n";
    }
    return 0;
  });
}

namespace {
/// A target as the report's reference range: the range, or value ± tolerance.
report::ReferenceRange target_range(const surrogate::BiomarkerTarget& t, const std::string& file) {
  if (t.is_range) return {t.min, t.max, format_number(t.min) + " to " + format_number(t.max), "target (" + file + ")"};
  return {t.value - t.tolerance, t.value + t.tolerance, format_number(t.value) + " ± " + format_number(t.tolerance),
          "target (" + file + ")"};
}

/// The calibration's page from the query page of the best point: its title, the misfit and the
/// starts in the metadata, the targets as the reference ranges of their biomarkers (the seed's
/// ranges stay on the others), and a table of the targets: achieved, misfit and, with the FOM's
/// biomarkers (--verify), the FOM's value and misfit.
report::ReportPage calibration_page(report::ReportPage page, const CalibrateCommandOptions& o,
                                    const surrogate::CalibrationResult& r, const surrogate::CalibrationSpec& spec,
                                    const std::map<std::string, double>& emulator, const std::map<std::string, double>* fom) {
  const std::string file = std::filesystem::path(o.targets).filename().string();
  page.title = "heartemu calibrate — " + std::filesystem::path(o.model).filename().string() + " to " + file;
  page.subtitle = "misfit " + format_number(r.misfit) + " after " + std::to_string(r.evaluations) + " emulator queries (" +
                  format_number(r.wall_seconds) + " s)" + (fom ? "; verified by one FOM run" : "");
  std::string starts;
  for (double m : r.start_misfits) starts += (starts.empty() ? "" : ", ") + format_number(m);
  page.metadata.insert(page.metadata.begin(), {{"targets", o.targets}, {"misfit", format_number(r.misfit)},
                                               {"best misfit per start", starts}});
  for (auto& row : page.biomarkers) {
    for (const auto& t : spec.targets) {
      if (t.name == row.name) row.reference = target_range(t, file);
    }
  }
  std::vector<std::string> header = {"target", "range", "emulator", "misfit"};
  if (fom) header.insert(header.end(), {"FOM", "FOM misfit", "emulator − FOM [%]"});
  report::Table table{header, {}};
  auto at = [](const std::map<std::string, double>& m, const std::string& k) {
    const auto it = m.find(k);
    return it == m.end() ? std::nan("") : it->second;
  };
  for (const auto& t : spec.targets) {
    const double e = at(emulator, t.name);
    std::vector<std::string> row = {t.name, target_range(t, file).text, format_number_or_na(e), format_number_or_na(t.misfit(e))};
    if (fom) {
      const double f = at(*fom, t.name);
      row.insert(row.end(), {format_number_or_na(f), format_number_or_na(t.misfit(f)), format_number_or_na(100.0 * (e - f) / f)});
    }
    table.rows.push_back(row);
  }
  report::Section targets{"Calibration targets",
                          "Misfit per target: ((b − value)/tolerance)² for a value, 0 inside a range and ((b − bound)/(max − "
                          "min))² outside (docs/emulators.md §4); the calibration minimizes their sum.",
                          {}};
  targets.tables.push_back(table);
  page.sections.insert(page.sections.begin(), targets);
  return page;
}
}  // namespace

int emulator_calibrate(const CalibrateCommandOptions& o, std::ostream& out, std::ostream& err) {
  return guarded(err, [&]() {
    const surrogate::Emulator emulator(surrogate::load_model(o.model));
    surrogate::CalibrationSpec spec = surrogate::load_calibration_spec(o.targets);
    spec.fixed.insert(spec.fixed.end(), o.overrides.begin(), o.overrides.end());
    std::ostringstream quiet;
    const surrogate::CalibrationResult r = surrogate::calibrate(emulator, spec, o.quiet ? static_cast<std::ostream&>(quiet) : err);
    const std::string dir = default_out(o.out_dir, "calibrate", o.targets);
    // The emulator's run at the best parameters (output contract), and calibration.json.
    const surrogate::QueryResult q = emulator.query(r.overrides);
    RunOutput run = surrogate::query_run_output(emulator, q, o.model);
    const report::ReportPage query_page = run.report;
    run.report = calibration_page(query_page, o, r, spec, q.biomarkers, nullptr);
    write_run_output(dir, run);
    std::ostringstream j;
    j << "{\n  \"misfit\": " << format_number_exact(r.misfit) << ",\n  \"evaluations\": " << r.evaluations
      << ",\n  \"wall_seconds\": " << format_number_exact(r.wall_seconds) << ",\n  \"parameters\": {";
    bool first = true;
    for (const auto& [k, v] : r.parameters) j << (first ? "" : ", ") << quote_string(k) << ": " << format_number_exact(v), first = false;
    j << "},\n  \"overrides\": [";
    for (std::size_t i = 0; i < r.overrides.size(); ++i) j << (i ? ", " : "") << quote_string(r.overrides[i]);
    j << "],\n  \"targets\": {";
    first = true;
    for (const auto& t : spec.targets) {
      const double b = q.biomarkers.count(t.name) ? q.biomarkers.at(t.name) : std::nan("");
      j << (first ? "\n" : ",\n") << "    " << quote_string(t.name) << ": {\"achieved\": " << format_number_exact(b)
        << (t.is_range ? ", \"min\": " + format_number_exact(t.min) + ", \"max\": " + format_number_exact(t.max)
                       : ", \"value\": " + format_number_exact(t.value) + ", \"tolerance\": " + format_number_exact(t.tolerance))
        << ", \"misfit\": " << format_number_exact(t.misfit(b)) << "}";
      first = false;
    }
    j << "\n  }";
    int status = 0;
    if (o.verify) {
      // One FOM run at the best parameters: `heartemu run` of the emulated case with the same --set.
      const auto& m = emulator.model();
      make_directories(dir);
      const std::string case_path = dir + "/fom_case.toml";
      write_file_atomic(case_path, m.base_case);
      RunOptions ro;
      ro.case_path = case_path;
      ro.overrides = r.overrides;
      ro.out_dir = dir + "/fom";
      ro.quiet = true;
      status = run_case(ro, out, err);
      if (status == 0) {
        surrogate::RunPair p;
        p.a = surrogate::read_run(dir);
        p.a.label = "emulator at the calibrated parameters";
        p.b = surrogate::read_run(dir + "/fom");
        p.b.label = "FOM at the calibrated parameters";
        const auto cmp = surrogate::compare_pairs({p});
        surrogate::write_comparison(dir + "/verify", cmp, "calibrate --verify: emulator vs FOM");
        j << ",\n  \"verify\": {";
        first = true;
        for (const auto& t : spec.targets) {
          const double fb = p.b.biomarkers.count(t.name) ? p.b.biomarkers.at(t.name) : std::nan("");
          const double eb = p.a.biomarkers.count(t.name) ? p.a.biomarkers.at(t.name) : std::nan("");
          j << (first ? "" : ", ") << quote_string(t.name) << ": {\"fom\": " << format_number_exact(fb)
            << ", \"emulator\": " << format_number_exact(eb) << ", \"fom_misfit\": " << format_number_exact(t.misfit(fb)) << "}";
          first = false;
        }
        j << "}";
        // The page again, with the FOM's biomarkers beside the emulator's.
        write_file_atomic(dir + "/report.html",
                          report::render_html(calibration_page(query_page, o, r, spec, q.biomarkers, &p.b.biomarkers)));
        if (!o.quiet) out << "verify: " << surrogate::summary_line(cmp) << " (" << dir << "/verify/compare.json)\n";
      }
    }
    j << "\n}\n";
    write_file_atomic(dir + "/calibration.json", j.str());
    if (!o.quiet) {
      out << "misfit " << format_number(r.misfit) << " after " << r.evaluations << " queries (" << format_number(r.wall_seconds)
          << " s)\nparameters:\n";
      for (const auto& [k, v] : r.parameters) out << "  " << k << " = " << format_number(v) << "\n";
      out << "targets:\n";
      for (const auto& t : spec.targets) {
        out << "  " << t.name << " = " << format_number(q.biomarkers.count(t.name) ? q.biomarkers.at(t.name) : std::nan(""))
            << (t.is_range ? "  (range [" + format_number(t.min) + ", " + format_number(t.max) + "])"
                           : "  (target " + format_number(t.value) + " ± " + format_number(t.tolerance) + ")")
            << "\n";
      }
      out << "output: " << dir << "/calibration.json\n";
    }
    return status;
  });
}

int emulator_sensitivity(const SensitivityCommandOptions& o, std::ostream& out, std::ostream& err) {
  return guarded(err, [&]() {
    const surrogate::Emulator emulator(surrogate::load_model(o.model));
    surrogate::SensitivitySpec spec = surrogate::load_sensitivity_spec(o.design);
    if (o.bootstrap >= 0) spec.bootstrap = o.bootstrap;
    // Warnings before the queries, also with --quiet (as query's).
    for (const auto& w : surrogate::extrapolation_warnings(emulator.model(), spec)) err << "heartemu: warning: " << w << "\n";
    std::ostringstream quiet;
    const auto r = surrogate::run_sensitivity(emulator, spec, o.quiet ? static_cast<std::ostream&>(quiet) : err, o.threads);
    const std::string dir = default_out(o.out_dir, "sensitivity", o.design);
    make_directories(dir);
    write_file_atomic(dir + "/sobol.json", surrogate::sensitivity_json(r));
    std::string csv = "biomarker,parameter,S1,S1_low,S1_high,ST,ST_low,ST_high\n";
    for (const auto& [b, idx] : r.indices) {
      for (std::size_t i = 0; i < idx.size(); ++i) {
        csv += b + "," + r.parameters[i] + "," + format_number_exact(idx[i].first) + "," + format_number_exact(idx[i].first_low) +
               "," + format_number_exact(idx[i].first_high) + "," + format_number_exact(idx[i].total) + "," +
               format_number_exact(idx[i].total_low) + "," + format_number_exact(idx[i].total_high) + "\n";
      }
    }
    write_file_atomic(dir + "/sobol.csv", csv);
    write_file_atomic(dir + "/report.html", surrogate::sensitivity_html(r, "heartemu sensitivity — " + emulator.model().name));
    if (!o.quiet) {
      out << r.queries << " queries in " << format_number(r.wall_seconds) << " s\n";
      for (const auto& b : surrogate::key_biomarkers()) {
        if (!r.indices.count(b)) continue;
        out << b << ":";
        for (std::size_t i = 0; i < r.parameters.size(); ++i) {
          out << " " << r.parameters[i] << " S1 " << format_number(r.indices.at(b)[i].first) << " ST "
              << format_number(r.indices.at(b)[i].total) << ";";
        }
        out << "\n";
      }
      out << "output: " << dir << "/sobol.json, report.html\n";
    }
    return 0;
  });
}

int emulator_compare(const CompareCommandOptions& o, std::ostream& out, std::ostream& err) {
  return guarded(err, [&]() {
    surrogate::Comparison cmp;
    std::string title;
    const bool a_is_model = std::filesystem::is_regular_file(o.a);
    if (a_is_model) {
      const surrogate::Emulator emulator(surrogate::load_model(o.a));
      cmp = surrogate::compare_with_dataset(emulator, o.b, o.test_split);
      for (const auto& label : cmp.left_out) {
        err << "heartemu: warning: " << label << " left out: the FOM did not reach a limit cycle\n";
      }
      title = "heartemu compare — emulator " + o.a + " vs dataset " + o.b;
    } else {
      if (!std::filesystem::exists(o.a + "/biomarkers.json")) throw InputError(o.a + ": not a run folder (no biomarkers.json) nor a model file");
      if (!std::filesystem::exists(o.b + "/biomarkers.json")) throw InputError(o.b + ": not a run folder (no biomarkers.json)");
      cmp = surrogate::compare_pairs({{surrogate::read_run(o.a), surrogate::read_run(o.b)}});
      title = "heartemu compare — " + o.a + " vs " + o.b;
    }
    const std::string dir = o.out_dir.empty() ? std::string("out/compare") : o.out_dir;
    surrogate::write_comparison(dir, cmp, title);
    if (!o.quiet) {
      out << surrogate::summary_line(cmp) << "\n";
      for (const auto& k : surrogate::key_biomarkers()) {
        if (!cmp.biomarkers.count(k)) continue;
        const auto& s = cmp.biomarkers.at(k);
        out << "  " << k << ": mean rel " << format_number(100 * s.mean_rel) << " %, max rel " << format_number(100 * s.max_rel)
            << " %, max abs " << format_number(s.max_abs) << " " << biomarker_unit(k) << "\n";
      }
      out << "output: " << dir << "/compare.json, compare.html\n";
    }
    return 0;
  });
}

}  // namespace heartemu::app
