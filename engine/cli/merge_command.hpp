#pragma once
// h2vtol merge OUT.h5 A.h5 B.h5 ...: the shards of one run (run --range) joined into the file
// one run of all samples writes (engine/io/merge_file.hpp); and run --range's parsing.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol::cli {

struct MergeCommand {
  CLI::App* app = nullptr;  // the subcommand
  std::string out;
  std::vector<std::string> shards;
  bool force = false;
  bool json = false;
  int threads = 0;
};

void add_merge_command(CLI::App& app, MergeCommand& command);

// Writes OUT and prints the run's summary (as `run` does, --json: one JSON object). 0, or the
// exit code of the run's [expect] (5) when it does not hold; InputError (exit 2) naming the
// files for shards that are not one run's, overlap, leave samples out or are incomplete.
int run_merge_command(const MergeCommand& command);

// run --range START:END against the study's samples (options.samples or study.samples): sets
// options.range_first, range_end. InputError naming --range and the allowed values.
void parse_sample_range(const std::string& text, const Study& study, RunOptions& options);

}  // namespace h2vtol::cli
