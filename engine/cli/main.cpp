// h2vtol command line: size, analyze, run, bench, inputs, analyze-run, eval, report, optimize, trim,
// stability, simulate, fields, audit.
#include <CLI/CLI.hpp>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>
#include <iostream>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/analyses.hpp"
#include "h2vtol/engine/evaluation/audit.hpp"
#include "h2vtol/engine/evaluation/design.hpp"
#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/exec/sensitivity_run.hpp"
#include "h2vtol/engine/io/h5file.hpp"
#include "h2vtol/engine/io/history_file.hpp"
#include "h2vtol/engine/io/inputs_file.hpp"
#include "h2vtol/engine/io/json.hpp"
#include "h2vtol/engine/study/overrides.hpp"
#include "h2vtol/engine/io/results_file.hpp"
#include "h2vtol/engine/io/sensitivity_file.hpp"
#include "h2vtol/engine/report/analysis_report.hpp"
#include "h2vtol/engine/report/audit_report.hpp"
#include "h2vtol/engine/report/flight_report.hpp"
#include "h2vtol/engine/report/format.hpp"
#include "h2vtol/engine/report/landing_report.hpp"
#include "h2vtol/engine/report/run_report.hpp"
#include "h2vtol/engine/report/sensitivity_report.hpp"
#include "h2vtol/engine/report/sizing_report.hpp"
#include "h2vtol/engine/study/fields.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/error.hpp"
#ifdef H2VTOL_WITH_MPI
#include "h2vtol/engine/mpi/session.hpp"
#endif
#include "h2vtol/engine/exec/distribution.hpp"
#include "analyze_run_command.hpp"
#include "eval_command.hpp"
#include "export_command.hpp"
#include "merge_command.hpp"
#include "optimize_command.hpp"
#include "cli_common.hpp"
#include "rare_event_command.hpp"
#include "report_command.hpp"

