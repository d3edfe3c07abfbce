#include "h2vtol/engine/study.hpp"

#include <charconv>
#include <fstream>
#include <map>
#include <sstream>
#include <toml++/toml.h>

#include "h2vtol/engine/fields.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

std::string where(const std::string& source, int line) {
  return line > 0 ? source + ":" + std::to_string(line) + ": " : source + ": ";
}

std::string type_name(FieldType t) {
  switch (t) {
    case FieldType::real: return "a number";
    case FieldType::integer: return "an integer";
    case FieldType::choice: return "a string";
    case FieldType::text: return "a string";
  }
  return "";
}

std::string unknown_field_message(std::string_view path) {
  std::string msg = "unknown field '" + std::string(path) + "'";
  const std::string near = closest_field(path);
  if (!near.empty()) msg += " (did you mean '" + near + "'?)";
  msg += "; `h2vtol fields` lists them all";
  return msg;
}

bool is_prefix_of_a_field(std::string_view prefix) {
  for (const FieldSpec& f : study_fields()) {
    if (f.path.size() > prefix.size() && f.path.substr(0, prefix.size()) == prefix &&
        f.path[prefix.size()] == '.') {
      return true;
    }
  }
  return false;
}

// Loader state: where each field was set, for messages.
struct Loader {
  Study study;
  std::string source;
  std::map<std::string, int> lines;  // path -> line (0: --set)

  void set_number(const FieldSpec& f, double v, int line, const std::string& shown) {
    if (!f.in_range(v)) {
      throw InputError(where(source, line) + std::string(f.path) + " = " + shown +
                       ": must be in " + f.range_text() +
                       (f.unit == "-" ? std::string() : " " + std::string(f.unit)));
    }
    if (f.type == FieldType::integer) {
      f.set_choice(study, static_cast<int>(v));
    } else {
      f.set_real(study, v);
    }
    record(f, line);
  }

  void set_choice(const FieldSpec& f, const std::string& v, int line) {
    for (size_t i = 0; i < f.choices.size(); ++i) {
      if (f.choices[i] == v) {
        f.set_choice(study, static_cast<int>(i));
        record(f, line);
        return;
      }
    }
    throw InputError(where(source, line) + std::string(f.path) + " = \"" + v + "\": must be " +
                     f.range_text());
  }

  void record(const FieldSpec& f, int line) {
    const std::string path(f.path);
    if (!lines.count(path)) study.fields_set.push_back(path);
    lines[path] = line;
  }

  void apply_node(const FieldSpec& f, const toml::node& node, int line) {
    const std::string path(f.path);
    auto wrong_type = [&]() {
      throw InputError(where(source, line) + path + ": expected " + type_name(f.type) +
                       ", got " + std::string(describe(node)));
    };
    switch (f.type) {
      case FieldType::real: {
        if (auto i = node.as_integer()) {
          const double v = static_cast<double>(i->get());
          set_number(f, v, line, std::to_string(i->get()));
        } else if (auto d = node.as_floating_point()) {
          std::ostringstream shown;
          shown.precision(10);
          shown << d->get();
          set_number(f, d->get(), line, shown.str());
        } else {
          wrong_type();
        }
        break;
      }
      case FieldType::integer: {
        auto i = node.as_integer();
        if (!i) wrong_type();
        const int64_t v = i->get();
        set_number(f, static_cast<double>(v), line, std::to_string(v));
        break;
      }
      case FieldType::choice: {
        auto s = node.as_string();
        if (!s) wrong_type();
        set_choice(f, s->get(), line);
        break;
      }
      case FieldType::text: {
        auto s = node.as_string();
        if (!s) wrong_type();
        f.set_text(study, s->get());
        record(f, line);
        break;
      }
    }
  }

  static std::string_view describe(const toml::node& node) {
    switch (node.type()) {
      case toml::node_type::table: return "a table";
      case toml::node_type::array: return "an array";
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a floating-point number";
      case toml::node_type::boolean: return "a boolean";
      case toml::node_type::date:
      case toml::node_type::time:
      case toml::node_type::date_time: return "a date/time";
      default: return "an unsupported value";
    }
  }

  void visit(const toml::table& table, const std::string& prefix) {
    for (const auto& [key, node] : table) {
      const std::string path = prefix.empty() ? std::string(key.str())
                                              : prefix + "." + std::string(key.str());
      const int line = static_cast<int>(node.source().begin.line);
      const FieldSpec* f = find_field(path);
      if (f) {
        apply_node(*f, node, line);
      } else if (const toml::table* sub = node.as_table(); sub && is_prefix_of_a_field(path)) {
        visit(*sub, path);
      } else {
        throw InputError(where(source, line) + unknown_field_message(path));
      }
    }
  }

