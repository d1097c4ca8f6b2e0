#include "training/dataset.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/errors.hpp"
#include "core/output_files.hpp"
#include "core/run_output.hpp"
#include "core/text_format.hpp"
#include "training/json.hpp"
#include "training/sample_file.hpp"

namespace heartemu::training {

namespace fs = std::filesystem;

std::string DatasetPaths::sample(long long index) const { return samples_dir() + "/" + sample_file_name(index); }

std::string DatasetPaths::manifest(int shard_index, int shard_count) const {
  if (shard_count <= 1) return root + "/manifest.json";
  return root + "/manifest-shard-" + std::to_string(shard_index) + "-of-" + std::to_string(shard_count) + ".json";
}

std::string DatasetPaths::progress(int shard_index, int shard_count) const {
  if (shard_count <= 1) return root + "/progress.json";
  return root + "/progress-shard-" + std::to_string(shard_index) + "-of-" + std::to_string(shard_count) + ".json";
}

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string json_strings(const std::vector<std::string>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + quote_string(values[i]);
  return out + "]";
}

std::string json_number(double v) { return std::isfinite(v) ? format_number_exact(v) : std::string("null"); }

void identity_members(std::ostringstream& o, const DatasetIdentity& id, const std::string& indent) {
  o << indent << "\"format\": " << quote_string(kDatasetFormat) << ",\n"
    << indent << "\"format_version\": " << kDatasetFormatVersion << ",\n"
    << indent << "\"design_name\": " << quote_string(id.design_name) << ",\n"
    << indent << "\"design_sha256\": " << quote_string(id.design_sha256) << ",\n"
    << indent << "\"case_sha256\": " << quote_string(id.case_sha256) << ",\n"
    << indent << "\"kind\": " << quote_string(id.kind) << ",\n"
    << indent << "\"samples\": " << id.samples << ",\n"
    << indent << "\"point_names\": " << json_strings(id.point_names) << ",\n"
    << indent << "\"code_version\": " << quote_string(id.code_version) << ",\n"
    << indent << "\"created\": " << quote_string(id.created);
}

DatasetIdentity identity_of(const JsonValue& v) {
  if (!v.is_object() || v.string_or("format", "") != kDatasetFormat) {
    throw std::runtime_error("not a heartemu dataset (format is not \"" + std::string(kDatasetFormat) + "\")");
  }
  DatasetIdentity id;
  id.design_name = v.string_or("design_name", "");
  id.design_sha256 = v.string_or("design_sha256", "");
  id.case_sha256 = v.string_or("case_sha256", "");
  id.kind = v.string_or("kind", "");
  id.samples = static_cast<long long>(v.number_or("samples", 0));
  if (v.has("point_names")) {
    for (const auto& n : v.at("point_names").items) id.point_names.push_back(n.text);
  }
  id.code_version = v.string_or("code_version", "");
  id.created = v.string_or("created", "");
  return id;
}

std::vector<std::string> sorted_keys(const std::set<std::string>& s) { return {s.begin(), s.end()}; }

std::string fmt_seconds(double s) { return format_number(s) + " s"; }

}  // namespace

std::string identity_json(const DatasetIdentity& identity) {
  std::ostringstream o;
  o << "{\n";
  identity_members(o, identity, "  ");
  o << "\n}\n";
  return o.str();
}

