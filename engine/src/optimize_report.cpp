// Reports of h2vtol optimize: the progress line, the text summary and the HDF5 file (layout in
// results/README.md).
#include <hdf5.h>

#include <cstdarg>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "h2vtol/engine/fields.hpp"
#include "h2vtol/engine/optimize.hpp"
#include "h2vtol/engine/run.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

std::string fmt(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* format, ...) {
  char buf[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof buf, format, args);
  va_end(args);
  return buf;
}

std::string unit_suffix(std::string_view unit) {
  return unit == "-" ? std::string() : " " + std::string(unit);
}

std::string bound_text(const OptimizeConstraint& c) {
  return fmt("%s %.6g", c.is_max ? "<=" : ">=", c.limit);
}

std::string chance_form_name(ChanceForm f) {
  return f == ChanceForm::quantile ? "quantile" : "indicator";
}

std::string statistic_name(ObjectiveStatistic s) {
  switch (s) {
    case ObjectiveStatistic::mean: return "mean";
    case ObjectiveStatistic::quantile: return "quantile";
    case ObjectiveStatistic::mean_plus_k_std: return "mean_plus_k_std";
  }
  return "";
}

double target_of(const OptimizeSpec& spec) {
  for (const OptimizeConstraint& c : spec.constraints) {
    if (c.kind == ConstraintKind::p_success) return c.limit;
  }
  return 0.99;
}