namespace {

// The exit codes: one table, cli_common.cpp's, printed by --help.
using h2vtol::cli::kExitCheckFailed;
using h2vtol::cli::kExitExpectFailed;
using h2vtol::cli::kExitInput;
using h2vtol::cli::kExitInternal;
using h2vtol::cli::kExitNotConverged;
using h2vtol::cli::kExitOutput;
using h2vtol::cli::kExitRankLost;

#ifdef H2VTOL_WITH_MPI
// The MPI ranks (engine/mpi) when a launcher started this process; inactive otherwise.
h2vtol::mpi::Session* g_mpi = nullptr;
#endif

// A Monte Carlo run's blocks spread over the MPI ranks (rank 0 sends them the job): the
// distribution for RunOptions, or null (one process).
h2vtol::BlockDistribution* distribute(const h2vtol::Study& study, const h2vtol::RunOptions& options) {
#ifdef H2VTOL_WITH_MPI
  if (g_mpi) return g_mpi->send_job(study, options);
#else
  (void)study;
  (void)options;
#endif
  return nullptr;
}

// A run that is not spread over the ranks: rank 0 runs it alone (the others end now).
void run_on_rank_0_alone(const h2vtol::Study& study) {
#ifdef H2VTOL_WITH_MPI
  if (g_mpi && g_mpi->active()) {
    std::cerr << "warning: " << study.source_path << ": a " << h2vtol::study_kind_name(study.run.kind)
              << " study (estimator " << h2vtol::estimator_name(study.run.estimator)
              << ") is not spread over MPI ranks: rank 0 runs it alone\n";
    g_mpi->send_no_job();
  }
#else
  (void)study;
#endif
}

std::vector<h2vtol::Override> overrides_of(const std::vector<std::string>& sets) {
  std::vector<h2vtol::Override> overrides;
  for (const std::string& s : sets) overrides.push_back(h2vtol::parse_override(s));
  return overrides;
}

// README "--set": a --set that fixes a field the file samples says what it did (stderr).
void print_override_notes(const std::string& path, const std::vector<std::string>& sets) {
  if (sets.empty()) return;
  const std::vector<h2vtol::Override> overrides = overrides_of(sets);
  h2vtol::Study file_study;
  try {
    file_study = h2vtol::load_study(path, {});
  } catch (const h2vtol::InputError&) {
    return;  // a file that only loads with its --set (they repair it): nothing it sampled to note
  }
  for (const std::string& n : h2vtol::override_notes(file_study, overrides)) {
    std::cerr << "note: " << n << "\n";
  }
}

int run_size(const std::string& path, const std::vector<std::string>& sets, bool json,
             const std::string& as_built_out, bool force) {
  std::vector<h2vtol::Override> overrides;
  for (const std::string& s : sets) overrides.push_back(h2vtol::parse_override(s));
  const h2vtol::Study study = h2vtol::load_study(path, overrides);
  if (!as_built_out.empty()) h2vtol::check_output_path(as_built_out, force);
  const h2vtol::SizedDesign design = h2vtol::size_study(study);
  std::cout << (json ? h2vtol::sizing_report_json(design) + "\n"
                     : h2vtol::sizing_report_text(design));
  if (design.result.status != h2vtol::SizingStatus::converged) return kExitNotConverged;
  if (!as_built_out.empty()) {
    h2vtol::write_text_file(as_built_out,
                    "# " + path + " as sized, described as built: `h2vtol analyze` flies it\n" +
                        h2vtol::study_to_toml(h2vtol::as_built_study(design)));
    if (!json) std::cout << "wrote " << as_built_out << "\n";
  }
  return design.checks.all_ok() ? 0 : kExitCheckFailed;
}

// h2vtol analyze: the aircraft as built flies the study's mission (models/analysis.hpp).
int run_analyze(const std::string& path, const std::vector<std::string>& sets, bool json) {
  const h2vtol::Study study = h2vtol::load_study(path, overrides_of(sets));
  const h2vtol::AsBuiltDesign d = h2vtol::analyze_as_built(study);
  std::cout << (json ? h2vtol::analysis_report_json(d) + "\n" : h2vtol::analysis_report_text(d));
  if (d.analysis.mission.status != h2vtol::MissionStatus::ok) return kExitNotConverged;
  return d.criteria.all_ok() ? 0 : kExitCheckFailed;
}

// SIGINT and SIGTERM during `run`: the first stops the run after the blocks in flight (the
// results file is left resumable), a second one ends the process at once (the file is still
// resumable from its last checkpoint).
std::atomic<bool> g_stop{false};
volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int sig) {
  if (g_stop.load()) {
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_stop_signal = sig;
  g_stop.store(true);
  static const char message[] =
      "\nh2vtol run: stopping after the blocks in flight (again to stop at once)\n";
  const ssize_t ignored = ::write(STDERR_FILENO, message, sizeof message - 1);
  (void)ignored;
}

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// An interrupted run: what was done and how to continue; exit 128 + the signal (130 SIGINT,
// 143 SIGTERM), as a shell reports a process ended by it.
int report_interrupted(const h2vtol::RunResult& result, const std::string& out_path) {
  std::fprintf(stderr, "h2vtol run: interrupted after %llu of %llu samples",
               static_cast<unsigned long long>(result.completed),
               static_cast<unsigned long long>(result.samples));
  if (result.trials > 0) {
    std::fprintf(stderr, " (p_success %.5f [%.5f, %.5f] over them)", result.p_success(),
                 result.p_success_ci95.lo, result.p_success_ci95.hi);
  }
  if (out_path.empty()) {
    std::fprintf(stderr, "; nothing written\n");
  } else {
    std::fprintf(stderr, "; %s keeps them: continue with `h2vtol run --resume %s`\n",
                 h2vtol::partial_path(out_path).c_str(), out_path.c_str());
  }
  return 128 + (g_stop_signal ? static_cast<int>(g_stop_signal) : SIGINT);
}

h2vtol::ProgressStyle progress_style(h2vtol::cli::ProgressChoice choice) {
  const h2vtol::cli::ProgressDisplay d = h2vtol::cli::progress_display(choice);
  if (!d.shown) return h2vtol::ProgressStyle::none;
  return d.terminal ? h2vtol::ProgressStyle::terminal : h2vtol::ProgressStyle::lines;
}

struct RunFlags {
  std::string resume;
  uint64_t samples = 0;
  std::string seed;          // --seed as given ("" : study.seed); cli::parse_seed reads it
  h2vtol::cli::ProgressChoice progress = h2vtol::cli::ProgressChoice::automatic;
  int threads = 0;
  uint64_t chunk = 4096;
  std::string out;
  bool force = false;
  bool compress = false;
  bool no_inputs = false;
  bool float32 = false;
  bool no_write = false;
  bool json = false;         // --json (sensitivity studies, rare-event estimators)
  std::string mc_only;       // flags given that only the Monte Carlo path takes
  double checkpoint_s = h2vtol::kDefaultCheckpointSeconds;
  // Row-storage flags given (--chunk, --compress, --no-inputs, --float32, --checkpoint): the
  // kinds that store no rows (sensitivity) refuse them.
  std::string row_flags_given;
  std::string range;         // --range START:END (a shard, h2vtol merge joins them)
  std::vector<std::string> outputs;  // --outputs a,b,c
  bool failures_only = false;
};

// study.kind = "sensitivity": the Sobol indices (exec/sensitivity_run.hpp) printed, or one JSON
// object with --json, and written to the sensitivity file (io/sensitivity_file.hpp).
int run_sensitivity_study(const h2vtol::Study& study, const h2vtol::RunOptions& options,
                          const RunFlags& flags) {
  if (!flags.row_flags_given.empty()) {
    throw h2vtol::InputError("run " + flags.row_flags_given + ": " + study.source_path +
                             " is a sensitivity study, whose file stores its indices, not rows");
  }
  std::string out_path;
  if (!flags.no_write) {
    out_path = flags.out.empty() ? "results/" + study.name + ".h5" : flags.out;
    h2vtol::check_output_path(out_path, flags.force);
  }
  const h2vtol::SensitivityRunResult result = h2vtol::run_sensitivity(study, options);
  if (!out_path.empty()) h2vtol::write_sensitivity_h5(out_path, study, result);
  if (flags.json) {
    std::cout << h2vtol::sensitivity_report_json(study, result, out_path);
  } else {
    std::cout << h2vtol::sensitivity_report_text(study, result);
    if (!out_path.empty()) std::cout << "wrote " << out_path << "\n";
  }
  return 0;
}

int finish_run(const std::string& path, const h2vtol::Study& study,
               const h2vtol::RunOptions& options, const h2vtol::RunResult& result,
               const std::string& out_path, bool json);

// h2vtol run --resume FILE: the interrupted run of FILE (or FILE = its ".partial") continues
// with the study, samples, seed and chunk stored in it; the finished file is bit-identical to
// an uninterrupted run's (datasets and summary).
int run_resume(const RunFlags& flags) {
  std::string out_path = flags.resume;
  const std::string suffix = h2vtol::partial_path("");
  if (out_path.size() > suffix.size() && out_path.ends_with(suffix)) {
    out_path.resize(out_path.size() - suffix.size());
  }
  h2vtol::check_output_path(out_path, flags.force);
  const std::unique_ptr<h2vtol::ResultsFile> file =
      h2vtol::ResultsFile::resume(out_path, flags.checkpoint_s);
  const h2vtol::PartialRun& p = file->partial();
  const h2vtol::Study study =
      h2vtol::parse_study(p.study_toml, h2vtol::partial_path(out_path) + " (its study_toml)");
  h2vtol::RunOptions options;
  options.samples = p.samples;
  options.has_seed = true;
  options.seed = p.seed;
  options.chunk = p.chunk;
  options.range_first = p.first_row;  // a shard (run --range) resumes as one
  options.range_end = p.end_row;
  options.threads = flags.threads;
  options.progress = progress_style(flags.progress);
  options.stop = &g_stop;
  std::fprintf(stderr, "h2vtol run: resuming %s at sample %llu of %llu\n", out_path.c_str(),
               static_cast<unsigned long long>(p.first_row + p.completed_rows),
               static_cast<unsigned long long>(p.samples));
  options.distribution = distribute(study, options);
  const h2vtol::RunResult result = h2vtol::run_study(study, options, file.get());
  return finish_run(h2vtol::partial_path(out_path), study, options, result, out_path, flags.json);
}

int run_run(const std::string& path, const std::vector<std::string>& sets, const RunFlags& flags) {
  install_stop_handlers();
  if (!flags.resume.empty()) {
    if (!path.empty()) {
      throw h2vtol::InputError("run --resume " + flags.resume +
                               " takes its study from the file; give no study file with it");
    }
    return run_resume(flags);
  }
  if (path.empty()) throw h2vtol::InputError("run needs a study file (or --resume FILE)");
  const uint64_t seed = flags.seed.empty() ? 0 : h2vtol::cli::parse_seed("--seed", flags.seed);
  const h2vtol::Study study = h2vtol::load_study(path, overrides_of(sets));
  for (const std::string& w : h2vtol::study_warnings(study)) std::cerr << "warning: " << w << "\n";
  print_override_notes(path, sets);
  h2vtol::RunOptions options;
  options.stop = &g_stop;
  options.samples = flags.samples;
  if (!flags.seed.empty()) {
    options.has_seed = true;
    options.seed = seed;
  }
  options.threads = flags.threads;
  options.chunk = flags.chunk;
  options.progress = progress_style(flags.progress);
  if (!flags.range.empty()) {
    h2vtol::cli::parse_sample_range(flags.range, study, options);
  }
  if (study.run.kind == h2vtol::StudyKind::sensitivity) {
    run_on_rank_0_alone(study);
    return run_sensitivity_study(study, options, flags);
  }
  if (study.run.estimator != h2vtol::Estimator::monte_carlo) {
    run_on_rank_0_alone(study);
    return h2vtol::cli::run_rare_event_command(
        path, study, options, {flags.out, flags.force, flags.no_write, flags.json, flags.mc_only});
  }
  std::string out_path;
  if (!flags.no_write) {
    out_path = flags.out.empty() ? "results/" + study.name + ".h5" : flags.out;
    h2vtol::check_output_path(out_path, flags.force);
    h2vtol::check_no_interrupted_run(out_path, flags.force);
  }
  const h2vtol::H5RowLayout layout{flags.compress, !flags.no_inputs, flags.float32};
  h2vtol::StoredRows rows;
  rows.outputs = flags.outputs;
  rows.failures_only = flags.failures_only;
  options.distribution = distribute(study, options);
  const h2vtol::RunResult result =
      h2vtol::run_study_to_file(study, options, out_path, layout, rows, flags.checkpoint_s);
  return finish_run(path, study, options, result, out_path, flags.json);
}

int finish_run(const std::string& path, const h2vtol::Study& study,
               const h2vtol::RunOptions& options, const h2vtol::RunResult& result,
               const std::string& out_path, bool json) {
  // A rank lost or in error (MPI): what was consumed is kept, resumable at any rank count.
  if (options.distribution && !options.distribution->failure().empty()) {
    std::fprintf(stderr, "error: %s\n", options.distribution->failure().c_str());
    report_interrupted(result, out_path);
    return kExitRankLost;
  }
  if (result.interrupted) return report_interrupted(result, out_path);
  // --json: stdout holds the one JSON object; every other line goes to stderr.
  std::ostream& lines = json ? std::cerr : std::cout;
  if (json) {
    std::cout << h2vtol::run_summary_json(study, result, out_path);
  } else {
    std::cout << h2vtol::run_summary_text(study, result);
  }
  if (result.shard()) {
    lines << "shard: samples " << result.first_row << " to " << result.end_row - 1 << " of "
          << result.samples << " (its summary is of these; h2vtol merge joins the shards)\n";
  }
  if (!out_path.empty()) lines << "wrote " << out_path << "\n";
  if (options.progress == h2vtol::ProgressStyle::none) {
    const uint64_t evaluated = result.end_row - result.resumed_from;
    std::fprintf(stderr, "h2vtol run: %llu samples in %.2f s (%.3g samples/s, ",
                 static_cast<unsigned long long>(evaluated), result.seconds,
                 result.seconds > 0 ? static_cast<double>(evaluated) / result.seconds : 0.0);
    if (result.processes > 1) {
      std::fprintf(stderr, "%d MPI ranks x %d threads)\n", result.processes, result.threads);
    } else {
      std::fprintf(stderr, "%d threads)\n", result.threads);
    }
  }
  std::string message;
  if (result.shard()) return 0;  // [expect] is of the whole run: checked by h2vtol merge
  if (!h2vtol::check_expectations(study, result, &message)) {
    std::cerr << path << ": " << message;
    return kExitExpectFailed;
  }
  if (study.expect.has_p_success_min || study.expect.has_p_success_max) {
    lines << "expectations of " << path << " hold\n";
  }
  return 0;
}

long peak_rss_kb() {
  struct rusage usage {};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

// Samples per second of the study: one thread and all threads, without and with the HDF5
// write (to a temporary file removed afterwards).
int run_bench(const std::string& path, const std::vector<std::string>& sets, uint64_t samples,
              int repeats, const h2vtol::H5RowLayout& layout) {
  const h2vtol::Study study = h2vtol::load_study(path, overrides_of(sets));
  const int all = static_cast<int>(std::thread::hardware_concurrency());
  const std::string tmp =
      (std::filesystem::temp_directory_path() / ("h2vtol_bench_" + std::to_string(getpid()) + ".h5"))
          .string();
  std::printf("h2vtol bench: %s (%s), %llu samples per run, median of %d runs%s%s%s\n",
              study.name.c_str(), h2vtol::study_kind_name(study.run.kind),
              static_cast<unsigned long long>(samples), repeats,
              layout.compress ? ", --compress" : "", layout.store_inputs ? "" : ", --no-inputs",
              layout.float32_outputs ? ", --float32" : "");
  std::printf("%-8s %-10s %14s %12s\n", "threads", "hdf5", "samples/s", "seconds");
  double single_write = 0.0;
  uintmax_t file_bytes = 0;
  for (const bool write : {false, true}) {
    for (const int threads : {1, all}) {
      std::vector<double> rates;
      for (int r = 0; r < repeats; ++r) {
        h2vtol::RunOptions options;
        options.samples = samples;
        options.threads = threads;
        std::filesystem::remove(tmp);
        const h2vtol::RunResult result =
            h2vtol::run_study_to_file(study, options, write ? tmp : std::string(), layout);
        rates.push_back(static_cast<double>(result.samples) / result.seconds);
        std::error_code ec;
        if (write) file_bytes = std::filesystem::file_size(tmp, ec);
      }
      std::filesystem::remove(tmp);
      std::sort(rates.begin(), rates.end());
      const double median = rates[rates.size() / 2];
      if (write && threads == 1) single_write = median;
      std::printf("%-8d %-10s %14.4g %12.3f\n", threads, write ? "write" : "none", median,
                  static_cast<double>(samples) / median);
      if (write && threads == all && threads > 1) {
        std::printf("speed-up %d threads / 1 thread (with write): %.2f\n", all, median / single_write);
      }
    }
  }
  std::printf("file: %.1f bytes per sample (%.1f MB)\n",
              static_cast<double>(file_bytes) / static_cast<double>(samples),
              static_cast<double>(file_bytes) / 1e6);
  std::printf("peak resident memory: %.1f MB\n", static_cast<double>(peak_rss_kb()) / 1024.0);
  return 0;
}

// h2vtol inputs FILE.h5: the inputs of rows of a results file (one written with --no-inputs, or
// any) drawn again from its study and seed, as CSV on stdout or an HDF5 file.
int run_inputs(const std::string& path, const std::string& range, const std::string& out,
               bool csv, bool force) {
  const h2vtol::StoredInputs inputs(path);
  uint64_t first = 0, end = inputs.samples();
  if (!range.empty()) h2vtol::parse_row_range(range, inputs.samples(), path, &first, &end);
  if (inputs.samples() == 0) throw h2vtol::InputError(path + ": has no rows");
  if (!out.empty()) {
    h2vtol::check_output_path(out, force);
    h2vtol::write_inputs_file(inputs, first, end, out);
    std::fprintf(stderr, "h2vtol inputs: rows %llu to %llu of %s written to %s\n",
                 static_cast<unsigned long long>(first), static_cast<unsigned long long>(end - 1),
                 path.c_str(), out.c_str());
    return 0;
  }
  (void)csv;  // the default
  h2vtol::write_inputs_csv(inputs, first, end, std::cout);
  return 0;
}

// h2vtol trim / stability / simulate: the sized design's 6-DOF model (seed 5, 6.2, 7, 11).
int run_trim(const std::string& path, const std::vector<std::string>& sets, bool json) {
  const h2vtol::FlightDesign d = h2vtol::size_for_flight(h2vtol::load_study(path, overrides_of(sets)));
  const h2vtol::TrimAnalysis trim = h2vtol::analyze_trim(d);
  std::cout << h2vtol::trim_report(d, trim, json);
  return trim.trimmed() ? 0 : kExitCheckFailed;
}

int run_stability(const std::string& path, const std::vector<std::string>& sets, bool json) {
  const h2vtol::FlightDesign d = h2vtol::size_for_flight(h2vtol::load_study(path, overrides_of(sets)));
  std::cout << h2vtol::stability_report(d, h2vtol::analyze_stability(d), json);
  return 0;
}

// simulate --fail-rotor: one motor failure in the flight (issue 16 item 4).
struct SimulateFailure {
  int rotor = 0;  // 0: none
  double time_s = 0.0;
  std::string from = "start";  // start | cruise | back
  double detection_delay_s = 0.0;
};

// The failure of `f` in the flight `t` flies, or InputError naming the flag and what it needs.
h2vtol::MotorFailure simulate_failure(const SimulateFailure& f, const h2vtol::TransitionParams& t) {
  using h2vtol::FailureReference;
  using h2vtol::TransitionPhase;
  h2vtol::MotorFailure m;
  m.rotor = f.rotor;
  m.time_s = f.time_s;
  m.detection_delay_s = f.detection_delay_s;
  if (f.from == "cruise") {
    if (t.phase == TransitionPhase::back) {
      throw h2vtol::InputError("simulate --fail-from cruise: the flight has no forward transition "
                               "(transition.phase = \"back\"); use start (the back flight's start)");
    }
    m.reference = FailureReference::cruise_reached;
  } else if (f.from == "back") {
    if (t.phase == TransitionPhase::forward) {
      throw h2vtol::InputError("simulate --fail-from back: the flight has no back-transition "
                               "(transition.phase = \"forward\"; set it to \"back\" or \"both\")");
    }
    m.reference = FailureReference::back_start;
  }
  // The ranges of motor_failure.hpp's MotorFailure, named by their flags.
  auto check = [](const char* flag, double v, const h2vtol::FieldRange& r) {
    if (!h2vtol::contains(r, v)) {
      throw h2vtol::InputError(std::string("simulate ") + flag + " " + h2vtol::format_printf("%g", v) +
                               ": allowed " + (r.min_open ? "(" : "[") + h2vtol::format_printf("%g", r.min) +
                               ", " + h2vtol::format_printf("%g", r.max) + (r.max_open ? ")" : "]") + " s");
    }
  };
  check("--fail-time", m.time_s, h2vtol::kFailureTimeRange_s);
  check("--detection-delay", m.detection_delay_s, h2vtol::kFailureDetectionDelayRange_s);
  return m;
}

int run_simulate(const std::string& path, const std::vector<std::string>& sets, bool json,
                 const std::string& out, bool force, int record_every, const SimulateFailure& failure) {
  const h2vtol::Study study = h2vtol::load_study(path, overrides_of(sets));
  if (!out.empty()) h2vtol::check_output_path(out, force);
  h2vtol::FlightDesign d = h2vtol::size_for_flight(study);
  h2vtol::TransitionHistory history;
  if (failure.rotor != 0) {  // the flight with the failure, its emergency landing and outcome
    d.transition.failure = simulate_failure(failure, d.transition);
    const h2vtol::FailureStudyParams& fp = study.flight.failure;
    const h2vtol::FailureFlight ff = h2vtol::simulate_failure_flight(
        d.model, d.transition,
        {fp.recovery_bank_deg * h2vtol::kDegToRad, fp.recovery_pitch_deg * h2vtol::kDegToRad},
        out.empty() ? nullptr : &history, std::max(1, record_every));
    if (!out.empty()) h2vtol::write_transition_history(out, d, ff.flight.forward, history, &ff.flight, &ff);
    std::cout << h2vtol::failure_report(d, ff, json);
    if (!out.empty() && !json) std::cout << "wrote " << out << "\n";
    return ff.outcome == h2vtol::FailureOutcome::lost ? kExitCheckFailed : 0;
  }
  if (d.transition.phase != h2vtol::TransitionPhase::forward) {  // issue 16 item 3
    const h2vtol::TransitionFlight f = h2vtol::simulate_transition_flight(
        d.model, d.transition, out.empty() ? nullptr : &history, std::max(1, record_every));
    if (!out.empty()) h2vtol::write_transition_history(out, d, f.forward, history, &f);
    std::cout << h2vtol::landing_report(d, f, json);
    if (!out.empty() && !json) std::cout << "wrote " << out << "\n";
    return f.success() ? 0 : kExitCheckFailed;
  }
  const h2vtol::TransitionResult r =
      h2vtol::simulate_design(d, out.empty() ? nullptr : &history, record_every);
  if (!out.empty()) h2vtol::write_transition_history(out, d, r, history);
  std::cout << h2vtol::transition_report(d, r, json);
  if (!out.empty() && !json) std::cout << "wrote " << out << "\n";
  return r.success() ? 0 : kExitCheckFailed;
}

// h2vtol fields [FILTER]: the field table, then the keys outside it (section_keys: [expect],
// [[correlation]], [optimize], distribution tables); FILTER keeps the paths that contain it.
int run_fields(bool json, const std::string& filter) {
  auto kept = [&](std::string_view path) { return path.find(filter) != std::string_view::npos; };
  const bool any =
      std::any_of(h2vtol::study_fields().begin(), h2vtol::study_fields().end(),
                  [&](const h2vtol::FieldSpec& f) { return kept(f.path); }) ||
      std::any_of(h2vtol::section_keys().begin(), h2vtol::section_keys().end(),
                  [&](const h2vtol::SectionKey& k) { return kept(k.path); });
  if (!any) {
    throw h2vtol::InputError("fields " + filter + ": no field or key path contains \"" + filter +
                             "\"; `h2vtol fields` lists them all");
  }
  if (json) {
    h2vtol::JsonWriter j;
    j.begin_array();
    for (const h2vtol::FieldSpec& f : h2vtol::study_fields()) {
      if (!kept(f.path)) continue;
      j.begin_object();
      j.field("path", f.path);
      j.field("unit", f.unit);
      j.field("range", f.range_text());
      j.field("default", f.default_string());
      j.field("meaning", f.meaning);
      j.field("kind", "field");
      j.end_object();
    }
    for (const h2vtol::SectionKey& k : h2vtol::section_keys()) {
      if (!kept(k.path)) continue;
      j.begin_object();
      j.field("path", k.path);
      j.field("unit", k.unit);
      j.field("range", k.range);
      j.field("default", k.default_text);
      j.field("meaning", k.meaning);
      j.field("kind", k.path.starts_with("<field>") ? "distribution" : "section");
      j.end_object();
    }
    j.end_array();
    std::cout << j.str() << "\n";
    return 0;
  }
  std::printf("%-44s %-8s %-26s %-20s %s\n", "field", "unit", "range", "default", "meaning");
  for (const h2vtol::FieldSpec& f : h2vtol::study_fields()) {
    if (!kept(f.path)) continue;
    std::string range = f.range_text();
    std::printf("%-44s %-8s %-26s %-20s %s\n", std::string(f.path).c_str(),
                std::string(f.unit).c_str(), range.c_str(), f.default_string().c_str(),
                std::string(f.meaning).c_str());
  }
  bool header = false;
  for (const h2vtol::SectionKey& k : h2vtol::section_keys()) {
    if (!kept(k.path)) continue;
    if (!header) {
      std::printf("\n%-44s %-8s %-26s %-20s %s\n",
                  "key of [expect], [[correlation]], [optimize], FIELD = { dist = ... }", "", "",
                  "", "");
      header = true;
    }
    std::printf("%-44s %-8s %-26s %-20s %s\n", std::string(k.path).c_str(),
                std::string(k.unit).c_str(), std::string(k.range).c_str(),
                std::string(k.default_text).c_str(), std::string(k.meaning).c_str());
  }
  return 0;
}

int run_audit(bool json) {
  const auto rows = h2vtol::seed_audit();
  std::cout << (json ? h2vtol::audit_json(rows) + "\n" : h2vtol::audit_text(rows));
  return 0;
}

}  // namespace

int cli_main(int argc, char** argv) {
  CLI::App app{"h2vtol: sizing and mission engine for hydrogen fuel cell VTOL UAVs", "h2vtol"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(H2VTOL_VERSION));
  app.footer(h2vtol::cli::exit_codes_text());

  std::string study_path;
  std::vector<std::string> sets;
  bool json = false;

  CLI::App* size = app.add_subcommand("size", "size the aircraft of a study file and fly its mission");
  size->add_option("study", study_path, "study file (TOML)")->required();
  size->add_option("--set", sets, "override a field: --set path=value (repeatable)");
  size->add_flag("--json", json, "print one JSON object");
  std::string as_built_out;
  bool size_force = false;
  size->add_option("--as-built", as_built_out,
                   "write the sized design as an aircraft as built (a study file for analyze)");
  size->add_flag("--force", size_force, "overwrite an existing --as-built file");

  CLI::App* analyze = app.add_subcommand(
      "analyze", "fly the aircraft as built ([as_built]): mission, endurance, range, payload-range");
  analyze->add_option("study", study_path, "study file (TOML)")->required();
  analyze->add_option("--set", sets, "override a field: --set path=value (repeatable)");
  analyze->add_flag("--json", json, "print one JSON object");

  RunFlags run_flags;
  CLI::App* run = app.add_subcommand("run", "run a Monte Carlo study and write its HDF5 results");
  run->add_option("study", study_path, "study file (TOML); not with --resume");
  CLI::Option* run_samples = run->add_option("--samples", run_flags.samples, "samples (default: study.samples)")
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 40));
  CLI::Option* run_seed = h2vtol::cli::add_seed_option(run, run_flags.seed, "seed (default: study.seed)");
  h2vtol::cli::add_progress_option(run, run_flags.progress);
  run->add_option("--threads", run_flags.threads, "threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  CLI::Option* run_chunk = run->add_option("--chunk", run_flags.chunk, "samples per block and HDF5 chunk (default 4096)")
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 24));
  CLI::Option* run_out = run->add_option("--out", run_flags.out, "results file (default results/<study.name>.h5)");
  run->add_flag("--force", run_flags.force,
                "overwrite an existing results file (or an interrupted run of it)");
  CLI::Option* run_compress = run->add_flag("--compress", run_flags.compress, "shuffle + deflate the datasets");
  CLI::Option* run_no_write = run->add_flag("--no-write", run_flags.no_write, "write no file (summary only)");
  CLI::Option* run_no_inputs = run->add_flag(
      "--no-inputs", run_flags.no_inputs,
      "store no input columns (`h2vtol inputs FILE` draws them again, bit for bit)");
  CLI::Option* run_float32 = run->add_flag(
      "--float32", run_flags.float32,
      "store the outputs as float32 (rounded; the summary is of the doubles)");
  CLI::Option* run_set = run->add_option("--set", sets, "override a field: --set path=value (repeatable)");
  run->add_option("--checkpoint", run_flags.checkpoint_s,
                  "seconds between checkpoints of the results file at most, besides one per "
                  "65536 rows (default 10; 0: after every block)")
      ->check(CLI::Range(0.0, 86400.0));
  run->add_option("--resume", run_flags.resume,
                  "continue the run interrupted (SIGINT, SIGTERM, killed) while writing FILE, "
                  "from FILE.partial; its study, samples, seed and chunk are in it")
      ->excludes(run_samples, run_seed, run_chunk, run_out, run_compress, run_no_write, run_set,
                 run_no_inputs, run_float32);
  CLI::Option* run_range = run->add_option(
      "--range", run_flags.range,
      "only the samples START:END (END excluded) of the study's samples: a shard, joined by "
      "`h2vtol merge` into the file of one run");
  CLI::Option* run_outputs = run->add_option(
      "--outputs", run_flags.outputs,
      "store only these /outputs columns (comma-separated; the summary still covers every output)")
      ->delimiter(',');
  CLI::Option* run_failures_only = run->add_flag(
      "--failures-only", run_flags.failures_only,
      "store only the rows of samples that did not succeed, with /index (their sample indices); "
      "the summary is of every sample");
  run_range->excludes(run_no_write);
  run_outputs->excludes(run_no_write);
  run_failures_only->excludes(run_no_write);
  run->get_option("--resume")->excludes(run_range, run_outputs, run_failures_only);
