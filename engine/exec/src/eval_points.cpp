#include "h2vtol/engine/exec/eval_points.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>

#include "h2vtol/engine/exec/sample_loop.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {

std::unique_ptr<SampleKernel> eval_kernel(const Study& study) {
  const StudyKind kind = study.run.kind;
  if (kind != StudyKind::reliability && kind != StudyKind::design_space &&
      kind != StudyKind::transition && kind != StudyKind::nested) {
    throw InputError(study.source_path + ": study.kind = \"" + study_kind_name(kind) +
                     "\": eval evaluates the points of a reliability, design_space, transition or "
                     "nested study (a sensitivity study: of its [sensitivity] base kind)");
  }
  return make_kernel(study, static_cast<uint64_t>(study.run.samples), static_cast<uint64_t>(study.run.seed));
}

std::vector<std::string> point_fields(const Study& study, const SampleKernel& kernel) {
  std::vector<std::string> out;
  for (const int f : kernel.input_fields()) out.push_back(study.sampled[static_cast<size_t>(f)].path);
  return out;
}

EvalResult evaluate_points(const SampleKernel& kernel, const Study& study, const PointColumns& points,
                           uint64_t first_index, int threads) {
  const uint64_t n = points.points;
  if (first_index > (uint64_t{1} << 63) || n > (uint64_t{1} << 63) - first_index) {
    throw InputError("eval --first-index " + std::to_string(first_index) + " with " +
                     std::to_string(n) + " points: the sample indices must stay below 2^63");
  }
  const auto start = std::chrono::steady_clock::now();
  EvalResult r;
  r.fields = point_fields(study, kernel);
  if (r.fields != points.fields) {
    throw std::logic_error("evaluate_points: the points' fields are not the kernel's");
  }
  r.outputs = kernel.outputs();
  r.points = n;
  r.first_index = first_index;
  const size_t n_out = r.outputs.size();
  r.outputs_values.assign(n_out * n, 0.0);
  r.status.assign(n, 0);
  r.failures.assign(n, 0);
  const SampleLoop loop(threads);
  r.threads = loop.threads();
  const uint64_t blocks = (n + kEvalBlock - 1) / kEvalBlock;
  loop.execute([&] {
    tbb::parallel_for(tbb::blocked_range<uint64_t>(0, blocks, 1), [&](const tbb::blocked_range<uint64_t>& br) {
      for (uint64_t b = br.begin(); b != br.end(); ++b) {
        const uint64_t first = b * kEvalBlock;
        const uint64_t nb = std::min<uint64_t>(kEvalBlock, n - first);
        kernel.evaluate_values(first_index + first, nb, points.values.data() + first, n,
                                r.outputs_values.data() + first, r.status.data() + first,
                                r.failures.data() + first);
      }
    });
  });
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace h2vtol