DatasetIdentity read_identity(const std::string& path) {
  try {
    return identity_of(parse_json(read_text(path)));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

std::string manifest_json(const Manifest& m) {
  std::ostringstream o;
  o << "{\n";
  identity_members(o, m.identity, "  ");
  o << ",\n  \"shard\": " << quote_string(m.shard) << ",\n  \"updated\": " << quote_string(m.updated) << ",\n";
  std::map<std::string, long long> counts;
  for (const auto& e : m.entries) ++counts[e.status];
  o << "  \"counts\": {";
  std::size_t i = 0;
  for (const auto& [status, n] : counts) o << (i++ ? ", " : "") << quote_string(status) << ": " << n;
  o << "},\n  \"entries\": [";
  for (std::size_t k = 0; k < m.entries.size(); ++k) {
    const ManifestEntry& e = m.entries[k];
    o << (k ? ",\n" : "\n") << "    {\"index\": " << e.index << ", \"file\": " << quote_string(e.file)
      << ", \"status\": " << quote_string(e.status) << ", \"message\": " << quote_string(e.message)
      << ", \"sha256\": " << quote_string(e.sha256) << ", \"bytes\": " << e.bytes
      << ", \"wall_seconds\": " << json_number(e.wall_seconds) << ", \"host\": " << quote_string(e.host)
      << ", \"ranks\": " << e.ranks << ", \"attempt\": " << e.attempt
      << ", \"start_time\": " << quote_string(e.start_time) << ", \"end_time\": " << quote_string(e.end_time) << "}";
  }
  o << (m.entries.empty() ? "]\n}\n" : "\n  ]\n}\n");
  return o.str();
}

Manifest parse_manifest(const std::string& text) {
  const JsonValue v = parse_json(text);
  Manifest m;
  m.identity = identity_of(v);
  m.shard = v.string_or("shard", "");
  m.updated = v.string_or("updated", "");
  if (v.has("entries")) {
    for (const auto& item : v.at("entries").items) {
      ManifestEntry e;
      e.index = static_cast<long long>(item.number_or("index", -1));
      e.file = item.string_or("file", "");
      e.status = item.string_or("status", "");
      e.message = item.string_or("message", "");
      e.sha256 = item.string_or("sha256", "");
      e.bytes = static_cast<std::uintmax_t>(item.number_or("bytes", 0));
      e.wall_seconds = item.number_or("wall_seconds", 0);
      e.host = item.string_or("host", "");
      e.ranks = static_cast<long long>(item.number_or("ranks", 1));
      e.attempt = static_cast<long long>(item.number_or("attempt", 1));
      e.start_time = item.string_or("start_time", "");
      e.end_time = item.string_or("end_time", "");
      m.entries.push_back(std::move(e));
    }
  }
  return m;
}

std::map<long long, ManifestEntry> read_all_manifests(const DatasetPaths& paths) {
  std::vector<Manifest> manifests;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(paths.root, ec)) {
    const std::string name = entry.path().filename().string();
    if (!starts_with(name, "manifest") || entry.path().extension() != ".json") continue;
    try {
      manifests.push_back(parse_manifest(read_text(entry.path().string())));
    } catch (const std::exception&) {
      // Manifests are written atomically; one that does not parse is not ours: ignored.
    }
  }
  std::sort(manifests.begin(), manifests.end(),
            [](const Manifest& a, const Manifest& b) { return a.updated < b.updated; });
  std::map<long long, ManifestEntry> out;
  for (const auto& m : manifests) {
    for (const auto& e : m.entries) out[e.index] = e;
  }
  return out;
}

SamplePoints read_samples_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the dataset's samples.csv");
  SamplePoints p;
  std::string line;
  if (!std::getline(in, line)) throw InputError(path + ": empty");
  auto header = split(line, ',');
  if (header.empty() || header.front() != "sample") throw InputError(path + ": the header must start with \"sample\"");
  p.names.assign(header.begin() + 1, header.end());
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    auto cells = split(line, ',');
    if (cells.size() != header.size()) throw InputError(path + ":" + std::to_string(number) + ": wrong number of values");
    std::vector<double> row;
    for (std::size_t j = 1; j < cells.size(); ++j) row.push_back(std::strtod(cells[j].c_str(), nullptr));
    p.rows.push_back(std::move(row));
  }
  return p;
}

namespace {

struct Opened {
  DatasetPaths paths;
  DatasetIdentity identity;
  SamplePoints points;
};

Opened open_dataset(const std::string& root) {
  Opened d;
  d.paths.root = root;
  if (!fs::is_directory(root)) throw InputError(root + ": no such dataset folder");
  try {
    d.identity = read_identity(d.paths.identity());
  } catch (const std::runtime_error& e) {
    throw InputError(std::string(e.what()) + " (is " + root + " a dataset written by `heartemu snapshots`?)");
  }
  d.points = read_samples_csv(d.paths.samples_csv());
  if (static_cast<long long>(d.points.rows.size()) != d.identity.samples) {
    throw InputError(d.paths.samples_csv() + ": " + std::to_string(d.points.rows.size()) + " rows, dataset.json says " +
                     std::to_string(d.identity.samples) + " samples");
  }
  return d;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!(a[i] == b[i]) && !(std::isnan(a[i]) && std::isnan(b[i]))) return false;
  }
  return true;
}

}  // namespace