std::string p_line(const char* label, const DetailedEvaluation& d, uint64_t seed, bool with_cp) {
  const Evaluation& e = d.evaluation;
  std::string s = fmt("  %-14s N = %-9llu seed %-11llu P(success) = %.5f  95%% CI [%.5f, %.5f] (Wilson)",
                      label, static_cast<unsigned long long>(e.trials),
                      static_cast<unsigned long long>(seed), e.p_success, d.wilson.lo, d.wilson.hi);
  if (with_cp) s += fmt(", [%.5f, %.5f] (Clopper-Pearson)", d.clopper_pearson.lo, d.clopper_pearson.hi);
  return s + fmt(", %llu of %llu\n", static_cast<unsigned long long>(e.successes),
                 static_cast<unsigned long long>(e.trials));
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// ---- HDF5 (plain types: little-endian float64/uint8/uint64/int32, UTF-8 strings) ----------
void check(herr_t status, const std::string& what) {
  if (status < 0) throw std::runtime_error("HDF5: " + what + " failed");
}
hid_t checked(hid_t id, const std::string& what) {
  if (id < 0) throw std::runtime_error("HDF5: " + what + " failed");
  return id;
}

class H5Out {
 public:
  explicit H5Out(const std::string& path) : path_(path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    file_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file_ < 0) throw InputError(path + ": cannot create the results file");
    lcpl_ = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl_, 1);
  }
  ~H5Out() {  // after an error: release quietly (the caller removes the file)
    if (lcpl_ >= 0) H5Pclose(lcpl_);
    if (file_ >= 0) H5Fclose(file_);
  }
  H5Out(const H5Out&) = delete;
  H5Out& operator=(const H5Out&) = delete;

  void close() {
    if (lcpl_ >= 0) H5Pclose(lcpl_);
    lcpl_ = -1;
    if (file_ >= 0) check(H5Fclose(file_), "close " + path_);
    file_ = -1;
  }

  void group(const std::string& path) {
    H5Gclose(checked(H5Gcreate2(file_, path.c_str(), lcpl_, H5P_DEFAULT, H5P_DEFAULT), "group " + path));
  }

  // A dataset: scalar when `scalar`, else 1-D of values.size().
  template <class T>
  void data(const std::string& path, hid_t file_type, hid_t mem_type, const std::vector<T>& values,
            bool scalar, const std::vector<std::string>& attrs = {}) {
    const hsize_t n = values.size();
    const hid_t space = scalar ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr);
    const hid_t d = checked(H5Dcreate2(file_, path.c_str(), file_type, space, lcpl_, H5P_DEFAULT,
                                       H5P_DEFAULT),
                            "dataset " + path);
    if (n > 0) check(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), path);
    for (size_t k = 0; k + 1 < attrs.size(); k += 2) string_attr(d, attrs[k], attrs[k + 1]);
    H5Dclose(d);
    H5Sclose(space);
  }
  void f64(const std::string& path, const std::vector<double>& v, const std::vector<std::string>& attrs = {}) {
    data(path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v, false, attrs);
  }
  void f64(const std::string& path, double v, const std::vector<std::string>& attrs = {}) {
    data(path, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, std::vector<double>{v}, true, attrs);
  }
  void u64(const std::string& path, const std::vector<uint64_t>& v, const std::vector<std::string>& attrs = {}) {
    data(path, H5T_STD_U64LE, H5T_NATIVE_UINT64, v, false, attrs);
  }
  void u64(const std::string& path, uint64_t v) {
    data(path, H5T_STD_U64LE, H5T_NATIVE_UINT64, std::vector<uint64_t>{v}, true);
  }
  void u8(const std::string& path, const std::vector<uint8_t>& v, const std::vector<std::string>& attrs = {}) {
    data(path, H5T_STD_U8LE, H5T_NATIVE_UINT8, v, false, attrs);
  }
  void u8(const std::string& path, uint8_t v) {
    data(path, H5T_STD_U8LE, H5T_NATIVE_UINT8, std::vector<uint8_t>{v}, true);
  }
  void i32(const std::string& path, const std::vector<int32_t>& v) {
    data(path, H5T_STD_I32LE, H5T_NATIVE_INT32, v, false);
  }

  // Attributes on an existing object ("/" for the root).
  void attr(const std::string& object, const std::string& name, const std::string& value) {
    const hid_t o = checked(H5Oopen(file_, object.c_str(), H5P_DEFAULT), "open " + object);
    string_attr(o, name, value);
    H5Oclose(o);
  }
  void attr(const std::string& object, const std::string& name, const std::vector<std::string>& values) {
    const hid_t o = checked(H5Oopen(file_, object.c_str(), H5P_DEFAULT), "open " + object);
    const hid_t type = string_type();
    const hsize_t n = values.size();
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t a = checked(H5Acreate2(o, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), name);
    std::vector<const char*> ptrs;
    for (const std::string& v : values) ptrs.push_back(v.c_str());
    check(H5Awrite(a, type, ptrs.data()), "attribute " + name);
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
    H5Oclose(o);
  }
  void attr(const std::string& object, const std::string& name, double value) {
    number_attr(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
  }
  void attr_u64(const std::string& object, const std::string& name, uint64_t value) {
    number_attr(object, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &value);
  }

 private:
  static hid_t string_type() {
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    return t;
  }
  static void string_attr(hid_t object, const std::string& name, const std::string& value) {
    const hid_t type = string_type();
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = checked(H5Acreate2(object, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), name);
    const char* text = value.c_str();
    check(H5Awrite(a, type, &text), "attribute " + name);
    H5Aclose(a);
    H5Sclose(space);
    H5Tclose(type);
  }
  void number_attr(const std::string& object, const std::string& name, hid_t file_type,
                   hid_t mem_type, const void* value) {
    const hid_t o = checked(H5Oopen(file_, object.c_str(), H5P_DEFAULT), "open " + object);
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t a = checked(H5Acreate2(o, name.c_str(), file_type, space, H5P_DEFAULT, H5P_DEFAULT), name);
    check(H5Awrite(a, mem_type, value), "attribute " + name);
    H5Aclose(a);
    H5Sclose(space);
    H5Oclose(o);
  }

  std::string path_;
  hid_t file_ = -1;
  hid_t lcpl_ = -1;
};

