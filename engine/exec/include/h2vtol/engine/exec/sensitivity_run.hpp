#pragma once
// study.kind = "sensitivity": Sobol indices of the outputs of a base kind (sensitivity.base:
// reliability, design_space, transition) from the Saltelli design (engine/uq/sensitivity.hpp).
// N = study.samples base rows of a 2d-dimensional point of the study's sampler (Owen-scrambled
// Sobol by default): A = its first d coordinates, B = the last d, A_B^i = A with column i from B;
// the base kind's model at the N (d + 2) rows, every output's first-order (Saltelli 2010) and
// total (Jansen) indices with bootstrap 95 % intervals, also for the limit state and the failure
// indicator. A row's values depend only on (study, seed, base row, row kind): bit-identical at
// any thread count.
#include <cstdint>
#include <string>
#include <vector>

#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/study/study.hpp"
#include "h2vtol/engine/uq/sensitivity.hpp"

namespace h2vtol {

struct SensitivityOutput {
  std::string name;
  std::string unit;
  SobolIndices indices;  // indices.constant: the output did not vary (all indices 0)
};

struct SensitivityRunResult {
  StudyKind base = StudyKind::reliability;
  uint64_t base_samples = 0;  // N
  uint64_t evaluations = 0;   // N (d + 2)
  uint64_t seed = 0;
  int threads = 1;
  int resamples = 0;          // bootstrap resamples
  double seconds = 0.0;
  std::vector<std::string> inputs;        // the sampled fields, in the study's order
  std::vector<std::string> input_units;
  // Every output of the base kind (not the margins), then limit_state and failure (1 when the
  // sample did not succeed).
  std::vector<SensitivityOutput> outputs;
  // The A rows alone (N samples of the study's distributions): failures and P(failure).
  uint64_t failures_a = 0;
  double p_failure_a = 0.0;
  Interval p_failure_a_ci95{0, 1};  // Wilson (iid for monte_carlo; conservative for QMC rows)
};

// The most model evaluations times analysed outputs a run keeps in memory (8 bytes each).
inline constexpr uint64_t kMaxSensitivityValues = uint64_t{1} << 29;  // 4 GiB

// Runs a sensitivity study (options: samples = N, seed, threads; chunk ignored). Throws
// InputError for a study of another kind, or a design too large for memory (names the fields).
SensitivityRunResult run_sensitivity(const Study& study, const RunOptions& options);

}  // namespace h2vtol