ValidationReport validate_dataset(const std::string& root) {
  const Opened d = open_dataset(root);
  ValidationReport r;
  r.expected = d.identity.samples;
  const auto manifest = read_all_manifests(d.paths);
  std::set<std::string> expected_files;
  for (long long i = 0; i < d.identity.samples; ++i) {
    const std::string path = d.paths.sample(i);
    const std::string name = sample_file_name(i);
    expected_files.insert(name);
    if (!fs::exists(path)) {
      r.problems.push_back(name + ": missing (rerun `heartemu snapshots` to complete the dataset)");
      continue;
    }
    const SampleCheck c = verify_sample_file(path);
    if (!c.ok) {
      r.problems.push_back(name + ": corrupt: " + c.problem);
      continue;
    }
    if (c.record.index != i) {
      r.problems.push_back(name + ": holds sample " + std::to_string(c.record.index));
      continue;
    }
    if (c.record.design_sha256 != d.identity.design_sha256 || c.record.case_sha256 != d.identity.case_sha256) {
      r.problems.push_back(name + ": written for another design or base case");
      continue;
    }
    if (c.record.point_names != d.identity.point_names ||
        !same_bits(c.record.point, d.points.rows[static_cast<std::size_t>(i)])) {
      r.problems.push_back(name + ": its point differs from samples.csv row " + std::to_string(i));
      continue;
    }
    auto m = manifest.find(i);
    if (m == manifest.end()) {
      r.warnings.push_back(name + ": not in the manifest (it is rebuilt by the next `heartemu snapshots`)");
    } else if (m->second.sha256 != c.file_sha256) {
      r.problems.push_back(name + ": file checksum " + c.file_sha256.substr(0, 12) + "... differs from the manifest's " +
                           m->second.sha256.substr(0, 12) + "...");
      continue;
    }
    if (c.record.status == kStatusOk) ++r.ok;
    else ++r.failed_by_status[c.record.status];
  }
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(d.paths.samples_dir(), ec)) {
    const std::string name = entry.path().filename().string();
    if (expected_files.count(name)) continue;
    r.warnings.push_back("samples/" + name + ": not a sample of this design (a leftover temporary file?)");
  }
  return r;
}

int dataset_validate(const std::string& root, std::ostream& out, std::ostream& err) {
  const ValidationReport r = validate_dataset(root);
  for (const auto& w : r.warnings) err << "warning: " << w << "\n";
  for (const auto& p : r.problems) out << "problem: " << p << "\n";
  long long failed = 0;
  for (const auto& [s, n] : r.failed_by_status) failed += n;
  out << root << ": " << (r.valid() ? "valid" : "INVALID") << ": " << r.expected << " samples, " << r.ok << " ok, "
      << failed << " recorded as failed";
  if (!r.failed_by_status.empty()) {
    out << " (";
    std::size_t i = 0;
    for (const auto& [s, n] : r.failed_by_status) out << (i++ ? ", " : "") << n << " " << s;
    out << ")";
  }
  out << ", " << r.problems.size() << " problems\n";
  return r.valid() ? 0 : kExitDatasetInvalid;
}

