#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/engine/study/overrides.hpp"

#include <charconv>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <toml++/toml.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "h2vtol/engine/study/fields.hpp"
#include "h2vtol/engine/uq/copula.hpp"
#include "h2vtol/models/constants.hpp"
#include "h2vtol/models/effectiveness.hpp"
#include "h2vtol/models/error.hpp"
#include "optimize_parse.hpp"

namespace h2vtol {
namespace {
std::string toml_string(std::string_view text);
constexpr size_t kMaxStudyNameLength = 128;
constexpr uintmax_t kMaxStudyFileBytes = uintmax_t{1} << 20;  // 1 MiB: a study is a few kB
}  // namespace

namespace {

std::string where(const std::string& source, int line) {
  return line > 0 ? source + ":" + std::to_string(line) + ": " : source + ": ";
}

// The eq. (52) coefficients a fuel_cell.polarization.preset owns (none for custom).
std::optional<PolarizationCurve> preset_curve(PolarizationPreset preset) {
  switch (preset) {
    case PolarizationPreset::aerostak_200w: return aerostak_200w_curve();
    case PolarizationPreset::horizon_h_series: return horizon_h_series_curve();
    case PolarizationPreset::custom: return std::nullopt;
  }
  return std::nullopt;
}

// The preset's name, as a study file gives it (the field table's choice).
std::string preset_name(PolarizationPreset preset) {
  return std::string(
      find_field("fuel_cell.polarization.preset")->choices.at(static_cast<size_t>(preset)));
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
  // The distribution table each sampled field was given (file or --set): what
  // --set path.parameter=value edits and parses again.
  std::map<std::string, toml::table> dist_tables;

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
    if (const toml::table* t = node.as_table()) {
      if (!f.can_vary()) {
        throw InputError(where(source, line) + path + ": expected " + type_name(f.type) +
                         ", got a table (this field cannot be given a distribution)");
      }
      add_sampled(parse_distribution(f, *t, line));
      dist_tables[path] = *t;
      return;
    }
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
      if (prefix.empty() && key.str() == "expect") {
        parse_expect(node, line);
        continue;
      }
      if (prefix.empty() && key.str() == "correlation") {
        parse_correlations(node, line);
        continue;
      }
      if (prefix.empty() && key.str() == "optimize") {
        parse_optimize_table(node, source, study.optimize);
        continue;
      }
      const FieldSpec* f = find_field(path);
      if (f) {
        apply_node(*f, node, line);
      } else if (const toml::table* sub = node.as_table(); sub && is_prefix_of_a_field(path)) {
        visit(*sub, path);
      } else if (is_prefix_of_a_field(path)) {
        throw InputError(where(source, line) + path + ": expected a table [" + path + "] of fields, got " +
                         std::string(describe(node)) +
                         (node.is_array_of_tables() ? " ([[" + path + "]] is an array of tables)" : ""));
      } else {
        throw InputError(where(source, line) + unknown_field_message(path));
      }
    }
  }

  // A TOML value from a --set (an inline table, a number, a quoted string); a bare word is a
  // string (--set wind.speed_m_s.dist=weibull).
  toml::table parse_set_value(const Override& o, bool bare_word_is_string) const {
    try {
      return toml::parse(std::string_view(std::string("v = ") + o.value), std::string_view("--set"));
    } catch (const toml::parse_error& e) {
      if (bare_word_is_string && !o.value.empty() && o.value.find_first_of("{}[]=\"'\n") == std::string::npos) {
        toml::table t;
        t.insert("v", o.value);
        return t;
      }
      throw InputError("--set " + o.path + "=" + o.value + ": not a TOML value (" +
                       std::string(e.description()) + "); a distribution is an inline table, e.g. "
                       "--set '" + o.path + "={dist = \"uniform\", min = 1, max = 2, nominal = 1.5}'");
    }
  }

  // --set path.parameter=value: one parameter of a sampled field's distribution (dist, min,
  // max, mean, std, shape, scale, mode, nominal, ...), the distribution parsed again with it.
  void apply_parameter_override(const FieldSpec& f, const std::string& key, const Override& o) {
    const std::string path(f.path);
    const auto it = dist_tables.find(path);
    const bool sampled = std::any_of(study.sampled.begin(), study.sampled.end(),
                                     [&](const SampledField& sf) { return sf.path == path; });
    if (!sampled || it == dist_tables.end()) {
      throw InputError(path, "--set " + o.path + "=" + o.value + ": " + path +
                                   " has no distribution whose " + key + " could be set; give it one: --set '" +
                                   path + "={dist = \"uniform\", min = ..., max = ..., nominal = ...}'");
    }
    toml::table t = it->second;
    const toml::table v = parse_set_value(o, true);
    t.insert_or_assign(key, *v.get("v"));
    const std::string src = source;
    source = "--set " + o.path + "=" + o.value;
    apply_node(f, t, 0);
    source = src;
  }

