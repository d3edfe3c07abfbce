#pragma once
// h2vtol eval STUDY.toml --points FILE: the study's model at given points (engine/exec/eval_points.hpp).
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace h2vtol::cli {

struct EvalCommand {
  CLI::App* app = nullptr;  // the subcommand
  std::string study_path;
  std::string points;
  std::string out;           // "": stdout
  uint64_t first_index = 0;  // point j is sample first_index + j (the transition's turbulence)
  int threads = 0;
  bool force = false;
  bool fields = false;       // --fields: print the columns the points need, and stop
  std::vector<std::string> sets;
};

void add_eval_command(CLI::App& app, EvalCommand& command);

// Prints (or writes to --out, atomically) one CSV line per point: index, status, failure_modes
// ("|"-separated names), every output of the kind (the limit state and margins included), each
// number with %.17g. 0 when every point was evaluated (a point out of a field's range is a row
// with status input_out_of_range, not an error); InputError (exit 2) for a bad study, points
// file or flag; OutputError (exit 6) when --out cannot be written.
int run_eval_command(const EvalCommand& command);

}  // namespace h2vtol::cli