int dataset_info(const std::string& root, std::ostream& out, std::ostream& err) {
  const Opened d = open_dataset(root);
  out << "dataset      " << root << "\n"
      << "design       " << d.identity.design_name << " (sha256 " << d.identity.design_sha256.substr(0, 12) << "...)\n"
      << "kind         " << d.identity.kind << "\n"
      << "code version " << d.identity.code_version << "\n"
      << "created      " << d.identity.created << "\n"
      << "samples      " << d.identity.samples << "\n";
  std::map<std::string, long long> by_status;
  long long present = 0, unreadable = 0;
  std::uintmax_t bytes = 0;
  double wall = 0.0;
  std::set<std::string> hosts, biomarkers;
  std::size_t series_rows = 0, series_columns = 0;
  std::vector<long long> not_periodic;
  for (long long i = 0; i < d.identity.samples; ++i) {
    const std::string path = d.paths.sample(i);
    if (!fs::exists(path)) continue;
    ++present;
    std::error_code ec;
    bytes += fs::file_size(path, ec);
    try {
      const SampleRecord rec = read_sample_record(path);
      ++by_status[rec.status];
      wall += rec.wall_seconds;
      hosts.insert(rec.host);
      if (rec.status == kStatusOk) {
        const SampleData s = read_sample(path, biomarkers.empty());
        if (!reached_limit_cycle(s)) not_periodic.push_back(i);
        if (biomarkers.empty()) {
          for (const auto& [k, v] : s.biomarkers) biomarkers.insert(k);
          series_rows = s.series.rows();
          series_columns = s.series.names.size();
        }
      }
    } catch (const std::exception&) {
      ++unreadable;
    }
  }
  out << "present      " << present << " (";
  std::size_t k = 0;
  for (const auto& [s, n] : by_status) out << (k++ ? ", " : "") << n << " " << s;
  if (unreadable) out << (k ? ", " : "") << unreadable << " unreadable";
  out << "), " << d.identity.samples - present << " missing\n";
  if (by_status.count(kStatusOk)) {
    out << "limit cycle  " << by_status[kStatusOk] - static_cast<long long>(not_periodic.size()) << " of "
        << by_status[kStatusOk] << " ok samples reached it";
    if (!not_periodic.empty()) {
      out << " (not periodic, left out by train and compare:";
      for (long long i : not_periodic) out << " " << i;
      out << ")";
    }
    out << "\n";
  }
  out << "size         " << format_number(static_cast<double>(bytes) / 1e6) << " MB\n"
      << "FOM time     " << fmt_seconds(wall) << " in total over " << hosts.size() << " host(s)\n";
  if (series_columns) {
    out << "series       " << series_columns << " columns x " << series_rows << " rows (last beat)\n";
  }
  if (!biomarkers.empty()) {
    out << "biomarkers   ";
    std::size_t n = 0;
    for (const auto& b : biomarkers) out << (n++ ? " " : "") << b;
    out << "\n";
  }
  out << "parameters   (design range over the samples)\n";
  for (std::size_t j = 0; j < d.points.names.size(); ++j) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& row : d.points.rows) {
      lo = std::min(lo, row[j]);
      hi = std::max(hi, row[j]);
    }
    out << "  " << d.points.names[j] << "  [" << format_number(lo) << ", " << format_number(hi) << "]\n";
  }
  (void)err;
  return 0;
}

namespace {

void copy_file_atomic(const std::string& from, const std::string& to) {
  const std::string part = to + ".part-" + std::to_string(::getpid());
  std::error_code ec;
  fs::copy_file(from, part, fs::copy_options::overwrite_existing, ec);
  if (ec) {
    std::remove(part.c_str());
    throw std::runtime_error("cannot copy " + from + " to " + part + ": " + ec.message());
  }
  if (std::rename(part.c_str(), to.c_str()) != 0) {
    std::remove(part.c_str());
    throw std::runtime_error("cannot rename " + part + " to " + to);
  }
}

}  // namespace

int dataset_merge(const std::string& out_root, const std::vector<std::string>& inputs, std::ostream& out,
                  std::ostream& err) {
  if (inputs.empty()) throw InputError("dataset merge: no input datasets");
  std::vector<Opened> sets;
  for (const auto& in : inputs) sets.push_back(open_dataset(in));
  for (const auto& s : sets) {
    if (s.identity.design_sha256 != sets.front().identity.design_sha256 ||
        s.identity.case_sha256 != sets.front().identity.case_sha256) {
      throw InputError("dataset merge: " + s.paths.root + " was made from another design or base case than " +
                       sets.front().paths.root + " (only datasets of the same design merge)");
    }
  }
  DatasetPaths target{out_root};
  if (fs::exists(target.identity())) {
    const DatasetIdentity existing = read_identity(target.identity());
    if (existing.design_sha256 != sets.front().identity.design_sha256) {
      throw InputError("dataset merge: " + out_root + " already holds a dataset of another design");
    }
  }
  make_directories(target.samples_dir());
  const Opened& first = sets.front();
  for (const auto& [from, to] : {std::pair{first.paths.design(), target.design()},
                                 std::pair{first.paths.base_case(), target.base_case()},
                                 std::pair{first.paths.samples_csv(), target.samples_csv()},
                                 std::pair{first.paths.identity(), target.identity()}}) {
    if (fs::weakly_canonical(from) != fs::weakly_canonical(to)) copy_file_atomic(from, to);
  }
  Manifest manifest;
  manifest.identity = first.identity;
  long long copied = 0, kept = 0, skipped = 0;
  for (long long i = 0; i < first.identity.samples; ++i) {
    // The target's own verified file, then the inputs in order; "ok" beats a recorded failure.
    std::optional<SampleCheck> best;
    std::string best_path;
    auto consider = [&](const std::string& path, const Opened& set) {
      if (!fs::exists(path)) return;
      SampleCheck c = verify_sample_file(path);
      const bool identity_ok = c.ok && c.record.index == i && c.record.design_sha256 == set.identity.design_sha256 &&
                               same_bits(c.record.point, set.points.rows[static_cast<std::size_t>(i)]);
      if (!identity_ok) {
        if (path != target.sample(i)) {
          err << "warning: " << path << ": skipped (" << (c.ok ? "identity mismatch" : c.problem) << ")\n";
          ++skipped;
        }
        return;
      }
      if (!best || (best->record.status != kStatusOk && c.record.status == kStatusOk)) {
        best = c;
        best_path = path;
      }
    };
    if (fs::exists(target.identity()) && fs::exists(target.sample(i))) consider(target.sample(i), first);
    for (const auto& s : sets) consider(s.paths.sample(i), s);
    if (!best) continue;
    if (fs::weakly_canonical(best_path) != fs::weakly_canonical(target.sample(i))) {
      copy_file_atomic(best_path, target.sample(i));
      ++copied;
    } else {
      ++kept;
    }
    ManifestEntry e;
    e.index = i;
    e.file = "samples/" + sample_file_name(i);
    e.status = best->record.status;
    e.message = best->record.message;
    e.sha256 = best->file_sha256;
    e.bytes = best->bytes;
    e.wall_seconds = best->record.wall_seconds;
    e.host = best->record.host;
    e.ranks = best->record.ranks;
    e.attempt = best->record.attempt;
    e.start_time = best->record.start_time;
    e.end_time = best->record.end_time;
    manifest.entries.push_back(e);
  }
  manifest.updated = utc_now();
  write_file_atomic(target.manifest(), manifest_json(manifest));
  const long long missing = first.identity.samples - static_cast<long long>(manifest.entries.size());
  out << out_root << ": merged " << inputs.size() << " dataset(s): " << manifest.entries.size() << " of "
      << first.identity.samples << " samples (" << copied << " copied, " << kept << " already there, " << skipped
      << " skipped), " << missing << " missing\n";
  return 0;
}

