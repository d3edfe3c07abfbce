#pragma once
// h2vtol optimize: robust design optimisation of a study's [optimize] section.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "cli_common.hpp"

namespace h2vtol::cli {

struct OptimizeCommand {
  CLI::App* app = nullptr;  // the subcommand
  std::string study_path;
  std::vector<std::string> sets;
  uint64_t samples = 0;      // inner samples (0: optimize.inner_samples)
  std::string seed;          // common random numbers' seed ("": optimize.seed / study.seed)
  ProgressChoice progress = ProgressChoice::automatic;
  int threads = 0;
  int max_evaluations = 0;
  uint64_t check_samples = 0;
  int check_seeds = 0;       // 0: optimize.check_seeds
  std::string out;
  bool force = false;
  bool no_write = false;
  bool quiet = false;
  bool json = false;         // --json: the summary as one JSON object
};

// Registers the subcommand and its options on `app`.
void add_optimize_command(CLI::App& app, OptimizeCommand& command);

// Runs it: 0 a feasible design was found, 3 none is feasible within the bounds (the least
// infeasible design is reported and written), 7 the design is feasible in-sample but the
// out-of-sample check missed the target (pooled Wilson upper bound below it). Throws h2vtol::InputError for bad input (exit 2).
int run_optimize_command(const OptimizeCommand& command);

}  // namespace h2vtol::cli
