// [optimize]: parser, checks against the study, and TOML output.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "h2vtol/engine/study/fields.hpp"
#include "h2vtol/engine/study/optimize_spec.hpp"
#include "h2vtol/engine/study/outputs.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/error.hpp"
#include "optimize_parse.hpp"

namespace h2vtol {
namespace {

constexpr std::string_view kAlgorithmNames[kOptimizeAlgorithmCount] = {
    "cobyla", "bobyqa", "sbplx", "direct_l", "isres", "esch", "crs2", "none"};

std::string where(const std::string& source, int line) {
  return line > 0 ? source + ":" + std::to_string(line) + ": " : source + ": ";
}

std::string number_text(double v) { return exact_number_text(v); }

constexpr std::string_view kChanceBoundNames[kChanceBoundCount] = {"none", "wilson_lower",
                                                                   "order_statistic"};

std::string output_list() {
  std::string list;
  for (int k = 0; k < kOutputCount; ++k) {
    if (k) list += ", ";
    list.append(output_name(k));  // (operator+ here trips GCC 12's -Wstringop-overflow under LTO)
  }
  return list;
}

int output_index(std::string_view name) {
  for (int k = 0; k < kOutputCount; ++k) {
    if (output_name(k) == name) return k;
  }
  return -1;
}

int line_of(const toml::node& node) { return static_cast<int>(node.source().begin.line); }

// Reads the keys of one table with the messages the loader gives for fields.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string source, std::string prefix, int line)
      : table_(table), source_(std::move(source)), prefix_(std::move(prefix)), line_(line) {}

  // Every key must be one of `allowed`.
  void only(std::initializer_list<std::string_view> allowed) const {
    for (const auto& [k, v] : table_) {
      if (std::find(allowed.begin(), allowed.end(), k.str()) == allowed.end()) {
        std::string list;
        for (std::string_view a : allowed) {
          if (!list.empty()) list += ", ";
          list.append(a);
        }
        throw InputError(where(source_, line_of(v)) + prefix_ + "." + std::string(k.str()) +
                         ": unknown key (allowed: " + list + ")");
      }
    }
  }

  bool has(std::string_view key) const { return table_.contains(key); }

  std::string at(std::string_view key) const {
    const toml::node* n = table_.get(key);
    return where(source_, n ? line_of(*n) : line_) + prefix_ + "." + std::string(key);
  }

  // A number of the key's range (message: "must be in RANGE SUFFIX").
  double number(std::string_view key, const FieldRange& range, std::string_view suffix = "") const {
    std::string text = range_text(range);
    if (!suffix.empty()) text += " " + std::string(suffix);
    return number(key, range.min, range.min_open, range.max, range.max_open, text.c_str());
  }

  double number(std::string_view key, double lo, bool lo_open, double hi, bool hi_open,
                const char* range) const {
    const toml::node* n = table_.get(key);
    double v = 0.0;
    if (auto i = n->as_integer()) {
      v = static_cast<double>(i->get());
    } else if (auto d = n->as_floating_point()) {
      v = d->get();
    } else {
      throw InputError(at(key) + ": expected a number");
    }
    const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (!ok) throw InputError(at(key) + " = " + number_text(v) + ": must be in " + range);
    return v;
  }

  int integer(std::string_view key, const FieldRange& range) const {
    return integer(key, static_cast<int64_t>(range.min), static_cast<int64_t>(range.max));
  }