int dataset_export_csv(const std::string& root, const std::string& out_path, bool series, std::ostream& out,
                       std::ostream& err) {
  const Opened d = open_dataset(root);
  std::vector<SampleData> samples;
  for (long long i = 0; i < d.identity.samples; ++i) {
    const std::string path = d.paths.sample(i);
    if (!fs::exists(path)) continue;
    const SampleCheck c = verify_sample_file(path);
    if (!c.ok) {
      err << "warning: " << path << ": skipped: " << c.problem << "\n";
      continue;
    }
    if (series && c.record.status != kStatusOk) continue;
    samples.push_back(read_sample(path, series));
  }
  std::ostringstream csv;
  if (!series) {
    std::set<std::string> names;
    for (const auto& s : samples) {
      for (const auto& [k, v] : s.biomarkers) names.insert(k);
    }
    csv << "sample,status";
    for (const auto& n : d.identity.point_names) csv << "," << n;
    for (const auto& n : names) csv << "," << n;
    csv << ",limit_cycle\n";  // 1: the run reached its limit cycle (reached_limit_cycle), 0: not; empty: failed
    for (const auto& s : samples) {
      csv << s.record.index << "," << s.record.status;
      for (double v : s.record.point) csv << "," << format_number_exact(v);
      for (const auto& n : names) {
        auto it = s.biomarkers.find(n);
        csv << ",";
        if (it != s.biomarkers.end() && std::isfinite(it->second)) csv << format_number_exact(it->second);
      }
      csv << "," << (s.record.status == kStatusOk ? (reached_limit_cycle(s) ? "1" : "0") : "");
      csv << "\n";
    }
  } else {
    std::set<std::string> set;
    for (const auto& s : samples) set.insert(s.series.names.begin(), s.series.names.end());
    std::vector<std::string> names = sorted_keys(set);
    auto t = std::find(names.begin(), names.end(), "t");
    if (t != names.end()) std::rotate(names.begin(), t, t + 1);
    csv << "sample";
    for (const auto& n : names) csv << "," << n;
    csv << "\n";
    for (const auto& s : samples) {
      for (std::size_t r = 0; r < s.series.rows(); ++r) {
        csv << s.record.index;
        for (const auto& n : names) {
          csv << ",";
          if (s.series.has(n)) csv << format_number_exact(s.series.column(n)[r]);
        }
        csv << "\n";
      }
    }
  }
  if (out_path.empty()) {
    out << csv.str();
  } else {
    write_file_atomic(out_path, csv.str());
  }
  return 0;
}

}  // namespace heartemu::training
