#pragma once
// `h2vtol merge OUT.h5 A.h5 B.h5 ...`: the shards of one run (files of `h2vtol run --range`)
// joined into the results file that one run of all samples writes, bit for bit (datasets and
// attributes, created_utc aside). The rows are copied in sample order and the summary is made
// again from them, block by block, by the run's own reduction (engine/exec/run.cpp, the path
// `run --resume` takes for the rows a file holds): so every statistic, the quantile sketches and
// /convergence included, is the one run's, without a second format for reduction state.
#include <string>
#include <vector>

#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol {

struct MergeResult {
  Study study;       // the shards' study (their study_toml)
  RunResult result;  // the run's statistics, as `run` reports them
};

// Checks that `shards` are the complete shards of one run covering its samples exactly once
// (same study_toml, seed, samples, sampler, chunk, row layout and h2vtol version; rows that
// neither overlap nor leave a gap; none written with --outputs, --failures-only or --float32,
// whose rows cannot give the summary back), then writes `out` (already checked by the caller:
// check_output_path). Throws InputError naming the files for anything else.
MergeResult merge_results(const std::string& out, const std::vector<std::string>& shards,
                          int threads);

}  // namespace h2vtol
