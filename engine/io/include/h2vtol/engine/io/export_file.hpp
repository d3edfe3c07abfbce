#pragma once
// `h2vtol export FILE.h5 --csv`: a results file's rows as CSV, streamed (a bounded number of rows
// in memory, whatever the file's size): "index,<inputs>,<outputs>,status,failure_modes", every
// number with 17 significant digits (it reads back to the same double), the status by name and
// the failure modes as "|"-separated names. The inputs of a `run --no-inputs` file are drawn
// again as `h2vtol inputs` draws them; index is the sample index (a shard: first_row + row;
// --failures-only: /index).
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace h2vtol {

// The columns FILE's CSV has, in order.
std::vector<std::string> export_columns(const std::string& path);

// Writes the CSV of `path` to `out`: every column, or `columns` (in that order; an unknown name
// is an InputError listing the file's columns). Returns the rows written. OutputError when `out`
// fails (a full disk, a closed pipe).
uint64_t export_csv(const std::string& path, const std::vector<std::string>& columns,
                    std::ostream& out);

// The same into the file `out_path`, atomically (lock, "<out>.partial", durable rename).
uint64_t export_csv_file(const std::string& path, const std::vector<std::string>& columns,
                         const std::string& out_path);

}  // namespace h2vtol