std::vector<std::string> status_names() {
  std::vector<std::string> v;
  for (int s = 0; s < kStatusCount; ++s) v.emplace_back(status_name(s));
  return v;
}
std::vector<std::string> bit_names() {
  std::vector<std::string> v;
  for (int b = 0; b < kFailureBitCount; ++b) v.emplace_back(failure_bit_name(b));
  return v;
}

// /optimization/best and /optimization/check: one evaluated design with its statistics.
void write_design(H5Out& h5, const std::string& g, const OptimizeSpec& spec,
                  const DetailedEvaluation& d) {
  const Evaluation& e = d.evaluation;
  h5.group(g);
  for (size_t k = 0; k < spec.variables.size(); ++k) {
    h5.f64(g + "/variables/" + spec.variables[k].path, e.x[k],
           {"units", std::string(spec.variables[k].field->unit)});
  }
  h5.f64(g + "/objective", e.objective,
         {"units", std::string(output_unit(spec.objective.output)), "statistic",
          objective_description(spec.objective)});
  for (size_t j = 0; j < spec.constraints.size(); ++j) {
    const OptimizeConstraint& c = spec.constraints[j];
    h5.f64(g + "/constraints/" + c.name, e.constraint_values[j],
           {"units", c.unit, "bound", c.is_max ? "max" : "min"});
    h5.attr(g + "/constraints/" + c.name, "limit", c.limit);
    h5.f64(g + "/violations/" + c.name, e.violations[j], {"units", "-"});
  }
  h5.u8(g + "/feasible", static_cast<uint8_t>(e.feasible ? 1 : 0));
  h5.u8(g + "/candidate_status", static_cast<uint8_t>(e.status));
  h5.f64(g + "/p_success", e.p_success, {"units", "-"});
  h5.f64(g + "/p_success_ci95", std::vector<double>{d.wilson.lo, d.wilson.hi}, {"units", "-", "method", "wilson"});
  h5.f64(g + "/p_success_ci95_clopper_pearson",
         std::vector<double>{d.clopper_pearson.lo, d.clopper_pearson.hi}, {"units", "-"});
  h5.u64(g + "/successes", e.successes);
  h5.u64(g + "/trials", e.trials);
  h5.f64(g + "/limit_state_quantile", e.limit_state_quantile, {"units", "-"});
  h5.attr(g + "/limit_state_quantile", "probability", 1.0 - target_of(spec));
  h5.f64(g + "/nominal_takeoff_mass_kg", e.nominal_takeoff_mass_kg, {"units", "kg"});
  h5.f64(g + "/hydrogen_loaded_kg", e.hydrogen_loaded_kg, {"units", "kg"});
  std::vector<uint64_t> sc(d.status_counts.begin(), d.status_counts.end());
  std::vector<uint64_t> fc(d.failure_counts.begin(), d.failure_counts.end());
  h5.u64(g + "/status_counts", sc);
  h5.attr(g + "/status_counts", "names", status_names());
  h5.u64(g + "/failure_mode_counts", fc);
  h5.attr(g + "/failure_mode_counts", "names", bit_names());
  for (const OutputSummary& o : d.outputs) {
    const std::string p = g + "/outputs/" + o.name;
    h5.f64(p + "/count", static_cast<double>(o.count), {"units", "-"});
    h5.f64(p + "/mean", o.mean, {"units", o.unit});
    h5.f64(p + "/std", o.std, {"units", o.unit});
    h5.f64(p + "/min", o.min, {"units", o.unit});
    h5.f64(p + "/max", o.max, {"units", o.unit});
    h5.f64(p + "/quantiles", std::vector<double>(o.quantiles.begin(), o.quantiles.end()), {"units", o.unit});
    h5.attr(p + "/quantiles", "probabilities", std::string("0.05, 0.5, 0.95, 0.99"));
  }
}

}  // namespace

