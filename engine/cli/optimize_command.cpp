#include "optimize_command.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <map>

#include "h2vtol/engine/io/h5file.hpp"
#include "h2vtol/engine/io/optimize_file.hpp"
#include "h2vtol/engine/report/optimize_report.hpp"
#include "h2vtol/engine/exec/optimize.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol::cli {
namespace {

constexpr int kExitNoFeasibleDesign = kExitNotConverged;
// The out-of-sample check missed the target: the pooled Wilson upper bound of the check seeds
// lies below it (cli_common.cpp's exit codes). No feasible design (3) takes precedence.

}  // namespace

void add_optimize_command(CLI::App& app, OptimizeCommand& c) {
  c.app = app.add_subcommand(
      "optimize", "robust design optimisation (NLopt) of a study's [optimize] section");
  c.app->add_option("study", c.study_path, "study file (TOML) with an [optimize] section")->required();
  c.app->add_option("--samples", c.samples, "inner samples per evaluation (default: optimize.inner_samples)")
      ->check(CLI::Range(uint64_t{1}, uint64_t{10000000}));
  add_seed_option(c.app, c.seed,
                  "seed of the common random numbers (default: optimize.seed, else study.seed)");
  c.app->add_option("--threads", c.threads, "threads (default: all cores)")->check(CLI::Range(1, 1024));
  c.app->add_option("--max-evaluations", c.max_evaluations, "evaluation budget (default: optimize.max_evaluations)")
      ->check(CLI::Range(1, 1000000));
  c.app->add_option("--check-samples", c.check_samples,
                    "samples of the out-of-sample check (default: optimize.check_samples)")
      ->check(CLI::Range(uint64_t{1}, uint64_t{10000000}));
  c.app->add_option("--check-seeds", c.check_seeds,
                    "independent seeds of the out-of-sample check (default: optimize.check_seeds)")
      ->check(CLI::Range(kCheckSeedsMin, kCheckSeedsMax));
  c.app->add_option("--out", c.out, "results file (default results/<study.name>_optimize.h5)");
  c.app->add_flag("--force", c.force, "overwrite an existing results file");
  c.app->add_flag("--no-write", c.no_write, "write no file (report only)");
  CLI::Option* quiet = c.app->add_flag("--quiet", c.quiet, "no progress line per evaluation (--progress never)");
  c.app
      ->add_option("--progress", c.progress,
                   "a progress line per evaluation on stderr: auto and always (the default: the "
                   "lines are whole lines, for a terminal or a file alike), never (--quiet)")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, ProgressChoice>{{"auto", ProgressChoice::automatic},
                                                {"always", ProgressChoice::always},
                                                {"never", ProgressChoice::never}},
          CLI::ignore_case))
      ->excludes(quiet);
  c.app->add_flag("--json", c.json,
                  "print the summary as one JSON object on stdout (other lines go to stderr); "
                  "layout in results/README.md");
  c.app->add_option("--set", c.sets, "override a field: --set path=value (repeatable)");
}

int run_optimize_command(const OptimizeCommand& c) {
  OptimizeOptions options;
  if (!c.seed.empty()) {  // the flags first, before the study is read
    options.has_seed = true;
    options.seed = parse_seed("--seed", c.seed);
  }
  std::vector<Override> overrides;
  for (const std::string& s : c.sets) overrides.push_back(parse_override(s));
  const Study study = load_study(c.study_path, overrides);
  if (!study.optimize.present) {
    throw InputError(c.study_path + ": has no [optimize] section (design variables, objective, "
                     "constraints); see studies/robust_design.toml");
  }
  std::string out_path;
  if (!c.no_write) {
    out_path = c.out.empty() ? "results/" + study.name + "_optimize.h5" : c.out;
    check_output_path(out_path, c.force);
  }
  options.inner_samples = c.samples;
  options.threads = c.threads;
  options.max_evaluations = c.max_evaluations;
  options.check_samples = c.check_samples;
  options.check_seeds = c.check_seeds;
  if (!c.quiet && c.progress != ProgressChoice::never) {
    options.on_evaluation = [&study](const Evaluation& e) {
      std::fputs(optimize_evaluation_line(study, e).c_str(), stderr);
      std::fflush(stderr);
    };
  }
  const OptimizeResult result = optimize_study(study, options);
  if (c.json) {
    std::cout << optimize_summary_json(study, result, out_path);
  } else {
    std::cout << optimize_summary_text(study, result);
  }
  if (!out_path.empty()) {
    write_optimize_h5(out_path, study, result);
    (c.json ? std::cerr : std::cout) << "wrote " << out_path << "\n";
  }
  if (!result.feasible) {
    std::cerr << c.study_path << ": " << result.message << "\n";
    return kExitNoFeasibleDesign;
  }
  if (result.has_check && result.check_verdict == CheckVerdict::missed) {
    std::cerr << c.study_path << ": the out-of-sample check missed the target: pooled P(success) "
              << "Wilson 95 % interval [" << exact_number_text(result.check_wilson.lo) << ", "
              << exact_number_text(result.check_wilson.hi) << "] lies below p_success min = "
              << exact_number_text(p_success_target(study.optimize)) << "\n";
    return kExitCheckMissed;
  }
  return 0;
}

}  // namespace h2vtol::cli
