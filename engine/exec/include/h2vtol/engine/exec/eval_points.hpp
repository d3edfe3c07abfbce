#pragma once
// `h2vtol eval`: the study's model at points given by the caller instead of drawn, so that an
// external tool (OpenTURNS, SALib, Dakota, a script) can drive it at full speed: the outputs,
// status and failure modes of each point, the limit state among the outputs.
//
// A point is one value per sampled field the study's kind draws (SampleKernel::input_fields(),
// the columns a results file stores under /inputs; a choice field: its index). Point j is
// evaluated as sample first_index + j (SampleKernel::evaluate_values): its per-sample random
// streams (the transition's turbulence) are those of that sample, so the points of a finished
// run, given with first_index 0, reproduce its rows bit for bit. Blocks of kEvalBlock points run
// in parallel with TBB, each into its own slots: the result does not depend on the thread count.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "h2vtol/engine/evaluation/kernels.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol {

inline constexpr uint64_t kEvalBlock = 256;

struct PointColumns {
  std::vector<std::string> fields;  // the kernel's input field paths, in its order
  uint64_t points = 0;
  std::vector<double> values;       // values[k * points + j]: field k of point j
};

struct EvalResult {
  std::vector<std::string> fields;  // as PointColumns
  std::vector<OutputColumn> outputs;
  uint64_t points = 0;
  uint64_t first_index = 0;
  std::vector<double> outputs_values;  // [k * points + j]
  std::vector<uint8_t> status;         // SampleStatus of point j
  std::vector<uint32_t> failures;      // failure bits of point j
  int threads = 1;
  double seconds = 0.0;
};

// The kernel eval runs: the one a run of study.samples from study.seed builds (its sampler is
// not used: the points are given). Throws InputError for a study that cannot run (as run) and
// for a kind other than reliability, design_space, transition and nested.
std::unique_ptr<SampleKernel> eval_kernel(const Study& study);
// The sampled-field paths its points must give (the kernel's input_fields(), in order).
std::vector<std::string> point_fields(const Study& study, const SampleKernel& kernel);

// Evaluates the points with eval_kernel(study)'s kernel (points.fields must equal point_fields).
// Throws InputError for a first_index + points past 2^63.
EvalResult evaluate_points(const SampleKernel& kernel, const Study& study, const PointColumns& points,
                           uint64_t first_index, int threads);

}  // namespace h2vtol