std::string optimize_evaluation_line(const Study& study, const Evaluation& e) {
  const OptimizeSpec& spec = study.optimize;
  std::string s = fmt("eval %4d %-10s x = [", e.index, std::string(optimize_phase_name(static_cast<int>(e.phase))).c_str());
  for (size_t k = 0; k < e.x.size(); ++k) s += fmt("%s%.6g", k ? ", " : "", e.x[k]);
  s += "]";
  if (e.status != CandidateStatus::evaluated) {
    return s + "  " + std::string(candidate_status_name(static_cast<int>(e.status))) + ": " + e.message + "\n";
  }
  s += fmt("  %s = %.6g%s  p = %.5f", objective_description(spec.objective).c_str(), e.objective,
           unit_suffix(output_unit(spec.objective.output)).c_str(), e.p_success);
  s += fmt("  Q_g = %+.4g", e.limit_state_quantile);
  s += e.feasible ? "  feasible" : fmt("  violation %.3g", e.total_violation);
  return s + fmt("  (%.0f ms)\n", e.seconds * 1e3);
}

std::string optimize_summary_text(const Study& study, const OptimizeResult& r) {
  const OptimizeSpec& spec = study.optimize;
  std::string out;
  out += "h2vtol optimize: " + study.name +
         (study.source_path.empty() ? "" : " (" + study.source_path + ")") + "\n";
  out += fmt("objective: %s %s; %zu variable%s, %zu constraint%s\n",
             spec.objective.sense == OptimizeSense::minimize ? "minimize" : "maximize",
             objective_description(spec.objective).c_str(), spec.variables.size(),
             spec.variables.size() == 1 ? "" : "s", spec.constraints.size(),
             spec.constraints.size() == 1 ? "" : "s");
  out += fmt("algorithm: %s", std::string(optimize_algorithm_name(spec.algorithm)).c_str());
  if (spec.local_algorithm != OptimizeAlgorithm::none && spec.polish_runs > 0) {
    out += fmt(", polish %s (%d restarts at most)",
               std::string(optimize_algorithm_name(spec.local_algorithm)).c_str(), spec.polish_runs);
  }
  if (spec.multistart > 0) out += fmt(", multistart %d", spec.multistart);
  out += fmt("; constraints: %s; chance form: %s\n", r.constraint_handling.c_str(),
             chance_form_name(spec.chance_form).c_str());
  out += fmt("estimator: sample average over N = %llu inner samples, seed %llu, the same (common "
             "random numbers) for every candidate; %d thread%s\n",
             static_cast<unsigned long long>(r.inner_samples), static_cast<unsigned long long>(r.seed),
             r.threads, r.threads == 1 ? "" : "s");
  for (const OptimizeRunRecord& run : r.runs) {
    out += fmt("run %-10s %-22s %-16s %d evaluations\n",
               std::string(optimize_phase_name(static_cast<int>(run.phase))).c_str(),
               run.algorithm.c_str(), run.termination.c_str(), run.evaluations);
  }
  out += fmt("%zu evaluations in %.2f s (%.1f ms each)\n", r.history.size(), r.seconds,
             r.history.empty() ? 0.0 : 1e3 * r.seconds / static_cast<double>(r.history.size()));
  out += r.message + "\n";

  const Evaluation& b = r.best_evaluation();
  const Evaluation& s0 = r.history.front();
  out += fmt("\n%s design (evaluation %d, %s)\n", r.feasible ? "Best" : "Least infeasible", b.index,
             std::string(optimize_phase_name(static_cast<int>(b.phase))).c_str());
  out += fmt("  %-34s %12s %12s %12s %12s  %s\n", "variable", "start", "best", "min", "max", "unit");
  for (size_t k = 0; k < spec.variables.size(); ++k) {
    const DesignVariable& v = spec.variables[k];
    out += fmt("  %-34s %12.6g %12.6g %12.6g %12.6g  %s\n", v.path.c_str(), s0.x[k], b.x[k], v.min,
               v.max, std::string(v.field->unit).c_str());
  }
  const std::string unit = unit_suffix(output_unit(spec.objective.output));
  if (s0.status == CandidateStatus::evaluated) {
    out += fmt("  %s: start %.6g%s -> best %.6g%s\n", objective_description(spec.objective).c_str(),
               s0.objective, unit.c_str(), b.objective, unit.c_str());
  } else {
    out += fmt("  %s: best %.6g%s (the start could not be evaluated: %s)\n",
               objective_description(spec.objective).c_str(), b.objective, unit.c_str(),
               s0.message.c_str());
  }
  if (b.status == CandidateStatus::evaluated) {
    out += fmt("  nominal design: %.5f kg takeoff, %.6f kg hydrogen loaded\n",
               b.nominal_takeoff_mass_kg, b.hydrogen_loaded_kg);
  }
  if (!spec.constraints.empty()) {
    out += fmt("  %-34s %12s %14s %12s\n", "constraint (in-sample)", "value", "bound", "violation");
    for (size_t j = 0; j < spec.constraints.size(); ++j) {
      const OptimizeConstraint& c = spec.constraints[j];
      out += fmt("  %-34s %12.6g %14s %12.3g  %s\n", c.name.c_str(), b.constraint_values[j],
                 bound_text(c).c_str(), b.violations[j],
                 b.violations[j] <= kFeasibilityTolerance ? "ok" : "VIOLATED");
      if (c.kind == ConstraintKind::p_success) {
        out += fmt("    the optimiser's form (%s): %s\n", chance_form_name(spec.chance_form).c_str(),
                   spec.chance_form == ChanceForm::quantile
                       ? fmt("Q_%.4g(limit state) = %+.5g >= 0", 1.0 - c.limit, b.limit_state_quantile).c_str()
                       : fmt("successes / N = %.5f >= %.4g", b.p_success, c.limit).c_str());
      }
    }
  }

  out += "\nProbability of success of the best design\n";
  out += p_line("in-sample", r.best_detail, r.seed, false);
  if (r.has_check) {
    out += p_line("out-of-sample", r.check, r.check_seed, true);
    out += fmt("  (in-sample: the optimiser's own sample, which the search can flatter; out-of-sample: "
               "a fresh independent sample, %.2f s)\n", r.check_seconds);
    const double target = target_of(spec);
    bool has_target = false;
    for (const OptimizeConstraint& c : spec.constraints) has_target |= c.kind == ConstraintKind::p_success;
    if (has_target) {
      out += fmt("  target %.4g: out-of-sample estimate %s the target; its 95 %% interval %s it\n", target,
                 r.check.evaluation.p_success >= target ? "meets" : "falls short of",
                 r.check.wilson.lo >= target  ? "lies above"
                 : r.check.wilson.hi < target ? "lies below"
                                              : "contains");
    }
    const DetailedEvaluation& c = r.check;
    out += "  failure modes (out-of-sample):";
    bool any = false;
    for (int f = 0; f < kFailureBitCount; ++f) {
      if (c.failure_counts[f]) {
        out += fmt(" %s %.3f %%;", std::string(failure_bit_name(f)).c_str(),
                   100.0 * static_cast<double>(c.failure_counts[f]) / static_cast<double>(c.evaluation.trials));
        any = true;
      }
    }
    out += any ? "\n" : " none\n";
  }
  const DetailedEvaluation& stats = r.has_check ? r.check : r.best_detail;
  out += fmt("\nOutputs of the best design (%s, flown samples)\n", r.has_check ? "out-of-sample" : "in-sample");
  out += fmt("  %-24s %6s %12s %12s %12s %12s %12s %12s\n", "output", "unit", "mean", "std", "q05",
             "q50", "q95", "q99");
  for (const OutputSummary& o : stats.outputs) {
    out += fmt("  %-24s %6s %12.6g %12.6g %12.6g %12.6g %12.6g %12.6g\n", o.name.c_str(),
               o.unit.c_str(), o.mean, o.std, o.quantiles[0], o.quantiles[1], o.quantiles[2],
               o.quantiles[3]);
  }
  return out;
}

