#include "eval_command.hpp"

#include <cstdio>
#include <iostream>

#include "h2vtol/engine/exec/eval_points.hpp"
#include "h2vtol/engine/io/output_path.hpp"
#include "h2vtol/engine/io/points_file.hpp"
#include "h2vtol/engine/study/outputs.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol::cli {
namespace {

std::string result_csv(const EvalResult& r) {
  std::string out = "index,status,failure_modes";
  for (const OutputColumn& o : r.outputs) out += "," + o.name;
  out += "\n";
  char buf[32];
  for (uint64_t j = 0; j < r.points; ++j) {
    out += std::to_string(r.first_index + j) + "," + std::string(status_name(r.status[j])) + ",";
    bool first = true;
    for (int b = 0; b < kFailureBitCount; ++b) {
      if (r.failures[j] & (uint32_t{1} << b)) {
        out += (first ? "" : "|") + std::string(failure_bit_name(b));
        first = false;
      }
    }
    for (size_t k = 0; k < r.outputs.size(); ++k) {
      std::snprintf(buf, sizeof buf, ",%.17g", r.outputs_values[k * r.points + j]);
      out += buf;
    }
    out += "\n";
  }
  return out;
}

}  // namespace

void add_eval_command(CLI::App& app, EvalCommand& c) {
  c.app = app.add_subcommand(
      "eval", "the study's model at given points (CSV or a results file's inputs): outputs, "
              "status, failure modes and limit state per point, as CSV");
  c.app->add_option("study", c.study_path, "study file (TOML)")->required();
  c.app->add_option("--points", c.points,
                    "CSV with a header of the study's sampled fields (h2vtol eval STUDY --fields "
                    "lists them), or a results file of h2vtol run (its /inputs)");
  c.app->add_option("--first-index", c.first_index,
                    "point j is sample FIRST + j: its per-sample random streams (the transition's "
                    "turbulence) are that sample's (default 0)")
      ->check(CLI::Range(uint64_t{0}, (uint64_t{1} << 63) - 1));
  c.app->add_option("--out", c.out, "write the CSV to this file (atomically) instead of stdout");
  c.app->add_flag("--force", c.force, "overwrite an existing --out file");
  c.app->add_option("--threads", c.threads, "threads (default: all cores)")->check(CLI::Range(1, 1024));
  c.app->add_flag("--fields", c.fields, "print the CSV header the points need (one line) and stop");
  c.app->add_option("--set", c.sets, "override a field: --set path=value (repeatable)");
}

int run_eval_command(const EvalCommand& c) {
  std::vector<Override> overrides;
  for (const std::string& s : c.sets) overrides.push_back(parse_override(s));
  const Study study = load_study(c.study_path, overrides);
  const std::unique_ptr<SampleKernel> kernel = eval_kernel(study);  // sized once, used twice
  const std::vector<std::string> fields = point_fields(study, *kernel);
  if (c.fields) {
    PointColumns header;
    header.fields = fields;
    std::cout << points_csv(header);
    return 0;
  }
  if (c.points.empty()) throw InputError("eval needs --points FILE (or --fields to list the columns)");
  if (!c.out.empty()) check_output_path(c.out, c.force);
  const PointColumns points = read_points(c.points, fields);
  const EvalResult r = evaluate_points(*kernel, study, points, c.first_index, c.threads);
  const std::string csv = result_csv(r);
  if (c.out.empty()) {
    std::cout << csv;
  } else {
    write_text_file(c.out, csv);
  }
  std::fprintf(stderr, "h2vtol eval: %llu points in %.3f s (%.3g per s, %d threads)%s%s\n",
               static_cast<unsigned long long>(r.points), r.seconds,
               r.seconds > 0 ? static_cast<double>(r.points) / r.seconds : 0.0, r.threads,
               c.out.empty() ? "" : "; wrote ", c.out.c_str());
  return 0;
}

}  // namespace h2vtol::cli