#ifdef H2VTOL_WITH_MPI
  double mpi_timeout_s = h2vtol::mpi::kDefaultTimeout_s;
  run->add_option("--mpi-timeout", mpi_timeout_s,
                  "under mpirun: seconds without a word from a rank before the run is given up "
                  "(exit 8, FILE.partial resumable; default 60)")
      ->check(CLI::Range(0.5, 86400.0));
#endif
  run->add_flag("--json", run_flags.json,
                "print the summary as one JSON object on stdout (other lines go to stderr); layouts in results/README.md");

  uint64_t bench_samples = 2000000;
  int bench_repeats = 3;
  CLI::App* bench = app.add_subcommand("bench", "samples per second of a study, 1 and all threads, with and without HDF5");
  bench->add_option("study", study_path, "study file (TOML)")->required();
  bench->add_option("--samples", bench_samples, "samples per run (default 2 000 000)")
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 40));
  bench->add_option("--repeats", bench_repeats, "runs per configuration; the median is shown")
      ->check(CLI::Range(1, 100));
  bench->add_option("--set", sets, "override a field: --set path=value (repeatable)");
  h2vtol::H5RowLayout bench_layout;
  bool bench_no_inputs = false;
  bench->add_flag("--compress", bench_layout.compress, "the file as run --compress writes it");
  bench->add_flag("--no-inputs", bench_no_inputs, "the file as run --no-inputs writes it");
  bench->add_flag("--float32", bench_layout.float32_outputs, "the file as run --float32 writes it");

  std::string inputs_file, inputs_range, inputs_out;
  bool inputs_csv = false, inputs_force = false;
  CLI::App* inputs = app.add_subcommand(
      "inputs", "the sampled inputs of a results file's rows, drawn again from its study and seed");
  inputs->add_option("file", inputs_file, "results file of h2vtol run (HDF5)")->required();
  inputs->add_option("--range", inputs_range, "rows START:END (END excluded; default all)");
  CLI::Option* inputs_out_opt =
      inputs->add_option("--out", inputs_out, "write an HDF5 file (/index, /inputs/<field>)");
  inputs->add_flag("--csv", inputs_csv, "print CSV on stdout (the default)")->excludes(inputs_out_opt);
  inputs->add_flag("--force", inputs_force, "overwrite an existing --out file");

  h2vtol::cli::AnalyzeRunCommand analyze_run;
  h2vtol::cli::add_analyze_run_command(app, analyze_run);
  h2vtol::cli::EvalCommand eval;
  h2vtol::cli::add_eval_command(app, eval);
  h2vtol::cli::MergeCommand merge;
  h2vtol::cli::add_merge_command(app, merge);
  h2vtol::cli::ExportCommand export_rows;
  h2vtol::cli::add_export_command(app, export_rows);
  h2vtol::cli::ReportCommand report;
  h2vtol::cli::add_report_command(app, report);

  h2vtol::cli::OptimizeCommand optimize;
  h2vtol::cli::add_optimize_command(app, optimize);

  CLI::App* trim = app.add_subcommand("trim", "hover, cruise and transition-corridor trims of the sized design");
  trim->add_option("study", study_path, "study file (TOML)")->required();
  trim->add_option("--set", sets, "override a field: --set path=value (repeatable)");
  trim->add_flag("--json", json, "print one JSON object");

  CLI::App* stability = app.add_subcommand("stability", "eigenvalues, derivatives, control authority, motor out");
  stability->add_option("study", study_path, "study file (TOML)")->required();
  stability->add_option("--set", sets, "override a field: --set path=value (repeatable)");
  stability->add_flag("--json", json, "print one JSON object");

  std::string sim_out;
  bool sim_force = false;
  int sim_every = 10;
  CLI::App* simulate = app.add_subcommand("simulate", "fly the 6-DOF hover-to-cruise transition");
  simulate->add_option("study", study_path, "study file (TOML)")->required();
  simulate->add_option("--out", sim_out, "time history file (HDF5); none when not given");
  simulate->add_flag("--force", sim_force, "overwrite an existing file");
  simulate->add_option("--every", sim_every, "record every N-th step (default 10)")->check(CLI::Range(1, 1000000));
  simulate->add_option("--set", sets, "override a field: --set path=value (repeatable)");
  simulate->add_flag("--json", json, "print one JSON object");
  SimulateFailure sim_failure;
  simulate->add_option("--fail-rotor", sim_failure.rotor,
                       "fail this motor (1-5) in the flight; prints the outcome (continued, landed, "
                       "lost: exit 4) and flies the emergency landing where one is needed")
      ->check(CLI::Range(1, 5));
  simulate->add_option("--fail-time", sim_failure.time_s, "s after --fail-from (default 0; 0 to 600)");
  simulate->add_option("--fail-from", sim_failure.from,
                       "start (the flight's; default), cruise (cruise reached) or back (the back "
                       "flight's start: phase back or both)")
      ->check(CLI::IsMember({"start", "cruise", "back"}));
  simulate->add_option("--detection-delay", sim_failure.detection_delay_s,
                       "s before the controller knows of the failure (default 0; 0 to 10)");

  std::string fields_filter;
  CLI::App* fields = app.add_subcommand(
      "fields", "print the table of study fields and the keys of [expect], [[correlation]], "
                "[optimize] and distribution tables");
  fields->add_option("filter", fields_filter, "only the paths that contain this text (e.g. wind)");
  fields->add_flag("--json", json, "print JSON");

  CLI::App* audit = app.add_subcommand("audit", "recompute the seed's section 13 numbers");
  audit->add_flag("--json", json, "print JSON rows");