void write_optimize_h5(const std::string& path, const Study& study, const OptimizeResult& r) {
  const OptimizeSpec& spec = study.optimize;
  const std::string temp = path + ".partial";
  try {
    H5Out h5(temp);
    h5.attr("/", "h2vtol_version", std::string(H2VTOL_VERSION));
    h5.attr("/", "format_version", std::string("1.0"));
    h5.attr("/", "command", std::string("optimize"));
    h5.attr("/", "study_toml", study_to_toml(study));
    h5.attr("/", "best_study_toml", study_to_toml(r.best_study));
    h5.attr("/", "study_name", study.name);
    h5.attr("/", "study_kind", std::string(study_kind_name(study.run.kind)));
    h5.attr("/", "created_utc", utc_now());

    const std::string o = "/optimization";
    h5.group(o);
    h5.attr(o, "algorithm", std::string(optimize_algorithm_name(spec.algorithm)));
    h5.attr(o, "local_algorithm", std::string(optimize_algorithm_name(spec.local_algorithm)));
    h5.attr(o, "constraint_handling", r.constraint_handling);
    h5.attr(o, "chance_form", chance_form_name(spec.chance_form));
    h5.attr(o, "objective", objective_description(spec.objective));
    h5.attr(o, "objective_output", std::string(output_name(spec.objective.output)));
    h5.attr(o, "objective_statistic", statistic_name(spec.objective.statistic));
    h5.attr(o, "sense", std::string(spec.objective.sense == OptimizeSense::minimize ? "minimize" : "maximize"));
    h5.attr(o, "message", r.message);
    h5.attr(o, "feasible", std::string(r.feasible ? "true" : "false"));
    h5.attr_u64(o, "inner_samples", r.inner_samples);
    h5.attr_u64(o, "seed", r.seed);
    h5.attr_u64(o, "threads", static_cast<uint64_t>(r.threads));
    h5.attr_u64(o, "evaluations", r.history.size());
    h5.attr(o, "seconds", r.seconds);
    h5.attr(o, "relative_tolerance", spec.relative_tolerance);
    h5.attr_u64(o, "max_evaluations", static_cast<uint64_t>(spec.max_evaluations));
    h5.attr(o, "max_time_s", spec.max_time_s);

    // History: one row per evaluation.
    const std::string h = o + "/history";
    h5.group(h);
    const size_t n = r.history.size();
    auto column = [&](auto get) {
      std::vector<double> v(n);
      for (size_t i = 0; i < n; ++i) v[i] = get(r.history[i]);
      return v;
    };
    std::vector<uint64_t> index(n), successes(n), trials(n);
    std::vector<uint8_t> phase(n), status(n), feasible(n);
    for (size_t i = 0; i < n; ++i) {
      const Evaluation& e = r.history[i];
      index[i] = static_cast<uint64_t>(e.index);
      successes[i] = e.successes;
      trials[i] = e.trials;
      phase[i] = static_cast<uint8_t>(e.phase);
      status[i] = static_cast<uint8_t>(e.status);
      feasible[i] = e.feasible ? 1 : 0;
    }
    h5.u64(h + "/index", index, {"units", "-"});
    h5.u8(h + "/phase", phase, {"units", "-"});
    std::vector<std::string> phases, statuses;
    for (int p = 0; p < kOptimizePhaseCount; ++p) phases.emplace_back(optimize_phase_name(p));
    for (int s = 0; s < kCandidateStatusCount; ++s) statuses.emplace_back(candidate_status_name(s));
    h5.attr(h + "/phase", "code_names", phases);
    h5.u8(h + "/candidate_status", status, {"units", "-"});
    h5.attr(h + "/candidate_status", "code_names", statuses);
    for (size_t k = 0; k < spec.variables.size(); ++k) {
      const DesignVariable& v = spec.variables[k];
      const std::string p = h + "/variables/" + v.path;
      h5.f64(p, column([k](const Evaluation& e) { return e.x[k]; }), {"units", std::string(v.field->unit)});
      h5.attr(p, "min", v.min);
      h5.attr(p, "max", v.max);
      h5.attr(p, "start", v.start);
    }
    h5.f64(h + "/objective", column([](const Evaluation& e) { return e.objective; }),
           {"units", std::string(output_unit(spec.objective.output)), "statistic",
            objective_description(spec.objective)});
    for (size_t j = 0; j < spec.constraints.size(); ++j) {
      const OptimizeConstraint& c = spec.constraints[j];
      const std::string p = h + "/constraints/" + c.name;
      h5.f64(p, column([j](const Evaluation& e) { return e.constraint_values[j]; }),
             {"units", c.unit, "kind", std::string(constraint_kind_name(c.kind)), "bound",
              c.is_max ? "max" : "min"});
      h5.attr(p, "limit", c.limit);
      h5.f64(h + "/violations/" + c.name, column([j](const Evaluation& e) { return e.violations[j]; }),
             {"units", "-"});
    }
    h5.f64(h + "/total_violation", column([](const Evaluation& e) { return e.total_violation; }), {"units", "-"});
    h5.u8(h + "/feasible", feasible, {"units", "-"});
    h5.f64(h + "/p_success", column([](const Evaluation& e) { return e.p_success; }), {"units", "-"});
    h5.u64(h + "/successes", successes, {"units", "-"});
    h5.u64(h + "/trials", trials, {"units", "-"});
    h5.f64(h + "/limit_state_quantile", column([](const Evaluation& e) { return e.limit_state_quantile; }),
           {"units", "-"});
    h5.attr(h + "/limit_state_quantile", "probability", 1.0 - target_of(spec));
    h5.f64(h + "/nominal_takeoff_mass_kg", column([](const Evaluation& e) { return e.nominal_takeoff_mass_kg; }),
           {"units", "kg"});
    h5.f64(h + "/hydrogen_loaded_kg", column([](const Evaluation& e) { return e.hydrogen_loaded_kg; }),
           {"units", "kg"});
    h5.f64(h + "/seconds", column([](const Evaluation& e) { return e.seconds; }), {"units", "s"});

    // The NLopt runs.
    const std::string runs = o + "/runs";
    h5.group(runs);
    std::vector<uint8_t> run_phase;
    std::vector<uint64_t> run_evals;
    std::vector<int32_t> run_codes;
    std::vector<std::string> run_alg, run_term;
    for (const OptimizeRunRecord& run : r.runs) {
      run_phase.push_back(static_cast<uint8_t>(run.phase));
      run_evals.push_back(static_cast<uint64_t>(run.evaluations));
      run_codes.push_back(run.nlopt_result);
      run_alg.push_back(run.algorithm);
      run_term.push_back(run.termination);
    }
    if (!r.runs.empty()) {
      h5.u8(runs + "/phase", run_phase);
      h5.attr(runs + "/phase", "code_names", phases);
      h5.u64(runs + "/evaluations", run_evals);
      h5.i32(runs + "/nlopt_result", run_codes);
      h5.attr(runs, "algorithm", run_alg);
      h5.attr(runs, "termination", run_term);
    }

    write_design(h5, o + "/best", spec, r.best_detail);
    h5.attr_u64(o + "/best", "evaluation", static_cast<uint64_t>(r.best_evaluation().index));
    h5.attr_u64(o + "/best", "samples", r.inner_samples);
    h5.attr_u64(o + "/best", "seed", r.seed);
    if (r.has_check) {
      write_design(h5, o + "/check", spec, r.check);
      h5.attr_u64(o + "/check", "samples", r.check.evaluation.trials);
      h5.attr_u64(o + "/check", "seed", r.check_seed);
      h5.attr(o + "/check", "seconds", r.check_seconds);
    }
    h5.close();
  } catch (...) {
    std::remove(temp.c_str());
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::remove(temp.c_str());
    throw std::runtime_error(path + ": cannot move the finished file into place: " + ec.message());
  }
}

}  // namespace h2vtol