  void apply_override(const Override& o) {
    const FieldSpec* f = find_field(o.path);
    if (!f) {
      const size_t dot = o.path.rfind('.');
      if (dot != std::string::npos) {
        if (const FieldSpec* base = find_field(o.path.substr(0, dot)); base && base->can_vary()) {
          apply_parameter_override(*base, o.path.substr(dot + 1), o);
          return;
        }
      }
      throw InputError("--set " + o.path + "=" + o.value + ": " + unknown_field_message(o.path));
    }
    if (!o.value.empty() && o.value.front() == '{') {  // a whole distribution
      const toml::table v = parse_set_value(o, false);
      const toml::node* node = v.get("v");
      if (!node->as_table()) {
        throw InputError("--set " + o.path + "=" + o.value + ": expected an inline table {dist = ...}");
      }
      std::erase_if(study.sampled, [&](const SampledField& sf) { return sf.path == o.path; });
      const std::string src = source;
      source = "--set " + o.path + "=" + o.value;
      apply_node(*f, *node, 0);
      source = src;
      return;
    }
    // --set path=value fixes the field (see override_notes): a distribution it had is dropped,
    // so every sample flies the value and the nominal design is sized at it.
    std::erase_if(study.sampled, [&](const SampledField& sf) { return sf.path == o.path; });
    dist_tables.erase(o.path);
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


  // ---- distributions -------------------------------------------------------------------
  static double number_of(const toml::node& n, bool* ok) {
    if (auto i = n.as_integer()) {
      *ok = true;
      return static_cast<double>(i->get());
    }
    if (auto d = n.as_floating_point()) {
      *ok = true;
      return d->get();
    }
    *ok = false;
    return 0.0;
  }

  SampledField parse_distribution(const FieldSpec& f, const toml::table& t, int line) {
    const std::string path(f.path);
    const std::string at = where(source, line) + path;
    SampledField sf;
    sf.path = path;
    sf.field = &f;
    sf.line = line;
    const toml::node* dist_node = t.get("dist");
    if (!dist_node || !dist_node->as_string()) {
      throw InputError(at + ": a distribution table needs dist = \"uniform\" | \"normal\" | "
                            "\"truncated_normal\" | \"lognormal\" | \"triangular\" | \"beta\" | "
                            "\"weibull\" | \"choice\" | \"fixed\"");
    }
    const std::string dist_name = dist_node->as_string()->get();
    Distribution& d = sf.distribution;
    if (!distribution_kind_from_name(dist_name, &d.kind)) {
      throw InputError(at + ": unknown distribution \"" + dist_name +
                       "\" (allowed: fixed, uniform, normal, truncated_normal, lognormal, "
                       "triangular, beta, weibull, choice)");
    }
    if (f.type == FieldType::choice && d.kind != DistributionKind::choice &&
        d.kind != DistributionKind::fixed) {
      throw InputError(at + ": a choice field takes dist = \"choice\" (values = [names])");
    }
    if (f.type == FieldType::integer && d.kind != DistributionKind::choice &&
        d.kind != DistributionKind::fixed) {
      throw InputError(at + ": an integer field takes dist = \"choice\" (values = [integers])");
    }
    struct Param {
      const char* key;
      double* target;
      bool required;
    };
    std::vector<Param> params;
    switch (d.kind) {
      case DistributionKind::fixed: params = {{"value", &d.value, true}}; break;
      case DistributionKind::uniform: params = {{"min", &d.min, true}, {"max", &d.max, true}}; break;
      case DistributionKind::normal: params = {{"mean", &d.mean, true}, {"std", &d.std, true}}; break;
      case DistributionKind::truncated_normal:
        params = {{"mean", &d.mean, true}, {"std", &d.std, true}, {"min", &d.min, true},
                  {"max", &d.max, true}};
        break;
      case DistributionKind::lognormal:
        params = {{"mu", &d.mu, true}, {"sigma", &d.sigma, true}};
        break;
      case DistributionKind::triangular:
        params = {{"min", &d.min, true}, {"mode", &d.mode, true}, {"max", &d.max, true}};
        break;
      case DistributionKind::beta:
        d.min = 0.0;
        d.max = 1.0;
        params = {{"alpha", &d.alpha, true}, {"beta", &d.beta, true}, {"min", &d.min, false},
                  {"max", &d.max, false}};
        break;
      case DistributionKind::weibull:
        d.min = 0.0;
        params = {{"shape", &d.shape, true}, {"scale", &d.scale, true}, {"min", &d.min, false}};
        break;
      case DistributionKind::choice: break;
    }
    bool has_nominal = false;
    for (const auto& [k, v] : t) {
      const std::string key(k.str());
      const int kline = static_cast<int>(v.source().begin.line);
      const std::string kat = where(source, kline) + path + ": " + dist_name + " " + key;
      if (key == "dist") continue;
      if (key == "stage") {
        const auto* st = v.as_string();
        if (!st || (st->get() != "design" && st->get() != "flight")) {
          throw InputError(kat + ": must be \"design\" or \"flight\"");
        }
        sf.stage = st->get() == "design" ? Stage::design : Stage::flight;
        sf.stage_given = true;
        continue;
      }
      if (key == "nominal") {
        has_nominal = true;
        if (f.type == FieldType::choice) {
          const auto* st = v.as_string();
          const int index = st ? choice_index(f, st->get()) : -1;
          if (index < 0) throw InputError(kat + ": must be " + f.range_text());
          sf.nominal = index;
        } else {
          bool ok = false;
          sf.nominal = number_of(v, &ok);
          if (!ok) throw InputError(kat + ": expected a number");
        }
        continue;
      }
      if (d.kind == DistributionKind::choice && (key == "values" || key == "weights")) {
        const toml::array* arr = v.as_array();
        if (!arr) throw InputError(kat + ": expected an array");
        std::vector<double>& out = key == "values" ? d.values : d.weights;
        for (const toml::node& e : *arr) {
          if (key == "values" && f.type == FieldType::choice) {
            const auto* st = e.as_string();
            const int index = st ? choice_index(f, st->get()) : -1;
            if (index < 0) throw InputError(kat + ": each value must be " + f.range_text());
            out.push_back(index);
          } else {
            bool ok = false;
            out.push_back(number_of(e, &ok));
            if (!ok) throw InputError(kat + ": expected numbers");
          }
        }
        continue;
      }
      auto it = std::find_if(params.begin(), params.end(),
                             [&](const Param& p) { return key == p.key; });
      if (it == params.end()) {
        std::string allowed = "dist, nominal, stage";
        for (const Param& p : params) allowed += std::string(", ") + p.key;
        if (d.kind == DistributionKind::choice) allowed += ", values, weights";
        throw InputError(kat + ": unknown key for a " + dist_name + " distribution (allowed: " +
                         allowed + ")");
      }
      bool ok = false;
      *it->target = number_of(v, &ok);
      if (!ok) throw InputError(kat + ": expected a number");
      it->required = false;
    }
    for (const Param& p : params) {
      if (p.required) {
        throw InputError(at + ": a " + dist_name + " distribution needs '" + p.key + "'");
      }
    }
    try {
      prepare(d, path);
    } catch (const InputError& e) {
      throw InputError(where(source, line) + e.what());
    }
    if (!has_nominal) sf.nominal = default_nominal(f, d);
    check_support(f, sf, line);
    return sf;
  }

  static int choice_index(const FieldSpec& f, const std::string& name) {
    for (size_t i = 0; i < f.choices.size(); ++i) {
      if (f.choices[i] == name) return static_cast<int>(i);
    }
    return -1;
  }

  // Nominal value of a sampled field: its mean; for a choice, the most likely value.
  static double default_nominal(const FieldSpec& f, const Distribution& d) {
    if (d.kind == DistributionKind::choice) {
      if (f.type != FieldType::real || d.values.size() < 2) {
        size_t best = 0;
        for (size_t i = 0; i < d.weights.size(); ++i) {
          if (d.weights[i] > d.weights[best]) best = i;
        }
        return d.values[best];
      }
    }
    return mean(d);
  }

  // The share of samples outside the field's allowed range must be negligible (1e-6), so that a
  // sampled value is a value the models accept; the few that still fall outside are recorded
  // as samples with status input_out_of_range.
  void check_support(const FieldSpec& f, const SampledField& sf, int line) {
    const std::string at = where(source, line) + sf.path + ": ";
    const Distribution& d = sf.distribution;
    if (f.type == FieldType::choice) return;  // indices come from the field's own names
    // The nominal value (the design is sized with it) must be a value the distribution draws.
    const FieldRange values = support(d);
    if (!contains(values, sf.nominal)) {
      throw InputError(sf.path, at + "nominal " + detail_number(sf.nominal) +
                                    " lies outside the support " + range_text(values) + " of its " +
                                    distribution_kind_name(d.kind) + " distribution" +
                                    (d.kind == DistributionKind::choice ? " (its values' range)" : ""));
    }
    if (!f.in_range(sf.nominal)) {
      throw InputError(at + "nominal " + detail_number(sf.nominal) + " outside the field's range " +
                       f.range_text());
    }
    if (f.type == FieldType::integer && sf.nominal != std::floor(sf.nominal)) {
      throw InputError(at + "nominal " + detail_number(sf.nominal) + " is not an integer");
    }
    if (d.kind == DistributionKind::choice) {
      for (double v : d.values) {
        if (f.type == FieldType::integer && v != std::floor(v)) {
          throw InputError(at + "choice value " + detail_number(v) + " is not an integer");
        }
        if (!f.in_range(v)) {
          throw InputError(at + "choice value " + detail_number(v) + " outside the field's range " +
                           f.range_text());
        }
      }
      return;
    }
    const double below = std::isfinite(f.range.min) ? cdf(d, f.range.min) : 0.0;
    const double above = std::isfinite(f.range.max) ? 1.0 - cdf(d, f.range.max) : 0.0;
    if (below + above > 1e-6) {
      throw InputError(at + distribution_kind_name(d.kind) + " puts " +
                       detail_number(100.0 * (below + above)) + " % of samples outside the field's "
                       "range " + f.range_text() +
                       "; narrow it or use truncated_normal / uniform / beta with bounds inside");
    }
  }

  static std::string detail_number(double v) {
    std::ostringstream out;
    out.precision(6);
    out << v;
    return out.str();
  }

  void add_sampled(SampledField sf) {
    std::erase_if(study.sampled, [&](const SampledField& o) { return o.path == sf.path; });
    const FieldSpec& f = *sf.field;
    if (f.type == FieldType::real) {
      f.set_real(study, sf.nominal);
    } else {
      f.set_choice(study, static_cast<int>(std::lround(sf.nominal)));
    }
    record(f, sf.line);
    study.sampled.push_back(std::move(sf));
  }

  // ---- [expect] and [[correlation]] ----------------------------------------------------------
  void parse_expect(const toml::node& node, int line) {
    const toml::table* t = node.as_table();
    if (!t) throw InputError(where(source, line) + "expect: expected a table [expect]");
    for (const auto& [k, v] : *t) {
      const std::string key(k.str());
      const int kline = static_cast<int>(v.source().begin.line);
      bool ok = false;
      const double x = number_of(v, &ok);
      const std::string at = where(source, kline) + "expect." + key;
      if (key == "output") {
        parse_expect_outputs(v, kline);
        continue;
      }
      if (key != "p_success_min" && key != "p_success_max") {
        throw InputError(at + ": unknown key (allowed: p_success_min, p_success_max, "
                         "[[expect.output]])");
      }
      if (!ok) throw InputError(at + ": expected a number");
      if (!(x >= 0.0 && x <= 1.0)) {
        throw InputError(at + " = " + detail_number(x) + ": must be in [0, 1]");
      }
      if (key == "p_success_min") {
        study.expect.has_p_success_min = true;
        study.expect.p_success_min = x;
      } else {
        study.expect.has_p_success_max = true;
        study.expect.p_success_max = x;
      }
    }
    const Expectations& e = study.expect;
    if (e.has_p_success_min && e.has_p_success_max && e.p_success_min > e.p_success_max) {
      throw InputError(where(source, line) + "expect: p_success_min = " +
                       detail_number(e.p_success_min) + " > p_success_max = " +
                       detail_number(e.p_success_max) + ": no run can meet both");
    }
  }

  // [[expect.output]]: output = "name", statistic = "mean" | "quantile", probability, min, max.
  void parse_expect_outputs(const toml::node& node, int line) {
    const toml::array* arr = node.as_array();
    if (!arr) {
      throw InputError(where(source, line) + "expect.output: expected [[expect.output]] tables "
                       "with output, statistic, probability, min / max");
    }
    for (const toml::node& e : *arr) {
      const toml::table* t = e.as_table();
      const int eline = static_cast<int>(e.source().begin.line);
      const std::string at = where(source, eline) + "expect.output";
      if (!t) throw InputError(at + ": expected a table with output, statistic, min / max");
      OutputExpectation x;
      x.line = eline;
      bool has_probability = false;
      for (const auto& [k, v] : *t) {
        const std::string key(k.str());
        if (key == "output") {
          if (!v.as_string()) throw InputError(at + ".output: expected an output name (a string)");
          x.output = v.as_string()->get();
        } else if (key == "statistic") {
          const auto* st = v.as_string();
          if (!st || (st->get() != "mean" && st->get() != "quantile")) {
            throw InputError(at + ".statistic: must be \"mean\" or \"quantile\"");
          }
          x.statistic = st->get() == "mean" ? StopStatistic::mean : StopStatistic::quantile;
        } else if (key == "probability" || key == "min" || key == "max") {
          bool ok = false;
          const double value = number_of(v, &ok);
          if (!ok || !std::isfinite(value)) throw InputError(at + "." + key + ": expected a finite number");
          if (key == "probability") {
            if (!(value > 0.0 && value < 1.0)) {
              throw InputError(at + ".probability = " + detail_number(value) + ": must be in (0, 1)");
            }
            x.probability = value;
            has_probability = true;
          } else if (key == "min") {
            x.has_min = true;
            x.min = value;
          } else {
            x.has_max = true;
            x.max = value;
          }
        } else {
          throw InputError(at + "." + key +
                           ": unknown key (allowed: output, statistic, probability, min, max)");
        }
      }
      if (x.output.empty()) throw InputError(at + ": needs output = \"<output name>\"");
      if (!x.has_min && !x.has_max) throw InputError(at + " (" + x.output + "): needs min or max");
      if (x.has_min && x.has_max && x.min > x.max) {
        throw InputError(at + " (" + x.output + "): min = " + detail_number(x.min) + " > max = " +
                         detail_number(x.max) + ": no run can meet both");
      }
      if (x.statistic == StopStatistic::quantile && !has_probability) {
        throw InputError(at + " (" + x.output + "): statistic = \"quantile\" needs probability in (0, 1)");
      }
      if (x.statistic == StopStatistic::mean && has_probability) {
        throw InputError(at + " (" + x.output + "): probability is for statistic = \"quantile\"");
      }
      study.expect.outputs.push_back(std::move(x));
    }
  }

  void parse_correlations(const toml::node& node, int line) {
    const toml::array* arr = node.as_array();
    if (!arr) {
      throw InputError(where(source, line) +
                       "correlation: expected [[correlation]] tables with fields = [a, b], rank");
    }
    for (const toml::node& e : *arr) {
      const toml::table* t = e.as_table();
      const int eline = static_cast<int>(e.source().begin.line);
      const std::string at = where(source, eline) + "correlation";
      if (!t) throw InputError(at + ": expected a table with fields = [a, b] and rank");
      RankCorrelation c;
      c.line = eline;
      bool has_rank = false;
      for (const auto& [k, v] : *t) {
        const std::string key(k.str());
        if (key == "fields") {
          const toml::array* names = v.as_array();
          if (!names || names->size() != 2 || !(*names)[0].as_string() || !(*names)[1].as_string()) {
            throw InputError(at + ".fields: expected two field paths, [\"a\", \"b\"]");
          }
          c.a = (*names)[0].as_string()->get();
          c.b = (*names)[1].as_string()->get();
        } else if (key == "rank") {
          bool ok = false;
          c.rank = number_of(v, &ok);
          if (!ok || !(c.rank > -1.0 && c.rank < 1.0)) {
            throw InputError(at + ".rank: must be a number in (-1, 1)");
          }
          has_rank = true;
        } else {
          throw InputError(at + "." + key + ": unknown key (allowed: fields, rank)");
        }
      }
      if (c.a.empty() || !has_rank) throw InputError(at + ": needs fields = [a, b] and rank");
      if (c.a == c.b) throw InputError(at + ": a field cannot be correlated with itself (" + c.a + ")");
      for (const RankCorrelation& o : study.correlations) {
        if ((o.a == c.a && o.b == c.b) || (o.a == c.b && o.b == c.a)) {
          throw InputError(at + ": the pair (" + c.a + ", " + c.b + ") is already correlated at " +
                           where(source, o.line) + "give each pair once");
        }
      }
      study.correlations.push_back(c);
    }
  }

  void check_correlations() {
    if (study.correlations.empty()) return;
    std::vector<std::string> names;
    auto index_of = [&](const RankCorrelation& c, const std::string& name) {
      auto sampled = std::find_if(study.sampled.begin(), study.sampled.end(),
                                  [&](const SampledField& sf) { return sf.path == name; });
      if (sampled == study.sampled.end()) {
        throw InputError(where(source, c.line) + "correlation: " + name +
                         (find_field(name) ? " is not sampled (give it a distribution)"
                                           : ": " + unknown_field_message(name)));
      }
      auto it = std::find(names.begin(), names.end(), name);
      if (it != names.end()) return static_cast<int>(it - names.begin());
      names.push_back(name);
      return static_cast<int>(names.size() - 1);
    };
    std::vector<std::array<int, 2>> pairs;
    for (const RankCorrelation& c : study.correlations) pairs.push_back({index_of(c, c.a), index_of(c, c.b)});
    // A nested study draws the design stage and the flight stage from separate samplers: a
    // correlation across them cannot be honoured.
    if (study.run.kind == StudyKind::nested) {
      auto stage_of = [&](const std::string& name) {
        return std::find_if(study.sampled.begin(), study.sampled.end(),
                            [&](const SampledField& sf) { return sf.path == name; })->stage;
      };
      auto stage_text = [](Stage st) { return st == Stage::design ? "design" : "flight"; };
      for (const RankCorrelation& c : study.correlations) {
        if (stage_of(c.a) != stage_of(c.b)) {
          throw InputError(where(source, c.line) + "correlation: " + c.a + " (stage \"" +
                           stage_text(stage_of(c.a)) + "\") and " + c.b + " (stage \"" +
                           stage_text(stage_of(c.b)) + "\") are drawn by different stages of a "
                           "nested study (the designs, then each design's flights): a correlation "
                           "across them cannot be drawn; give both the same stage");
        }
      }
    }
    const int n = static_cast<int>(names.size());
    Eigen::MatrixXd r = Eigen::MatrixXd::Identity(n, n);
    for (size_t k = 0; k < pairs.size(); ++k) {
      // Spearman rank correlation -> Pearson correlation of the Gaussian copula.
      const double pearson = spearman_to_pearson(study.correlations[k].rank);
      r(pairs[k][0], pairs[k][1]) = pearson;
      r(pairs[k][1], pairs[k][0]) = pearson;
    }
    Eigen::LLT<Eigen::MatrixXd> llt(r);
    if (llt.info() != Eigen::Success) {
      std::string list;
      for (const std::string& nm : names) list += (list.empty() ? "" : ", ") + nm;
      throw InputError(source + ": the rank correlation matrix of [" + list +
                       "] is not positive definite: lower some of the correlations");
    }
  }

  bool was_set(const std::string& path) const { return lines.count(path) > 0; }

  // Where the field of a models' validator error was set (the cross-field messages): the field
  // the error names (InputError::field(), the model field's study path) looked up in the table.
  std::string where_field(const InputError& error) const {
    const FieldSpec* f = find_field(error.field());
    auto it = f ? lines.find(std::string(f->path)) : lines.end();
    if (it == lines.end()) return source + ": ";
    if (it->second == 0) return source + " (--set): ";
    return where(source, it->second);
  }

  // study.name names the default results file, results/<name>.h5: it must stay a plain file
  // name inside results/ (no path separator, no control character, no leading dot).
  void check_study_name(const std::string& name, int line) const {
    const bool plain =
        !name.empty() && name.size() <= kMaxStudyNameLength && name.front() != '.' &&
        std::all_of(name.begin(), name.end(), [](char c) {
          return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
        });
    if (!plain) {
      throw InputError("study.name", where(source, line) + "study.name = " + toml_string(name) +
                                         ": must be 1 to " + std::to_string(kMaxStudyNameLength) +
                                         " letters, digits, '_', '-' or '.', not starting with "
                                         "'.' (it names results/<study.name>.h5)");
    }
  }

  int line_of(const std::string& path) const { return lines.count(path) ? lines.at(path) : 0; }

  // study.kind = "sensitivity" and study.estimator: what they need of the rest of the study.
  void check_estimator_and_sensitivity() {
    Study& s = study;
    if (s.run.kind == StudyKind::sensitivity) {
      if (s.sampled.empty()) {
        throw InputError("study.kind", where(source, line_of("study.kind")) +
                         "study.kind = \"sensitivity\" needs sampled fields (give some fields a "
                         "distribution): the indices say how each one drives the outputs");
      }
      if (!s.correlations.empty()) {
        throw InputError("study.kind", where(source, s.correlations.front().line) +
                         "study.kind = \"sensitivity\" computes Sobol indices, which assume "
                         "independent inputs; with correlated inputs (" + s.correlations.front().a +
                         ", " + s.correlations.front().b + ") they mix each input's own effect "
                         "with its partners': remove the correlation, or run the base kind and "
                         "use `h2vtol analyze-run` (rank correlations, given-data indices)");
      }
      // Owen-scrambled Sobol unless the file names a sampler.
      if (!was_set("study.sampler")) s.run.sampler = SamplerKind::sobol;
      if (s.run.estimator != Estimator::monte_carlo) {
        throw InputError("study.estimator", where(source, line_of("study.estimator")) +
                         "study.estimator = \"" + estimator_name(s.run.estimator) +
                         "\" estimates a failure probability; with study.kind = \"sensitivity\" "
                         "use \"monte_carlo\"");
      }
    }
    if (s.run.estimator == Estimator::monte_carlo) return;
    const StudyKind k = s.run.kind;
    if (k != StudyKind::reliability && k != StudyKind::design_space && k != StudyKind::transition) {
      throw InputError("study.estimator", where(source, line_of("study.estimator")) +
                       "study.estimator = \"" + estimator_name(s.run.estimator) +
                       "\" works on study.kind = \"reliability\", \"design_space\" or "
                       "\"transition\", not \"" + study_kind_name(k) + "\"");
    }
    if (s.sampled.empty()) {
      throw InputError("study.estimator", where(source, line_of("study.estimator")) +
                       "study.estimator = \"" + estimator_name(s.run.estimator) +
                       "\" needs sampled fields: it searches their standard normal space");
    }
    if (s.run.stop_p_success_half_width > 0.0 || s.run.stop_relative_half_width > 0.0) {
      throw InputError("study.estimator", where(source, line_of("study.estimator")) +
                       "[study.stop] is for study.estimator = \"monte_carlo\"; the rare-event "
                       "estimators have their own stopping ([rare_event])");
    }
    if (s.run.estimator == Estimator::form) {
      for (const SampledField& sf : s.sampled) {
        if (sf.field != nullptr && sf.field->type != FieldType::real) {
          throw InputError("study.estimator", where(source, sf.line) +
                           "study.estimator = \"form\" differentiates the limit state, but " +
                           sf.path + " is not a real number (its values are steps); use "
                           "\"importance_sampling\" or \"subset\", which need no gradient");
        }
      }
    }
  }

  void finish() {
    Study& s = study;
    // A sampled field's stage defaults by the study's kind, known only now that every table
    // (and --set study.kind) has been read: tables are visited in key order, so [airframe]
    // comes before [study].
    for (SampledField& sf : s.sampled) {
      if (!sf.stage_given) {
        sf.stage = model_kind(s.run) == StudyKind::design_space ? Stage::design : Stage::flight;
      }
    }
    // Storage: GD defaults to the preset's nominal value.
    if (!was_set("storage.gravimetric_density")) {
      s.aircraft.storage.gravimetric_density =
          storage_preset_info(s.aircraft.storage.preset).nominal_gravimetric_density;
    }
    // Polarization curve: a preset owns the coefficients.
    if (const std::optional<PolarizationCurve> curve = preset_curve(s.polarization_preset)) {
      for (const char* p : {"fuel_cell.polarization.open_circuit_V", "fuel_cell.polarization.tafel_V",
                            "fuel_cell.polarization.resistance_ohm_cm2",
                            "fuel_cell.polarization.mass_transport_V",
                            "fuel_cell.polarization.mass_transport_cm2_A"}) {
        if (was_set(p)) {
          throw InputError(where(source, lines.at(p)) + p +
                           ": given while fuel_cell.polarization.preset = \"" +
                           preset_name(s.polarization_preset) +
                           "\"; set the preset to \"custom\" to use your own coefficients");
        }
      }
      s.aircraft.fuel_cell.curve = *curve;
    }
    check_correlations();
    // A sampled gravimetric density must stay inside the preset's range (seed 8.3).
    for (const SampledField& sf : s.sampled) {
      const bool preset_sampled = std::any_of(s.sampled.begin(), s.sampled.end(), [](const auto& o) {
        return o.path == "storage.preset";
      });
      if (sf.path == "storage.gravimetric_density" && !preset_sampled &&
          s.aircraft.storage.preset != StoragePreset::custom) {
        const StoragePresetInfo& info = storage_preset_info(s.aircraft.storage.preset);
        const double out = cdf(sf.distribution, info.min_gravimetric_density) +
                           1.0 - cdf(sf.distribution, info.max_gravimetric_density);
        if (out > 1e-6) {
          throw InputError(where(source, sf.line) + "storage.gravimetric_density: the distribution "
                           "leaves the range [" + detail_number(info.min_gravimetric_density) +
                           ", " + detail_number(info.max_gravimetric_density) + "] of storage.preset = " +
                           std::string(info.name) + "; use storage.preset = \"custom\"");
        }
      }
    }
    s.gravimetric_density_from_preset = !was_set("storage.gravimetric_density");
    finish_optimize_spec(s, source);
    check_estimator_and_sensitivity();
    if (s.run.nominal_design == NominalDesignChoice::as_built &&
        (s.run.kind == StudyKind::design_space || s.run.kind == StudyKind::nested)) {
      throw InputError("study.nominal_design",
                       where(source, lines.count("study.nominal_design") ? lines.at("study.nominal_design") : 0) +
                           "study.nominal_design = \"as_built\": a " +
                           study_kind_name(s.run.kind) +
                           " study sizes every design; use it with study.kind = \"reliability\" "
                           "or \"transition\"");
    }
    check_study_name(s.name, lines.count("study.name") ? lines.at("study.name") : 0);
    if ((s.published.quantity == PublishedQuantity::none) != (s.published.value == 0.0)) {
      throw InputError("published.value",
                       source + ": published.quantity and published.value go together (a "
                       "quantity other than \"none\" with a value > 0)");
    }
    try {
      validate(s.as_built);
      validate(s.aircraft);
      validate(s.mission);
      validate(s.sizing);
      validate(s.atmosphere);
      // A transition study (or a sensitivity or rare-event study of one) flies every sample
      // through the 6-DOF model: its rotor count is checked here, once, not per sample.
      if (model_kind(s.run) == StudyKind::transition) {
        validate_six_dof_rotor_count(s.aircraft.rotor.count);
        // [failure] (issue 16, models/motor_failure.hpp): its fields and the phase's time.
        validate(s.flight.failure, failure_phases(s.flight));
        for (const SampledField& sf : s.sampled) {
          if (sf.path != "rotor.count") continue;
          for (const double v : sf.distribution.values) {
            validate_six_dof_rotor_count(static_cast<int>(v));
          }
        }
      }
    } catch (const InputError& e) {
      throw InputError(e.field(), where_field(e) + e.what());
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
  Loader loader{default_study(), source_name, {}, {}};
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
  // A study file is a regular file of at most kMaxStudyFileBytes: never a folder (read as an
  // empty study), a device (/dev/zero reads forever) or a pipe.
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(st)) throw InputError(path + ": cannot open the study file");
  if (!std::filesystem::is_regular_file(st)) {
    throw InputError(path + ": is not a regular file (a folder, a device or a pipe); a study file "
                            "is a TOML text file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open the study file");
  // Read up to one byte past the limit, whatever size the file reports (a /proc file says 0).
  std::string text(static_cast<size_t>(kMaxStudyFileBytes) + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(in.gcount()));
  if (text.size() > kMaxStudyFileBytes) {
    throw InputError(path + ": more than " + std::to_string(kMaxStudyFileBytes) +
                     " bytes: a study file must be at most that (a study is a few kB)");
  }
  return parse_study(text, path, overrides);
}

std::vector<std::string> study_warnings(const Study& study) {
  std::vector<std::string> out;
  const StudyKind k = study.run.kind;
  const bool monte_carlo = k == StudyKind::reliability || k == StudyKind::transition ||
                           k == StudyKind::design_space || k == StudyKind::nested;
  // A transition study's Dryden turbulence is drawn per sample: its samples differ without any.
  const bool turbulent = k == StudyKind::transition && study.flight.turbulence_wind_at_20ft_m_s > 0.0;
  if (monte_carlo && study.sampled.empty() && !turbulent) {
    const char* what = k == StudyKind::design_space || k == StudyKind::nested
                           ? "the same design flying the same flight"
                           : "the same flight";
    out.push_back(study.source_path + ": study.kind = \"" + study_kind_name(k) +
                  "\" samples nothing (no field has a distribution): every sample is " + what +
                  ", so P(success) is 0 or 1; give the uncertain fields a distribution, e.g. "
                  "speed_m_s = { dist = \"weibull\", shape = 2, scale = 4, nominal = 0 } in [wind]");
  }
  return out;
}

std::vector<std::string> override_notes(const Study& file_study, const std::vector<Override>& overrides) {
  std::vector<std::string> notes;
  for (const Override& o : overrides) {
    if (!o.value.empty() && o.value.front() == '{') continue;  // a distribution replaced: said by itself
    const auto it = std::find_if(file_study.sampled.begin(), file_study.sampled.end(),
                                 [&](const SampledField& sf) { return sf.path == o.path; });
    if (it == file_study.sampled.end()) continue;
    notes.push_back("--set " + o.path + "=" + o.value + ": " + o.path + " had a " +
                    distribution_kind_name(it->distribution.kind) +
                    " distribution; it is now fixed at " + o.value +
                    " in every sample AND the nominal design is sized at it. To change only the "
                    "design value, --set " + o.path + ".nominal=" + o.value +
                    "; to change the distribution, --set '" + o.path + "={dist = ...}' or --set " +
                    o.path + ".<parameter>=...");
  }
  return notes;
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

Air study_air(const ModelParams& params) { return isa_atmosphere(params.atmosphere); }

const char* study_kind_name(StudyKind kind) {
  switch (kind) {
    case StudyKind::sizing: return "sizing";
    case StudyKind::design_space: return "design_space";
    case StudyKind::reliability: return "reliability";
    case StudyKind::nested: return "nested";
    case StudyKind::transition: return "transition";
    case StudyKind::sensitivity: return "sensitivity";
  }
  return "unknown";
}

const char* estimator_name(Estimator e) {
  switch (e) {
    case Estimator::monte_carlo: return "monte_carlo";
    case Estimator::form: return "form";
    case Estimator::importance_sampling: return "importance_sampling";
    case Estimator::subset: return "subset";
  }
  return "?";
}

StudyKind model_kind(const RunParams& run) {
  if (run.kind != StudyKind::sensitivity) return run.kind;
  switch (run.sensitivity.base) {
    case SensitivityBase::reliability: return StudyKind::reliability;
    case SensitivityBase::design_space: return StudyKind::design_space;
    case SensitivityBase::transition: return StudyKind::transition;
  }
  return StudyKind::reliability;
}

const char* sampler_kind_name(SamplerKind kind) {
  switch (kind) {
    case SamplerKind::monte_carlo: return "monte_carlo";
    case SamplerKind::latin_hypercube: return "latin_hypercube";
    case SamplerKind::sobol: return "sobol";
  }
  return "unknown";
}

namespace {

std::string toml_number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  std::string text = out.str();
  if (text.find_first_of(".eE") == std::string::npos) text += ".0";
  return text;
}

// A TOML basic string: quotes and backslashes escaped, every control character as \uXXXX (TOML
// allows none raw but the tab), so study_toml is always valid TOML.
std::string toml_string(std::string_view text) {
  std::string out = "\"";
  for (char c : text) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", u);
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string distribution_toml(const SampledField& sf) {
  const Distribution& d = sf.distribution;
  const FieldSpec& f = *sf.field;
  auto name_of = [&](double index) { return toml_string(f.choices[static_cast<size_t>(index)]); };
  std::string out = "{ dist = \"" + std::string(distribution_kind_name(d.kind)) + "\"";
  auto num = [&](const char* key, double v) { out += std::string(", ") + key + " = " + toml_number(v); };
  switch (d.kind) {
    case DistributionKind::fixed: num("value", d.value); break;
    case DistributionKind::uniform: num("min", d.min); num("max", d.max); break;
    case DistributionKind::normal: num("mean", d.mean); num("std", d.std); break;
    case DistributionKind::truncated_normal:
      num("mean", d.mean); num("std", d.std); num("min", d.min); num("max", d.max);
      break;
    case DistributionKind::lognormal: num("mu", d.mu); num("sigma", d.sigma); break;
    case DistributionKind::triangular: num("min", d.min); num("mode", d.mode); num("max", d.max); break;
    case DistributionKind::beta:
      num("alpha", d.alpha); num("beta", d.beta); num("min", d.min); num("max", d.max);
      break;
    case DistributionKind::weibull: num("shape", d.shape); num("scale", d.scale); num("min", d.min); break;
    case DistributionKind::choice: {
      out += ", values = [";
      for (size_t i = 0; i < d.values.size(); ++i) {
        out += (i ? ", " : "") + (f.type == FieldType::choice ? name_of(d.values[i]) : toml_number(d.values[i]));
      }
      out += "], weights = [";
      for (size_t i = 0; i < d.weights.size(); ++i) out += (i ? ", " : "") + toml_number(d.weights[i]);
      out += "]";
      break;
    }
  }
  out += ", nominal = " + (f.type == FieldType::choice ? name_of(sf.nominal) : toml_number(sf.nominal));
  out += std::string(", stage = \"") + (sf.stage == Stage::design ? "design" : "flight") + "\" }";
  return out;
}

}  // namespace

std::string study_to_toml(const Study& study) {
  std::string out = "# effective study (h2vtol " H2VTOL_VERSION "), after defaults and overrides\n";
  std::string table;
  for (const FieldSpec& f : study_fields()) {
    const std::string path(f.path);
    // Fields the loader derives: the preset's coefficients and the preset's GD.
    if (path.starts_with("fuel_cell.polarization.") && path != "fuel_cell.polarization.preset" &&
        study.polarization_preset != PolarizationPreset::custom) {
      continue;
    }
    if (path == "storage.gravimetric_density" && study.gravimetric_density_from_preset) continue;
    const size_t dot = path.rfind('.');
    const std::string t = path.substr(0, dot);
    if (t != table) {
      out += "\n[" + t + "]\n";
      table = t;
    }
    out += path.substr(dot + 1) + " = ";
    auto sampled = std::find_if(study.sampled.begin(), study.sampled.end(),
                                [&](const SampledField& sf) { return sf.path == path; });
    if (sampled != study.sampled.end()) {
      out += distribution_toml(*sampled);
    } else if (f.type == FieldType::text) {
      out += toml_string(f.get_text(study));
    } else if (f.type == FieldType::real) {
      out += toml_number(f.get_real(study));
    } else if (f.type == FieldType::integer) {
      out += std::to_string(f.get_choice(study));
    } else {
      out += toml_string(f.choices[static_cast<size_t>(f.get_choice(study))]);
    }
    out += "\n";
  }
  if (study.expect.has_p_success_min || study.expect.has_p_success_max) {
    out += "\n[expect]\n";
    if (study.expect.has_p_success_min) out += "p_success_min = " + toml_number(study.expect.p_success_min) + "\n";
    if (study.expect.has_p_success_max) out += "p_success_max = " + toml_number(study.expect.p_success_max) + "\n";
  }
  for (const OutputExpectation& x : study.expect.outputs) {
    out += "\n[[expect.output]]\noutput = " + toml_string(x.output) + "\nstatistic = " +
           (x.statistic == StopStatistic::mean ? "\"mean\"" : "\"quantile\"") + "\n";
    if (x.statistic == StopStatistic::quantile) out += "probability = " + toml_number(x.probability) + "\n";
    if (x.has_min) out += "min = " + toml_number(x.min) + "\n";
    if (x.has_max) out += "max = " + toml_number(x.max) + "\n";
  }
  for (const RankCorrelation& c : study.correlations) {
    out += "\n[[correlation]]\nfields = [" + toml_string(c.a) + ", " + toml_string(c.b) +
           "]\nrank = " + toml_number(c.rank) + "\n";
  }
  out += optimize_spec_toml(study.optimize);
  return out;
}

FlightPhases failure_phases(const FlightStudyParams& f) {
  return flight_phases(f.phase, f.hover_hold_s, f.duration_s, f.cruise_hold_s, f.hold_s, f.altitude_m,
                       f.landing);
}

}  // namespace h2vtol
