// The keys of a study file that are not fields of the table in fields.cpp: [expect],
// [[expect.output]], [[correlation]], [optimize] with its variables, objective and constraints,
// and the keys of a distribution table. `h2vtol fields` lists them after the fields; the parsers
// (study.cpp, optimize_spec.cpp) name the same keys in their "unknown key (allowed: ...)"
// messages, which tests/engine/test_study.cpp holds equal to this table. The numeric [optimize]
// keys take their range and default from the parser's own table (optimize_number_keys) and
// OptimizeSpec's in-class values, and their unit: written "" here.
#include <array>
#include <deque>
#include <string>
#include <vector>

#include "h2vtol/engine/study/fields.hpp"
#include "h2vtol/engine/study/optimize_spec.hpp"

namespace h2vtol {
namespace {

constexpr std::array kSectionKeys{
    // [expect] (study.cpp, parse_expect)
    SectionKey{"expect.p_success_min", "-", "[0, 1]", "none",
               "run: exit 5 unless P(success) >= this"},
    SectionKey{"expect.p_success_max", "-", "[0, 1]", "none",
               "run: exit 5 unless P(success) <= this"},
    SectionKey{"expect.output.output", "-", "an output name", "required",
               "[[expect.output]]: the output whose statistic is checked"},
    SectionKey{"expect.output.statistic", "-", "one of \"mean\", \"quantile\"", "\"mean\"",
               "[[expect.output]]: the statistic of the output"},
    SectionKey{"expect.output.probability", "-", "(0, 1)", "none",
               "[[expect.output]]: the quantile's probability (statistic = \"quantile\")"},
    SectionKey{"expect.output.min", "output's", "finite", "none",
               "[[expect.output]]: exit 5 unless the statistic >= this (min and/or max)"},
    SectionKey{"expect.output.max", "output's", "finite", "none",
               "[[expect.output]]: exit 5 unless the statistic <= this"},
    // [[correlation]] (study.cpp, parse_correlations)
    SectionKey{"correlation.fields", "-", "[\"a\", \"b\"], two sampled fields", "required",
               "[[correlation]]: the pair of sampled fields correlated (Gaussian copula)"},
    SectionKey{"correlation.rank", "-", "(-1, 1)", "required",
               "[[correlation]]: their Spearman rank correlation"},
    // [optimize] (optimize_spec.cpp, parse_optimize_table)
    SectionKey{"optimize.algorithm", "-",
               "one of \"cobyla\", \"bobyqa\", \"sbplx\", \"direct_l\", \"isres\", \"esch\", "
               "\"crs2\"",
               "\"cobyla\"", "NLopt algorithm of the search"},
    SectionKey{"optimize.local_algorithm", "-", "one of \"cobyla\", \"bobyqa\", \"sbplx\", \"none\"",
               "\"cobyla\"", "local polish after a global algorithm"},
    SectionKey{"optimize.polish_runs", "", "", "", "local restarts at most"},
    SectionKey{"optimize.multistart", "", "", "",
               "extra local runs from Halton points of the box"},
    SectionKey{"optimize.inner_samples", "", "", "",
               "samples per evaluation (the sample-average approximation)"},
    SectionKey{"optimize.seed", "", "", "study.seed",
               "seed of the common random numbers"},
    SectionKey{"optimize.check_samples", "", "", "",
               "samples of each out-of-sample check seed"},
    SectionKey{"optimize.check_seeds", "", "", "",
               "independent seeds of the out-of-sample check"},
    SectionKey{"optimize.check_seed", "", "", "optimize.seed",
               "seed the check seeds derive from"},
    SectionKey{"optimize.chance_bound", "-", "one of \"none\", \"wilson_lower\", \"order_statistic\"",
               "\"wilson_lower\"", "how the p_success constraint is bounded"},
    SectionKey{"optimize.max_evaluations", "", "", "",
               "evaluation budget, all phases together"},
    SectionKey{"optimize.max_time_s", "", "", "", "time budget (0: no limit)"},
    SectionKey{"optimize.relative_tolerance", "", "", "",
               "stop when the design moves less than this"},
    SectionKey{"optimize.objective_tolerance", "", "", "",
               "stop when the objective improves less than this"},
    SectionKey{"optimize.initial_step", "", "", "",
               "first step of local runs, share of each variable's range"},
    SectionKey{"optimize.chance_form", "-", "one of \"quantile\", \"indicator\"", "\"quantile\"",
               "how the p_success constraint is written"},
    SectionKey{"optimize.penalty_weight", "", "", "",
               "exact penalty per unit violation (direct_l, esch, crs2)"},
    SectionKey{"optimize.sizing_tolerance_kg", "", "", "",
               "tolerance of each candidate's nominal sizing"},
    SectionKey{"optimize.variables.path", "-", "a real field", "required",
               "[[optimize.variables]]: the design variable"},
    SectionKey{"optimize.variables.min", "field's", "the field's range", "required",
               "[[optimize.variables]]: lower bound"},
    SectionKey{"optimize.variables.max", "field's", "the field's range", "required",
               "[[optimize.variables]]: upper bound"},
    SectionKey{"optimize.variables.start", "field's", "[min, max]", "the study's value",
               "[[optimize.variables]]: starting value"},
    SectionKey{"optimize.objective.output", "-", "an output name", "required",
               "[optimize.objective]: the output optimised"},
    SectionKey{"optimize.objective.statistic", "-",
               "one of \"mean\", \"quantile\", \"mean_plus_k_std\"", "\"mean\"",
               "[optimize.objective]: its statistic"},
    SectionKey{"optimize.objective.probability", "-", "(0, 1)", "none",
               "[optimize.objective]: the quantile's probability"},
    SectionKey{"optimize.objective.k", "-", "[-10, 10]", "none",
               "[optimize.objective]: k of mean + k std"},
    SectionKey{"optimize.objective.sense", "-", "one of \"minimize\", \"maximize\"",
               "\"minimize\"", "[optimize.objective]: direction"},
    SectionKey{"optimize.constraints.type", "-",
               "one of \"p_success\", \"quantile\", \"mean\", \"thrust_to_weight\", "
               "\"wing_loading\", \"stall_speed\", \"disk_loading\"",
               "required", "[[optimize.constraints]]: what is constrained"},
    SectionKey{"optimize.constraints.output", "-", "an output name", "none",
               "[[optimize.constraints]]: the output (quantile, mean)"},
    SectionKey{"optimize.constraints.probability", "-", "(0, 1)", "none",
               "[[optimize.constraints]]: the quantile's probability"},
    SectionKey{"optimize.constraints.min", "type's", "by type", "none",
               "[[optimize.constraints]]: lower limit"},
    SectionKey{"optimize.constraints.max", "type's", "by type", "none",
               "[[optimize.constraints]]: upper limit"},
    // A distribution: FIELD = { dist = "...", ... } (study.cpp, parse_distribution)
    SectionKey{"<field>.dist", "-",
               "one of \"fixed\", \"uniform\", \"normal\", \"truncated_normal\", \"lognormal\", "
               "\"triangular\", \"beta\", \"weibull\", \"choice\"",
               "required", "the distribution of a sampled field"},
    SectionKey{"<field>.nominal", "field's", "the distribution's support and the field's range",
               "the mean (choice: likeliest)", "the value the design is sized with"},
    SectionKey{"<field>.stage", "-", "one of \"design\", \"flight\"", "by study.kind",
               "design (drawn per design) or flight (per flight)"},
    SectionKey{"<field>.value", "field's", "the field's range", "required", "fixed: the value"},
    SectionKey{"<field>.min", "field's", "< max", "required (beta 0, weibull 0)",
               "uniform, truncated_normal, triangular, beta: lower end; weibull: location"},
    SectionKey{"<field>.max", "field's", "> min", "required (beta 1)",
               "uniform, truncated_normal, triangular, beta: upper end"},
    SectionKey{"<field>.mean", "field's", "finite", "required",
               "normal, truncated_normal: mean (of the parent normal)"},
    SectionKey{"<field>.std", "field's", "> 0", "required",
               "normal, truncated_normal: standard deviation"},
    SectionKey{"<field>.mu", "-", "finite", "required", "lognormal: mean of log X"},
    SectionKey{"<field>.sigma", "-", "> 0", "required", "lognormal: std of log X"},
    SectionKey{"<field>.mode", "field's", "[min, max]", "required", "triangular: mode"},
    SectionKey{"<field>.alpha", "-", "[0.01, 1e4]", "required", "beta: shape alpha"},
    SectionKey{"<field>.beta", "-", "[0.01, 1e4]", "required", "beta: shape beta"},
    SectionKey{"<field>.shape", "-", "> 0", "required", "weibull: shape k"},
    SectionKey{"<field>.scale", "field's", "> 0", "required", "weibull: scale lambda"},
    SectionKey{"<field>.values", "field's", "the field's range (choice field: its names)",
               "required", "choice: the values"},
    SectionKey{"<field>.weights", "-", ">= 0, one per value", "equal",
               "choice: the values' weights (normalised)"},
};

}  // namespace

std::span<const SectionKey> section_keys() {
  // Built once (thread-safe static); `text` owns the strings the rows' string_views point into.
  static std::deque<std::string> text;
  static const std::vector<SectionKey> keys = [] {
    std::vector<SectionKey> rows(kSectionKeys.begin(), kSectionKeys.end());
    const OptimizeSpec defaults{};
    for (const OptimizeNumberKey& k : optimize_number_keys()) {
      const std::string path = "optimize." + std::string(k.key);
      for (SectionKey& row : rows) {
        if (row.path != path) continue;
        row.unit = k.unit;
        row.range = text.emplace_back(range_text(k.range));
        if (row.default_text.empty()) {
          row.default_text = text.emplace_back(
              k.int_member ? std::to_string(defaults.*k.int_member)
                           : exact_number_text(defaults.*k.double_member));
        }
      }
    }
    return rows;
  }();
  return keys;
}

}  // namespace h2vtol