#ifdef H2VTOL_WITH_MPI
  // The ranks other than 0 print nothing: rank 0 speaks for the job.
  const bool mpi_worker = g_mpi && g_mpi->worker();
#else
  const bool mpi_worker = false;
#endif
  // Bare `h2vtol`: the help (commands, exit codes), exit 0.
  if (argc == 1) {
    if (mpi_worker) return 0;
    std::cout << app.help();
    return 0;
  }
  // An unknown command is named (CLI11 alone would only say that a subcommand is required).
  if (argc > 1 && argv[1][0] != '-') {
    std::string names;
    bool known = false;
    for (const CLI::App* s : app.get_subcommands([](CLI::App*) { return true; })) {
      names += (names.empty() ? "" : ", ") + s->get_name();
      known = known || s->get_name() == argv[1];
    }
    if (!known) {
      if (mpi_worker) return kExitInput;
      std::cerr << "error: unknown command '" << argv[1] << "' (commands: " << names
                << "; h2vtol --help)\n";
      return kExitInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (mpi_worker) return e.get_exit_code() == 0 ? 0 : kExitInput;
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitInput;
  }

#ifdef H2VTOL_WITH_MPI
  if (g_mpi) g_mpi->set_timeout(mpi_timeout_s);
  // A worker rank computes the blocks of rank 0's run; any other command is rank 0's alone.
  if (mpi_worker) return *run ? g_mpi->serve(run_flags.threads) : 0;
#endif
  try {
    if (*size) return run_size(study_path, sets, json, as_built_out, size_force);
    if (*analyze) return run_analyze(study_path, sets, json);
    if (*run) {
      for (const CLI::Option* o : {run_chunk, run_compress, run_no_inputs, run_float32, run_range,
                                   run_outputs, run_failures_only}) {
        if (o->count() > 0) run_flags.row_flags_given += (run_flags.row_flags_given.empty() ? "" : " ") + o->get_name();
      }
      for (const CLI::Option* o : {run_samples, run_chunk, run_compress, run_no_inputs, run_float32,
                                   run_range, run_outputs, run_failures_only}) {
        if (o->count() > 0) run_flags.mc_only += (run_flags.mc_only.empty() ? "" : ", ") + o->get_name();
      }
      return run_run(study_path, sets, run_flags);
    }
    if (*bench) {
      bench_layout.store_inputs = !bench_no_inputs;
      return run_bench(study_path, sets, bench_samples, bench_repeats, bench_layout);
    }
    if (*inputs) return run_inputs(inputs_file, inputs_range, inputs_out, inputs_csv, inputs_force);
    if (*analyze_run.app) return h2vtol::cli::run_analyze_run_command(analyze_run);
    if (*eval.app) return h2vtol::cli::run_eval_command(eval);
    if (*merge.app) return h2vtol::cli::run_merge_command(merge);
    if (*export_rows.app) return h2vtol::cli::run_export_command(export_rows);
    if (*report.app) return h2vtol::cli::run_report_command(report);
    if (*optimize.app) return h2vtol::cli::run_optimize_command(optimize);
    if (*trim) return run_trim(study_path, sets, json);
    if (*stability) return run_stability(study_path, sets, json);
    if (*simulate) return run_simulate(study_path, sets, json, sim_out, sim_force, sim_every, sim_failure);
    if (*fields) return run_fields(json, fields_filter);
    if (*audit) return run_audit(json);
  } catch (const h2vtol::DesignNotSized& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitNotConverged;
  } catch (const h2vtol::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitInput;
  } catch (const h2vtol::OutputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitOutput;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return kExitInternal;
  }
  return kExitInternal;
}

int main(int argc, char** argv) {
#ifdef H2VTOL_WITH_MPI
  // MPI_Init only when a launcher started this process (engine/mpi/session.hpp).
  h2vtol::mpi::Session mpi(&argc, &argv);
  g_mpi = &mpi;
  return mpi.end(cli_main(argc, argv));
#else
  return cli_main(argc, argv);
#endif
}
