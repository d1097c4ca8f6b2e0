#include "surrogate/emulator_model.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/errors.hpp"
#include "core/output_files.hpp"
#include "core/text_format.hpp"
#include "training/json.hpp"

namespace heartemu::surrogate {

namespace {

std::string num(double v) { return format_number_exact(v); }

std::string numbers(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
  return s + "]";
}

std::string strings(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + quote_string(v[i]);
  return s + "]";
}

std::string string_map(const std::map<std::string, std::string>& m, const std::string& indent) {
  std::string s = "{";
  bool first = true;
  for (const auto& [k, v] : m) {
    s += (first ? "\n" : ",\n") + indent + "  " + quote_string(k) + ": " + quote_string(v);
    first = false;
  }
  return s + (first ? "}" : "\n" + indent + "}");
}

using training::JsonValue;

const JsonValue& member(const JsonValue& v, const std::string& key, const std::string& where) {
  if (!v.is_object() || !v.has(key)) throw InputError(where + ": missing \"" + key + "\"");
  return v.members.at(key);
}
double number(const JsonValue& v, const std::string& key, const std::string& where) {
  const JsonValue& m = member(v, key, where);
  if (m.type != JsonValue::Type::number) throw InputError(where + ": \"" + key + "\" is not a number");
  return m.number;
}
std::string text(const JsonValue& v, const std::string& key, const std::string& where) {
  const JsonValue& m = member(v, key, where);
  if (m.type != JsonValue::Type::string) throw InputError(where + ": \"" + key + "\" is not a string");
  return m.text;
}
std::vector<double> number_list(const JsonValue& v, const std::string& key, const std::string& where) {
  std::vector<double> out;
  for (const auto& item : member(v, key, where).items) out.push_back(item.number);
  return out;
}

}  // namespace

const ModelInput* EmulatorModel::input(const std::string& key) const {
  for (const auto& i : inputs) {
    if (i.key == key) return &i;
  }
  return nullptr;
}

std::size_t EmulatorModel::chamber_index(const std::string& chamber_name) const {
  for (std::size_t c = 0; c < chambers.size(); ++c) {
    if (chambers[c].name == chamber_name) return c;
  }
  throw InputError("emulator " + name + ": no chamber " + chamber_name);
}

const ChamberNet& EmulatorModel::chamber(const std::string& chamber_name) const {
  return chambers[chamber_index(chamber_name)];
}

std::string model_json(const EmulatorModel& m) {
  std::ostringstream o;
  o << "{\n  \"format\": " << quote_string(kModelFormat) << ",\n  \"format_version\": " << kModelFormatVersion
    << ",\n  \"name\": " << quote_string(m.name) << ",\n  \"kind\": " << quote_string(m.kind)
    << ",\n  \"case_label\": " << quote_string(m.case_label) << ",\n  \"dt\": " << num(m.dt) << ",\n  \"inputs\": [";
  for (std::size_t i = 0; i < m.inputs.size(); ++i) {
    const auto& in = m.inputs[i];
    o << (i ? ",\n" : "\n") << "    {\"key\": " << quote_string(in.key) << ", \"unit\": " << quote_string(in.unit)
      << ", \"min\": " << num(in.min) << ", \"max\": " << num(in.max) << ", \"reference\": " << num(in.reference)
      << ", \"meaning\": " << quote_string(in.meaning) << ", \"learned\": " << (in.learned ? "true" : "false") << "}";
  }
  o << "\n  ],\n  \"chambers\": [";
  for (std::size_t c = 0; c < m.chambers.size(); ++c) {
    const auto& ch = m.chambers[c];
    o << (c ? ",\n" : "\n") << "    {\n      \"name\": " << quote_string(ch.name) << ",\n      \"theta\": " << strings(ch.theta)
      << ",\n      \"activation\": [";
    for (std::size_t a = 0; a < ch.activation.size(); ++a) {
      o << (a ? ", " : "") << "{\"key\": " << quote_string(ch.activation[a].key)
        << ", \"weight\": " << num(ch.activation[a].weight) << "}";
    }
    o << "],\n      \"spread\": [";
    for (std::size_t a = 0; a < ch.spread.size(); ++a) {
      o << (a ? ", " : "") << "{\"key\": " << quote_string(ch.spread[a].key) << ", \"weight\": " << num(ch.spread[a].weight) << "}";
    }
    o << "],\n      \"segments_key\": " << quote_string(ch.segments_key) << ",\n      \"decays\": " << numbers(ch.decays);
    o << ",\n      \"drive_scale\": " << num(ch.drive_scale) << ", \"permissivity_scale\": " << num(ch.permissivity_scale)
      << ",\n      \"latent\": " << ch.latent << (ch.steady_input ? ", \"steady_input\": true" : "")
      << (ch.steady_reference ? ", \"steady_reference\": true" : "") << (ch.log_drive ? ", \"log_drive\": true" : "")
      << (ch.segment_states ? ", \"segment_states\": true" : "")
      << ", \"harmonics\": " << ch.harmonics << ", \"time_scale\": " << num(ch.time_scale) << ",\n      \"layers\": [";
    for (std::size_t l = 0; l < ch.layers.size(); ++l) {
      const auto& L = ch.layers[l];
      o << (l ? ",\n" : "\n") << "        {\"rows\": " << L.rows << ", \"cols\": " << L.cols << ", \"W\": " << numbers(L.W)
        << ", \"b\": " << numbers(L.b) << "}";
    }
    o << "\n      ]\n    }";
  }
  o << "\n  ],\n  \"dataset\": " << string_map(m.dataset, "  ") << ",\n  \"training\": " << string_map(m.training, "  ")
    << ",\n  \"errors\": {";
  bool first = true;
  for (const auto& [split, metrics] : m.errors) {
    o << (first ? "\n" : ",\n") << "    " << quote_string(split) << ": {";
    bool f2 = true;
    for (const auto& [k, v] : metrics) {
      o << (f2 ? "\n" : ",\n") << "      " << quote_string(k) << ": " << num(v);
      f2 = false;
    }
    o << (f2 ? "}" : "\n    }");
    first = false;
  }
  o << (first ? "}" : "\n  }") << ",\n  \"base_case\": " << quote_string(m.base_case) << "\n}\n";
  return o.str();
}

void save_model(const std::string& path, const EmulatorModel& model) { write_file_atomic(path, model_json(model)); }

EmulatorModel parse_model(const std::string& text_in, const std::string& label) {
  JsonValue root;
  try {
    root = training::parse_json(text_in);
  } catch (const std::exception& e) {
    throw InputError(label + ": not a JSON emulator model: " + e.what());
  }
  if (!root.is_object() || root.string_or("format", "") != kModelFormat) {
    throw InputError(label + ": not an emulator model (format \"" + std::string(kModelFormat) + "\" expected)");
  }
  if (static_cast<int>(root.number_or("format_version", 0)) != kModelFormatVersion) {
    throw InputError(label + ": emulator format_version " + format_number(root.number_or("format_version", 0)) +
                     " is not supported (this build reads version " + std::to_string(kModelFormatVersion) +
                     "; retrain the model with `heartemu train`)");
  }
  EmulatorModel m;
  m.name = text(root, "name", label);
  m.kind = text(root, "kind", label);
  m.case_label = text(root, "case_label", label);
  m.base_case = text(root, "base_case", label);
  m.dt = number(root, "dt", label);
  for (const auto& in : member(root, "inputs", label).items) {
    ModelInput i;
    i.key = text(in, "key", label);
    i.unit = text(in, "unit", label);
    i.min = number(in, "min", label);
    i.max = number(in, "max", label);
    i.reference = number(in, "reference", label);
    i.meaning = in.string_or("meaning", "");
    i.learned = !in.has("learned") || in.at("learned").boolean;
    m.inputs.push_back(i);
  }
  for (const auto& cv : member(root, "chambers", label).items) {
    ChamberNet c;
    const std::string where = label + ": chamber";
    c.name = text(cv, "name", where);
    for (const auto& t : member(cv, "theta", where).items) c.theta.push_back(t.text);
    for (const auto& a : member(cv, "activation", where).items) {
      c.activation.push_back({text(a, "key", where), number(a, "weight", where)});
    }
    for (const auto& a : member(cv, "spread", where).items) c.spread.push_back({text(a, "key", where), number(a, "weight", where)});
    c.segments_key = text(cv, "segments_key", where);
    c.decays = number_list(cv, "decays", where);
    c.drive_scale = number(cv, "drive_scale", where);
    c.permissivity_scale = number(cv, "permissivity_scale", where);
    c.latent = static_cast<int>(number(cv, "latent", where));
    c.steady_input = cv.has("steady_input") && cv.at("steady_input").boolean;
    c.steady_reference = cv.has("steady_reference") && cv.at("steady_reference").boolean;
    c.log_drive = cv.has("log_drive") && cv.at("log_drive").boolean;
    c.segment_states = cv.has("segment_states") && cv.at("segment_states").boolean;
    c.harmonics = static_cast<int>(number(cv, "harmonics", where));
    c.time_scale = number(cv, "time_scale", where);
    int cols = c.input_size();
    for (const auto& lv : member(cv, "layers", where).items) {
      DenseLayer L;
      L.rows = static_cast<int>(number(lv, "rows", where));
      L.cols = static_cast<int>(number(lv, "cols", where));
      L.W = number_list(lv, "W", where);
      L.b = number_list(lv, "b", where);
      if (L.cols != cols || L.W.size() != static_cast<std::size_t>(L.rows * L.cols) ||
          L.b.size() != static_cast<std::size_t>(L.rows)) {
        throw InputError(where + " " + c.name + ": layer shapes do not chain");
      }
      cols = L.rows;
      c.layers.push_back(std::move(L));
    }
    if (c.layers.empty() || cols != 2 * c.latent) {
      throw InputError(where + " " + c.name + ": the output layer must have 2 x latent rows (gate targets and rates)");
    }
    m.chambers.push_back(std::move(c));
  }
  if (root.has("dataset")) {
    for (const auto& [k, v] : root.at("dataset").members) m.dataset[k] = v.text;
  }
  if (root.has("training")) {
    for (const auto& [k, v] : root.at("training").members) m.training[k] = v.text;
  }
  if (root.has("errors")) {
    for (const auto& [split, metrics] : root.at("errors").members) {
      for (const auto& [k, v] : metrics.members) m.errors[split][k] = v.number;
    }
  }
  return m;
}

EmulatorModel load_model(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the emulator model");
  std::ostringstream s;
  s << in.rdbuf();
  return parse_model(s.str(), path);
}

}  // namespace heartemu::surrogate