  void apply_override(const Override& o) {
    const FieldSpec* f = find_field(o.path);
    if (!f) throw InputError("--set " + o.path + "=" + o.value + ": " + unknown_field_message(o.path));
    const std::string src = source;
    source = "--set " + o.path + "=" + o.value;
    switch (f->type) {
      case FieldType::real:
      case FieldType::integer: {
        double v = 0.0;
        const char* b = o.value.data();
        const char* e = b + o.value.size();
        auto [ptr, ec] = std::from_chars(b, e, v);
        if (ec != std::errc() || ptr != e || o.value.empty() ||
            (f->type == FieldType::integer && v != static_cast<double>(static_cast<int64_t>(v)))) {
          throw InputError(source + ": " + std::string(f->path) + ": expected " +
                           type_name(f->type) + ", got \"" + o.value + "\"");
        }
        set_number(*f, v, 0, o.value);
        break;
      }
      case FieldType::choice: set_choice(*f, o.value, 0); break;
      case FieldType::text:
        f->set_text(study, o.value);
        record(*f, 0);
        break;
    }
    source = src;
  }

  bool was_set(const std::string& path) const { return lines.count(path) > 0; }

  // Where a field was set, for the cross-field messages of the models' validators.
  std::string where_field(const std::string& message) const {
    const size_t end = message.find_first_of(" :");
    const std::string path = message.substr(0, end);
    auto it = lines.find(path);
    if (it == lines.end()) return source + ": ";
    if (it->second == 0) return source + " (--set): ";
    return where(source, it->second);
  }

  void finish() {
    Study& s = study;
    // Storage: GD defaults to the preset's nominal value.
    if (!was_set("storage.gravimetric_density")) {
      s.aircraft.storage.gravimetric_density =
          storage_preset_info(s.aircraft.storage.preset).nominal_gravimetric_density;
    }
    // Polarization curve: the preset owns the coefficients.
    if (s.polarization_preset == PolarizationPreset::aerostak_200w) {
      for (const char* p : {"fuel_cell.polarization.open_circuit_V", "fuel_cell.polarization.tafel_V",
                            "fuel_cell.polarization.resistance_ohm_cm2",
                            "fuel_cell.polarization.mass_transport_V",
                            "fuel_cell.polarization.mass_transport_cm2_A"}) {
        if (was_set(p)) {
          throw InputError(where(source, lines.at(p)) + p +
                           ": given while fuel_cell.polarization.preset = \"aerostak_200w\"; set "
                           "the preset to \"custom\" to use your own coefficients");
        }
      }
      s.aircraft.fuel_cell.curve = aerostak_200w_curve();
    }
    try {
      validate(s.aircraft);
      validate(s.mission);
      validate(s.sizing);
      validate(s.atmosphere);
    } catch (const InputError& e) {
      throw InputError(where_field(e.what()) + e.what());
    }
  }
};

}  // namespace

Study default_study() {
  Study s;
  for (const FieldSpec& f : study_fields()) {
    switch (f.type) {
      case FieldType::real: f.set_real(s, f.default_number); break;
      case FieldType::integer: f.set_choice(s, static_cast<int>(f.default_number)); break;
      case FieldType::choice:
        for (size_t i = 0; i < f.choices.size(); ++i) {
          if (f.choices[i] == f.default_text) f.set_choice(s, static_cast<int>(i));
        }
        break;
      case FieldType::text: f.set_text(s, std::string(f.default_text)); break;
    }
  }
  return s;
}

Study parse_study(const std::string& text, const std::string& source_name,
                  const std::vector<Override>& overrides) {
  Loader loader{default_study(), source_name, {}};
  loader.study.source_path = source_name;
  toml::table root;
  try {
    root = toml::parse(text, source_name);
  } catch (const toml::parse_error& e) {
    throw InputError(where(source_name, static_cast<int>(e.source().begin.line)) +
                     "TOML syntax error: " + std::string(e.description()));
  }
  loader.visit(root, "");
  for (const Override& o : overrides) loader.apply_override(o);
  loader.finish();
  return std::move(loader.study);
}

Study load_study(const std::string& path, const std::vector<Override>& overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the study file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_study(text.str(), path, overrides);
}

Override parse_override(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set " + text + ": expected path=value, e.g. --set wing.area_m2=0.9");
  }
  Override o{text.substr(0, eq), text.substr(eq + 1)};
  // Allow quoted strings: --set storage.preset="liquid"
  if (o.value.size() >= 2 && o.value.front() == '"' && o.value.back() == '"') {
    o.value = o.value.substr(1, o.value.size() - 2);
  }
  return o;
}

Air study_air(const Study& study) { return isa_atmosphere(study.atmosphere); }

}  // namespace h2vtol
