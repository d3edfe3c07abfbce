#include "merge_command.hpp"

#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "h2vtol/engine/io/inputs_file.hpp"
#include "h2vtol/engine/io/merge_file.hpp"
#include "h2vtol/engine/io/output_path.hpp"
#include "h2vtol/engine/report/run_report.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol::cli {

void add_merge_command(CLI::App& app, MergeCommand& c) {
  c.app = app.add_subcommand(
      "merge", "join the shards of one run (files of `h2vtol run --range`) into the results file "
               "one run of all samples writes, bit for bit (summary made again from the rows)");
  c.app->add_option("out", c.out, "the merged results file (HDF5)")->required();
  c.app->add_option("shards", c.shards, "the shard files, in any order")->required();
  c.app->add_flag("--force", c.force, "overwrite an existing OUT");
  c.app->add_flag("--json", c.json, "print the summary as one JSON object on stdout");
  c.app->add_option("--threads", c.threads, "threads (default: all cores)")->check(CLI::Range(1, 1024));
}

int run_merge_command(const MergeCommand& c) {
  check_output_path(c.out, c.force);
  const MergeResult m = merge_results(c.out, c.shards, c.threads);
  std::ostream& lines = c.json ? std::cerr : std::cout;
  if (c.json) {
    std::cout << run_summary_json(m.study, m.result, c.out);
  } else {
    std::cout << run_summary_text(m.study, m.result);
  }
  lines << "merged " << c.shards.size() << " shards (" << m.result.samples << " samples) into "
        << c.out << "\n";
  std::string message;
  if (!check_expectations(m.study, m.result, &message)) {
    std::cerr << c.out << ": " << message;
    return kExitExpectFailed;
  }
  return 0;
}

void parse_sample_range(const std::string& text, const Study& study, RunOptions& options) {
  const uint64_t samples = options.samples ? options.samples : static_cast<uint64_t>(study.run.samples);
  uint64_t first = 0, end = 0;
  parse_row_range(text, samples, study.source_path + " (samples = " + std::to_string(samples) + ")",
                  &first, &end);
  options.range_first = first;
  options.range_end = end;
}

}  // namespace h2vtol::cli
