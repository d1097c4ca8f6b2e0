#include "apps/commands.hpp"
#include "apps/guarded.hpp"
#include "apps/mesh_commands.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <sstream>

#include "core/errors.hpp"
#include "core/hemodynamic_biomarkers.hpp"
#include "core/io/run_writer.hpp"
#include "core/physiological_ranges.hpp"
#include "core/text_format.hpp"
#include "default_case.hpp"
#include "fom/cell/cell_driver.hpp"
#include "fom/circulation/circulation_driver.hpp"
#include "fom/lumped/lumped_driver.hpp"
#include "fom/ep/ep_driver.hpp"

namespace heartemu::app {

const std::vector<CaseKind>& case_kinds() {
  static const std::vector<CaseKind> kinds = {circulation::circulation_case_kind(), cell::cell_case_kind(),
                                                lumped::lumped_case_kind(), mesh_case_kind(), ep::ep_case_kind()};
  return kinds;
}

const CaseKind& find_case_kind(const std::string& name, const std::string& where) {
  std::string known;
  for (const auto& k : case_kinds()) {
    if (k.name == name) return k;
    known += (known.empty() ? "" : ", ") + k.name;
  }
  if (name.empty()) throw InputError(where + ": missing top-level key `kind` (one of: " + known + ")");
  throw InputError(where + ": kind: unknown case kind \"" + name + "\" (one of: " + known + ")");
}

const char* default_case_text() { return kDefaultCaseText; }

namespace {

struct ResolvedCase {
  RawCase raw;
  const CaseKind* kind = nullptr;
  ParameterRegistry registry;
  ParameterValues values;
};

ResolvedCase resolve(const std::string& path, const std::vector<std::string>& overrides) {
  ResolvedCase c;
  c.raw = path.empty() ? parse_case_text(kDefaultCaseText, "") : load_case_file(path);
  for (const auto& o : overrides) c.raw.apply_override(o);
  c.kind = &find_case_kind(c.raw.kind, c.raw.label());
  c.kind->declare(c.raw, c.registry);
  c.values = resolve_case(c.raw, c.registry);
  return c;
}

std::string status_of(double value, const std::optional<report::ReferenceRange>& range) {
  if (!range) return "";
  if (value < range->low) return "below";
  if (value > range->high) return "above";
  return "ok";
}

/// Left-aligns UTF-8 text in a field of `width` characters (setw counts bytes, and "±" is two).
std::string pad_utf8(const std::string& text, std::size_t width) {
  std::size_t characters = 0;
  for (unsigned char c : text) {
    if ((c & 0xC0) != 0x80) ++characters;
  }
  return text + std::string(characters < width ? width - characters : 1, ' ');
}

void print_biomarkers(const std::map<std::string, double>& biomarkers, std::ostream& out) {
  out << std::left << std::setw(14) << "biomarker" << std::right << std::setw(11) << "value" << "  "
      << std::left << std::setw(6) << "unit" << std::setw(16) << "physiological" << "status\n";
  for (const auto& name : biomarker_display_order(biomarkers)) {
    const double value = biomarkers.at(name);
    const auto range = physiological_range(name);
    char number[32];
    // Four significant digits at least, two decimals for the hemodynamic magnitudes.
    if (std::fabs(value) >= 100.0) std::snprintf(number, sizeof number, "%.2f", value);
    else std::snprintf(number, sizeof number, "%.4g", value);
    out << std::left << std::setw(14) << name << std::right << std::setw(11) << number << "  " << std::left
        << std::setw(6) << biomarker_unit(name) << pad_utf8(range ? range->text : "", 16)
        << status_of(value, range) << "\n";
  }
}

}  // namespace

int run_case(const RunOptions& options, std::ostream& out, std::ostream& err) {
  return guarded(err, [&]() {
    ResolvedCase c = resolve(options.case_path, options.overrides);
    std::string out_dir = options.out_dir;
    if (out_dir.empty()) {
      const std::string stem = options.case_path.empty()
                                   ? std::string("default")
                                   : std::filesystem::path(options.case_path).stem().string();
      out_dir = "out/" + stem;
    }
    ProgressLine progress(c.kind->name);
    RunOutput run = c.kind->run(c.raw, c.values, progress);
    run.case_text = c.raw.text;
    run.overrides = options.overrides;
    run.resolved_case_text = resolved_case_text(c.kind->name, c.registry, c.values);
    numeric_parameter_vector(c.registry, c.values, run.parameter_names, run.parameter_values);
    if (run.rank != 0) return 0;  // under mpirun rank 0 alone writes the output and prints
    try {
      write_run_output(out_dir, run);
      if (run.write_fields) run.write_fields(out_dir + "/fields");
    } catch (const std::runtime_error& e) {
      throw InputError(std::string("cannot write the output: ") + e.what());
    }
    if (!options.quiet) {
      print_biomarkers(run.biomarkers, out);
      out << "\nreport: " << std::filesystem::absolute(out_dir + "/report.html").lexically_normal().string()
          << "\n";
    }
    return 0;
  });
}

int case_keys(const std::string& prefix, std::ostream& out, std::ostream& err) {
  return guarded(err, [&]() {
    ParameterRegistry all;
    for (const auto& kind : case_kinds()) {
      std::vector<std::string> variants = {""};
      variants.insert(variants.end(), kind.variants.begin(), kind.variants.end());
      for (const auto& variant : variants) {
        RawCase raw = parse_case_text("kind = \"" + kind.name + "\"\n", "<keys>");
        for (const auto& row : kind.array_examples) raw.apply_override(row);
        if (!variant.empty()) raw.apply_override(variant);
        ParameterRegistry r;
        kind.declare(raw, r);
        for (const auto& s : r.specs()) {
          if (!all.find(s.key)) all.add(s);
        }
      }
    }
    std::size_t shown = 0;
    for (const auto* s : all.with_prefix(prefix)) {
      out << s->key << "  " << type_name(s->type) << " = " << to_toml(s->default_value);
      if (!s->unit.empty()) out << " [" << s->unit << "]";
      if (s->type != ParameterType::text || !s->choices.empty()) out << " " << s->range_text();
      out << "  " << s->meaning;
      if (!s->source.empty()) out << " (" << s->source << ")";
      out << "\n";
      ++shown;
    }
    if (shown == 0) throw InputError("no parameter key starts with \"" + prefix + "\"");
    return 0;
  });
}

int case_template(const std::string& kind_name, const std::vector<std::string>& overrides, std::ostream& out,
                  std::ostream& err) {
  return guarded(err, [&]() {
    const CaseKind& kind = find_case_kind(kind_name, "template");
    RawCase raw = parse_case_text("kind = \"" + kind.name + "\"\n", "<template>");
    for (const auto& row : kind.array_examples) raw.apply_override(row);
    for (const auto& o : overrides) raw.apply_override(o);
    ParameterRegistry r;
    kind.declare(raw, r);
    const ParameterValues values = resolve_case(raw, r);  // validates the structural overrides
    out << case_template_text(kind.name, kind.description, r, &values);
    return 0;
  });
}

int case_check(const std::string& path, const std::vector<std::string>& overrides, std::ostream& out,
               std::ostream& err) {
  return guarded(err, [&]() {
    ResolvedCase c = resolve(path, overrides);
    std::size_t set = 0;
    for (const auto& [key, value] : c.values.all()) {
      (void)value;
      if (c.values.origin(key).kind != ValueOrigin::Kind::default_value) ++set;
    }
    out << path << ": ok (kind " << c.kind->name << ", " << c.registry.size() << " parameters, " << set
        << " set by the case, " << c.registry.size() - set << " defaults)\n";
    return 0;
  });
}

}  // namespace heartemu::app