  int integer(std::string_view key, int64_t lo, int64_t hi) const {
    const toml::node* n = table_.get(key);
    auto i = n->as_integer();
    if (!i) throw InputError(at(key) + ": expected an integer");
    if (i->get() < lo || i->get() > hi) {
      throw InputError(at(key) + " = " + std::to_string(i->get()) + ": must be in [" +
                       std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
    return static_cast<int>(i->get());
  }

  std::string text(std::string_view key) const {
    const toml::node* n = table_.get(key);
    auto s = n->as_string();
    if (!s) throw InputError(at(key) + ": expected a string");
    return s->get();
  }

  // One of `names`; returns its index.
  int choice(std::string_view key, std::initializer_list<std::string_view> names) const {
    const std::string v = text(key);
    int index = 0;
    for (std::string_view name : names) {
      if (name == v) return index;
      ++index;
    }
    std::string list;
    for (std::string_view name : names) list += (list.empty() ? "\"" : ", \"") + std::string(name) + "\"";
    throw InputError(at(key) + " = \"" + v + "\": unknown; must be one of " + list);
  }

  int output(std::string_view key) const {
    const std::string v = text(key);
    const int k = output_index(v);
    if (k < 0) {
      throw InputError(at(key) + " = \"" + v + "\": unknown output (allowed: " + output_list() +
                       ")");
    }
    return k;
  }

 private:
  const toml::table& table_;
  std::string source_;
  std::string prefix_;
  int line_;
};

OptimizeAlgorithm algorithm_of(const TableReader& r, std::string_view key, bool allow_none) {
  const int k = allow_none
                    ? r.choice(key, {"cobyla", "bobyqa", "sbplx", "direct_l", "isres", "esch",
                                     "crs2", "none"})
                    : r.choice(key, {"cobyla", "bobyqa", "sbplx", "direct_l", "isres", "esch",
                                     "crs2"});
  return static_cast<OptimizeAlgorithm>(k);
}

void parse_variables(const toml::node& node, const std::string& source, OptimizeSpec& spec) {
  const toml::array* arr = node.as_array();
  if (!arr || arr->empty()) {
    throw InputError(where(source, line_of(node)) +
                     "optimize.variables: expected [[optimize.variables]] tables with path, min, "
                     "max and an optional start");
  }
  int index = 0;
  for (const toml::node& e : *arr) {
    ++index;
    const std::string prefix = "optimize.variables[" + std::to_string(index) + "]";
    const toml::table* t = e.as_table();
    if (!t) throw InputError(where(source, line_of(e)) + prefix + ": expected a table");
    const TableReader r(*t, source, prefix, line_of(e));
    r.only({"path", "min", "max", "start"});
    for (const char* key : {"path", "min", "max"}) {
      if (!r.has(key)) {
        throw InputError(where(source, line_of(e)) + prefix + ": needs '" + key +
                         "' (path, min, max; start is optional)");
      }
    }
    DesignVariable v;
    v.line = line_of(e);
    v.path = r.text("path");
    v.field = find_field(v.path);
    if (!v.field) {
      std::string msg = r.at("path") + " = \"" + v.path + "\": unknown field";
      const std::string near = closest_field(v.path);
      if (!near.empty()) msg += " (did you mean '" + near + "'?)";
      throw InputError(msg + "; `h2vtol fields` lists them all");
    }
    if (v.field->type != FieldType::real || !v.field->can_vary()) {
      throw InputError(r.at("path") + " = \"" + v.path +
                       "\": a design variable must be a real field of the aircraft, mission or "
                       "requirements (not an integer, choice, text, study.* or sizing.* field)");
    }
    for (const DesignVariable& other : spec.variables) {
      if (other.path == v.path) throw InputError(r.at("path") + " = \"" + v.path + "\": given twice");
    }
    const FieldSpec& f = *v.field;
    const std::string range = f.range_text();
    auto bound = [&](const char* key) {
      const double x = r.number(key, -INFINITY, false, INFINITY, false, "the field's range");
      if (!f.in_range(x)) {
        throw InputError(r.at(key) + " = " + number_text(x) + ": must be in " + range +
                         (f.unit == "-" ? std::string() : " " + std::string(f.unit)) +
                         " (the range of " + v.path + ")");
      }
      return x;
    };
    v.min = bound("min");
    v.max = bound("max");
    if (v.min > v.max) {
      throw InputError(r.at("min") + " = " + number_text(v.min) + " is above " + prefix +
                       ".max = " + number_text(v.max) + ": bounds reversed (min must be < max)");
    }
    if (v.min == v.max) {
      throw InputError(r.at("min") + " = " + prefix + ".max = " + number_text(v.min) +
                       ": an empty range; fix the field in its table instead");
    }
    if (r.has("start")) {
      v.start = r.number("start", v.min, false, v.max, false,
                         ("[" + number_text(v.min) + ", " + number_text(v.max) + "] (min, max)").c_str());
      v.has_start = true;
    }
    spec.variables.push_back(v);
  }
}

void parse_objective(const toml::node& node, const std::string& source, OptimizeSpec& spec) {
  const toml::table* t = node.as_table();
  if (!t) {
    throw InputError(where(source, line_of(node)) +
                     "optimize.objective: expected a table [optimize.objective] with output, "
                     "statistic, sense");
  }
  const TableReader r(*t, source, "optimize.objective", line_of(node));
  r.only({"output", "statistic", "probability", "k", "sense"});
  OptimizeObjective& o = spec.objective;
  o.line = line_of(node);
  if (!r.has("output")) {
    throw InputError(where(source, o.line) + "optimize.objective: needs 'output' (one of " +
                     output_list() + ")");
  }
  o.output = r.output("output");
  if (r.has("statistic")) {
    o.statistic = static_cast<ObjectiveStatistic>(r.choice("statistic", {"mean", "quantile", "mean_plus_k_std"}));
  }
  if (r.has("sense")) o.sense = static_cast<OptimizeSense>(r.choice("sense", {"minimize", "maximize"}));
  if (o.statistic == ObjectiveStatistic::quantile) {
    if (!r.has("probability")) {
      throw InputError(where(source, o.line) +
                       "optimize.objective: statistic = \"quantile\" needs 'probability' in (0, 1)");
    }
    o.probability = r.number("probability", 0.0, true, 1.0, true, "(0, 1)");
  } else if (r.has("probability")) {
    throw InputError(r.at("probability") + ": only for statistic = \"quantile\"");
  }
  if (o.statistic == ObjectiveStatistic::mean_plus_k_std) {
    if (!r.has("k")) {
      throw InputError(where(source, o.line) +
                       "optimize.objective: statistic = \"mean_plus_k_std\" needs 'k' in [-10, 10]");
    }
    o.k = r.number("k", -10.0, false, 10.0, false, "[-10, 10]");
  } else if (r.has("k")) {
    throw InputError(r.at("k") + ": only for statistic = \"mean_plus_k_std\"");
  }
}

std::string probability_text(double p) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", p);
  return buf;
}

void parse_constraints(const toml::node& node, const std::string& source, OptimizeSpec& spec) {
  const toml::array* arr = node.as_array();
  if (!arr) {
    throw InputError(where(source, line_of(node)) +
                     "optimize.constraints: expected [[optimize.constraints]] tables with type = "
                     "\"p_success\" | \"quantile\" | \"mean\" | \"thrust_to_weight\" | "
                     "\"wing_loading\" | \"stall_speed\" | \"disk_loading\"");
  }
  int index = 0;
  for (const toml::node& e : *arr) {
    ++index;
    const std::string prefix = "optimize.constraints[" + std::to_string(index) + "]";
    const toml::table* t = e.as_table();
    if (!t) throw InputError(where(source, line_of(e)) + prefix + ": expected a table");
    const TableReader r(*t, source, prefix, line_of(e));
    if (!r.has("type")) {
      throw InputError(where(source, line_of(e)) + prefix +
                       ": needs type = \"p_success\" | \"quantile\" | \"mean\" | "
                       "\"thrust_to_weight\" | \"wing_loading\" | \"stall_speed\" | "
                       "\"disk_loading\"");
    }
    OptimizeConstraint c;
    c.line = line_of(e);
    c.kind = static_cast<ConstraintKind>(r.choice(
        "type", {"p_success", "quantile", "mean", "thrust_to_weight", "wing_loading",
                 "stall_speed", "disk_loading"}));
    auto need = [&](const char* key, const char* what) {
      if (!r.has(key)) {
        throw InputError(where(source, c.line) + prefix + ": type = \"" +
                         std::string(constraint_kind_name(c.kind)) + "\" needs '" + key + "' " +
                         what);
      }
    };
    switch (c.kind) {
      case ConstraintKind::p_success: {
        r.only({"type", "min"});
        need("min", "(the target probability, in (0, 1))");
        c.limit = r.number("min", 0.0, true, 1.0, true, "(0, 1)");
        c.name = "p_success_min";
        c.unit = "-";
        for (const OptimizeConstraint& o : spec.constraints) {
          if (o.kind == ConstraintKind::p_success) {
            throw InputError(where(source, c.line) + prefix +
                             ": a second p_success constraint; give one target");
          }
        }
        spec.constraints.push_back(c);
        break;
      }
      case ConstraintKind::quantile:
      case ConstraintKind::mean: {
        const bool quantile = c.kind == ConstraintKind::quantile;
        if (quantile) {
          r.only({"type", "output", "probability", "min", "max"});
          need("probability", "in (0, 1)");
          c.probability = r.number("probability", 0.0, true, 1.0, true, "(0, 1)");
        } else {
          r.only({"type", "output", "min", "max"});
        }
        need("output", ("(one of " + output_list() + ")").c_str());
        c.output = r.output("output");
        c.unit = std::string(output_unit(c.output));
        if (!r.has("min") && !r.has("max")) {
          throw InputError(where(source, c.line) + prefix + ": needs 'min' and/or 'max'");
        }
        const std::string stem = (quantile ? "q" + probability_text(c.probability) : std::string("mean")) +
                                 "_" + std::string(output_name(c.output));
        if (r.has("min")) {
          OptimizeConstraint lo = c;
          lo.limit = r.number("min", -1e300, false, 1e300, false, "[-1e300, 1e300]");
          lo.is_max = false;
          lo.name = stem + "_min";
          spec.constraints.push_back(lo);
        }
        if (r.has("max")) {
          OptimizeConstraint hi = c;
          hi.limit = r.number("max", -1e300, false, 1e300, false, "[-1e300, 1e300]");
          hi.is_max = true;
          hi.name = stem + "_max";
          if (r.has("min") && hi.limit < spec.constraints.back().limit) {
            throw InputError(r.at("min") + " = " + number_text(spec.constraints.back().limit) +
                             " is above " + prefix + ".max = " + number_text(hi.limit) +
                             ": bounds reversed");
          }
          spec.constraints.push_back(hi);
        }
        break;
      }
      case ConstraintKind::thrust_to_weight: {
        r.only({"type", "min"});
        need("min", "(> 0)");
        c.limit = r.number("min", 0.0, true, 1e6, false, "(0, 1e6]");
        c.name = "thrust_to_weight_min";
        c.unit = "-";
        spec.constraints.push_back(c);
        break;
      }
      case ConstraintKind::wing_loading:
      case ConstraintKind::stall_speed:
      case ConstraintKind::disk_loading: {
        r.only({"type", "max"});
        need("max", "(> 0)");
        c.limit = r.number("max", 0.0, true, 1e9, false, "(0, 1e9]");
        c.is_max = true;
        c.name = c.kind == ConstraintKind::wing_loading   ? "wing_loading_N_m2_max"
                 : c.kind == ConstraintKind::stall_speed ? "stall_speed_m_s_max"
                                                         : "disk_loading_N_m2_max";
        c.unit = c.kind == ConstraintKind::stall_speed ? "m/s" : "N/m2";
        spec.constraints.push_back(c);
        break;
      }
    }
  }
  // Unique names (two quantile constraints on the same output and level, say).
  for (size_t i = 0; i < spec.constraints.size(); ++i) {
    int copies = 1;
    for (size_t j = 0; j < i; ++j) {
      if (spec.constraints[j].name == spec.constraints[i].name) ++copies;
    }
    if (copies > 1) spec.constraints[i].name += "_" + std::to_string(copies);
  }
}

std::string toml_number(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  std::string text = out.str();
  if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
  return text;
}

}  // namespace

std::string_view optimize_algorithm_name(OptimizeAlgorithm a) {
  return kAlgorithmNames[static_cast<int>(a)];
}

bool is_global_algorithm(OptimizeAlgorithm a) {
  return a == OptimizeAlgorithm::direct_l || a == OptimizeAlgorithm::isres ||
         a == OptimizeAlgorithm::esch || a == OptimizeAlgorithm::crs2;
}

std::string_view constraint_kind_name(ConstraintKind kind) {
  static constexpr std::string_view kNames[] = {"p_success",    "quantile",    "mean",
                                                "thrust_to_weight", "wing_loading",
                                                "stall_speed",  "disk_loading"};
  return kNames[static_cast<int>(kind)];
}

std::string objective_description(const OptimizeObjective& o) {
  const std::string out(output_name(o.output));
  switch (o.statistic) {
    case ObjectiveStatistic::mean: return "mean " + out;
    case ObjectiveStatistic::quantile: return "q" + probability_text(o.probability) + " " + out;
    case ObjectiveStatistic::mean_plus_k_std: return "mean + " + probability_text(o.k) + " std " + out;
  }
  return out;
}

void parse_optimize_table(const toml::node& node, const std::string& source, OptimizeSpec& spec) {
  const toml::table* t = node.as_table();
  if (!t) throw InputError(where(source, line_of(node)) + "optimize: expected a table [optimize]");
  spec = OptimizeSpec{};
  spec.present = true;
  spec.line = line_of(node);
  const TableReader r(*t, source, "optimize", spec.line);
  r.only({"algorithm", "local_algorithm", "polish_runs", "multistart", "inner_samples", "seed", "check_samples",
          "check_seeds", "check_seed", "chance_bound", "max_evaluations", "max_time_s", "relative_tolerance", "objective_tolerance",
          "initial_step",
          "chance_form", "penalty_weight", "sizing_tolerance_kg", "variables", "objective",
          "constraints"});
  if (r.has("algorithm")) spec.algorithm = algorithm_of(r, "algorithm", false);
  if (r.has("local_algorithm")) {
    spec.local_algorithm = algorithm_of(r, "local_algorithm", true);
    if (is_global_algorithm(spec.local_algorithm)) {
      throw InputError(r.at("local_algorithm") + " = \"" +
                       std::string(optimize_algorithm_name(spec.local_algorithm)) +
                       "\": must be a local algorithm: \"cobyla\", \"bobyqa\", \"sbplx\" or \"none\"");
    }
  }
  for (const OptimizeNumberKey& k : optimize_number_keys()) {
    if (!r.has(k.key)) continue;
    if (k.int_member) {
      spec.*k.int_member = r.integer(k.key, k.range);
    } else {
      std::string suffix = k.unit == "-" ? "" : std::string(k.unit);
      if (!k.note.empty()) suffix += (suffix.empty() ? "" : " ") + std::string(k.note);
      spec.*k.double_member = r.number(k.key, k.range, suffix);
    }
    if (k.given_member) spec.*k.given_member = true;
  }
  if (r.has("chance_form")) {
    spec.chance_form = static_cast<ChanceForm>(r.choice("chance_form", {"quantile", "indicator"}));
  }
  if (r.has("chance_bound")) {
    spec.chance_bound = static_cast<ChanceBound>(
        r.choice("chance_bound", {kChanceBoundNames[0], kChanceBoundNames[1], kChanceBoundNames[2]}));
  }
  if (!r.has("variables")) {
    throw InputError(where(source, spec.line) +
                     "optimize: needs [[optimize.variables]] (path, min, max, start)");
  }
  parse_variables(*t->get("variables"), source, spec);
  if (!r.has("objective")) {
    throw InputError(where(source, spec.line) +
                     "optimize: needs [optimize.objective] (output, statistic, sense)");
  }
  parse_objective(*t->get("objective"), source, spec);
  if (r.has("constraints")) parse_constraints(*t->get("constraints"), source, spec);
}

void finish_optimize_spec(Study& study, const std::string& source) {
  OptimizeSpec& spec = study.optimize;
  if (!spec.present) return;
  if (study.run.kind != StudyKind::reliability) {
    throw InputError(where(source, spec.line) + "optimize: needs study.kind = \"reliability\" " +
                     "(each candidate is sized at the nominal values and flown with the sampled " +
                     "flight-stage fields); this study's kind is \"" +
                     study_kind_name(study.run.kind) + "\"");
  }
  int index = 0;
  for (DesignVariable& v : spec.variables) {
    ++index;
    const std::string at = where(source, v.line) + "optimize.variables[" + std::to_string(index) + "]";
    for (const SampledField& sf : study.sampled) {
      if (sf.path == v.path) {
        throw InputError(at + ".path = \"" + v.path +
                         "\": the field has a distribution in this study; a design variable must "
                         "be a plain value (the optimiser sets it)");
      }
    }
    if (!v.has_start) {
      v.start = v.field->get_real(study);
      if (!(v.start >= v.min && v.start <= v.max)) {
        throw InputError(at + ": the study's " + v.path + " = " + number_text(v.start) +
                         " is outside [min, max] = [" + number_text(v.min) + ", " +
                         number_text(v.max) + "]; give start");
      }
      v.has_start = true;
    }
  }
}

std::string optimize_spec_toml(const OptimizeSpec& spec) {
  if (!spec.present) return "";
  std::string out = "\n[optimize]\n";
  auto key = [&](const char* k, const std::string& v) { out += std::string(k) + " = " + v + "\n"; };
  auto quoted = [](std::string_view s) { return "\"" + std::string(s) + "\""; };
  key("algorithm", quoted(optimize_algorithm_name(spec.algorithm)));
  key("local_algorithm", quoted(optimize_algorithm_name(spec.local_algorithm)));
  key("polish_runs", std::to_string(spec.polish_runs));
  key("multistart", std::to_string(spec.multistart));
  key("inner_samples", std::to_string(spec.inner_samples));
  if (spec.has_seed) key("seed", std::to_string(spec.seed));
  key("check_samples", std::to_string(spec.check_samples));
  key("check_seeds", std::to_string(spec.check_seeds));
  if (spec.has_check_seed) key("check_seed", std::to_string(spec.check_seed));
  key("max_evaluations", std::to_string(spec.max_evaluations));
  key("max_time_s", toml_number(spec.max_time_s));
  key("relative_tolerance", toml_number(spec.relative_tolerance));
  key("objective_tolerance", toml_number(spec.objective_tolerance));
  key("initial_step", toml_number(spec.initial_step));
  key("chance_form", quoted(spec.chance_form == ChanceForm::quantile ? "quantile" : "indicator"));
  key("chance_bound", quoted(chance_bound_name(spec.chance_bound)));
  key("penalty_weight", toml_number(spec.penalty_weight));
  key("sizing_tolerance_kg", toml_number(spec.sizing_tolerance_kg));
  const OptimizeObjective& o = spec.objective;
  out += "\n[optimize.objective]\n";
  key("output", quoted(output_name(o.output)));
  static constexpr std::string_view kStat[] = {"mean", "quantile", "mean_plus_k_std"};
  key("statistic", quoted(kStat[static_cast<int>(o.statistic)]));
  if (o.statistic == ObjectiveStatistic::quantile) key("probability", toml_number(o.probability));
  if (o.statistic == ObjectiveStatistic::mean_plus_k_std) key("k", toml_number(o.k));
  key("sense", quoted(o.sense == OptimizeSense::minimize ? "minimize" : "maximize"));
  for (const DesignVariable& v : spec.variables) {
    out += "\n[[optimize.variables]]\n";
    key("path", quoted(v.path));
    key("min", toml_number(v.min));
    key("max", toml_number(v.max));
    if (v.has_start) key("start", toml_number(v.start));
  }
  for (const OptimizeConstraint& c : spec.constraints) {
    out += "\n[[optimize.constraints]]\n";
    key("type", quoted(constraint_kind_name(c.kind)));
    if (c.output >= 0) key("output", quoted(output_name(c.output)));
    if (c.kind == ConstraintKind::quantile) key("probability", toml_number(c.probability));
    key(c.is_max ? "max" : "min", toml_number(c.limit));
  }
  return out;
}

std::span<const OptimizeNumberKey> optimize_number_keys() {
  static constexpr FieldRange kSeedRange{0, false, 2147483647, false};
  static const OptimizeNumberKey kKeys[] = {
      {"polish_runs", {0, false, 100, false}, &OptimizeSpec::polish_runs},
      {"multistart", {0, false, 1000, false}, &OptimizeSpec::multistart},
      {"inner_samples", {1, false, 1e7, false}, &OptimizeSpec::inner_samples},
      {"seed", kSeedRange, &OptimizeSpec::seed, nullptr, &OptimizeSpec::has_seed},
      {"check_samples", {1, false, 1e7, false}, &OptimizeSpec::check_samples},
      {"check_seeds", {kCheckSeedsMin, false, kCheckSeedsMax, false}, &OptimizeSpec::check_seeds},
      {"check_seed", kSeedRange, &OptimizeSpec::check_seed, nullptr, &OptimizeSpec::has_check_seed},
      {"max_evaluations", {1, false, 1e6, false}, &OptimizeSpec::max_evaluations},
      {"max_time_s", {0, false, 1e7, false}, nullptr, &OptimizeSpec::max_time_s, nullptr, "s",
       "(0: no limit)"},
      {"relative_tolerance", {0, true, 0.5, false}, nullptr, &OptimizeSpec::relative_tolerance},
      {"objective_tolerance", {0, false, 0.5, false}, nullptr, &OptimizeSpec::objective_tolerance},
      {"initial_step", {0, true, 1, false}, nullptr, &OptimizeSpec::initial_step},
      {"penalty_weight", {0, true, 1e12, false}, nullptr, &OptimizeSpec::penalty_weight},
      {"sizing_tolerance_kg", {0, true, 1, false}, nullptr, &OptimizeSpec::sizing_tolerance_kg,
       nullptr, "kg"},
  };
  return kKeys;
}

std::string_view chance_form_name(ChanceForm f) {
  return f == ChanceForm::quantile ? "quantile" : "indicator";
}

std::string_view chance_bound_name(ChanceBound b) { return kChanceBoundNames[static_cast<int>(b)]; }

std::string exact_number_text(double v) {
  // std::to_chars without a precision: the shortest representation that round-trips (C++17).
  char buf[64];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::string(buf, end);
}

std::string_view objective_statistic_name(ObjectiveStatistic s) {
  switch (s) {
    case ObjectiveStatistic::mean: return "mean";
    case ObjectiveStatistic::quantile: return "quantile";
    case ObjectiveStatistic::mean_plus_k_std: return "mean_plus_k_std";
  }
  return "";
}

const OptimizeConstraint* p_success_constraint(const OptimizeSpec& spec) {
  for (const OptimizeConstraint& c : spec.constraints) {
    if (c.kind == ConstraintKind::p_success) return &c;
  }
  return nullptr;
}

double p_success_target(const OptimizeSpec& spec) {
  const OptimizeConstraint* c = p_success_constraint(spec);
  return c ? c->limit : 0.99;
}

}  // namespace h2vtol
