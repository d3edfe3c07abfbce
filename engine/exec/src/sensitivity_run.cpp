#include "h2vtol/engine/exec/sensitivity_run.hpp"

#include <algorithm>
#include <chrono>
#include <memory>

#include "h2vtol/engine/evaluation/kernels.hpp"
#include "h2vtol/engine/evaluation/study_sampler.hpp"
#include "h2vtol/engine/exec/sample_loop.hpp"
#include "h2vtol/engine/study/fields.hpp"
#include "h2vtol/engine/uq/sampler.hpp"
#include "h2vtol/engine/uq/statistics.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {

SensitivityRunResult run_sensitivity(const Study& study, const RunOptions& options) {
  if (study.run.kind != StudyKind::sensitivity) {
    throw InputError(study.source_path + ": run_sensitivity needs study.kind = \"sensitivity\"");
  }
  const auto start = std::chrono::steady_clock::now();
  SensitivityRunResult r;
  r.base = model_kind(study.run);
  r.base_samples = options.samples ? options.samples : static_cast<uint64_t>(study.run.samples);
  r.seed = options.has_seed ? options.seed : static_cast<uint64_t>(study.run.seed);
  r.resamples = study.run.sensitivity.bootstrap;
  const uint64_t n = r.base_samples;
  if (n < 2) throw InputError("study.samples", study.source_path + ": study.samples = " +
                              std::to_string(n) + ": a sensitivity study needs at least 2 base rows");

  // The base kind's model (the kernels keep a reference to the study: `base` outlives them).
  Study base = study;
  base.run.kind = r.base;
  const std::unique_ptr<SampleKernel> kernel = make_kernel(base, n, r.seed);
  const std::vector<int>& fields = kernel->input_fields();
  const int d = static_cast<int>(fields.size());
  for (int f : fields) {
    const SampledField& sf = study.sampled[static_cast<size_t>(f)];
    r.inputs.push_back(sf.path);
    r.input_units.push_back(sf.field ? std::string(sf.field->unit) : std::string("-"));
  }
  const StudySampler values_of(base, fields, n, r.seed);
  // The Saltelli design's points: one 2d-dimensional point per base row, one replicate.
  const Sampler sampler(study.run.sampler, r.seed, n, 2 * d, 1);

  // The analysed columns: the base kind's outputs before the limit state, the limit state, and
  // the failure indicator (the margins are not analysed).
  const std::vector<OutputColumn>& columns = kernel->outputs();
  int limit_column = -1;
  for (size_t k = 0; k < columns.size(); ++k) {
    if (columns[k].name == "limit_state") limit_column = static_cast<int>(k);
  }
  const int analysed_outputs = limit_column + 1;  // outputs, then the limit state
  const int analysed = analysed_outputs + 1;     // + failure
  const uint64_t rows_per_base = static_cast<uint64_t>(d) + 2;
  const uint64_t evaluations = n * rows_per_base;
  r.evaluations = evaluations;
  if (evaluations > kMaxSensitivityValues / static_cast<uint64_t>(analysed)) {
    throw InputError("study.samples",
                     study.source_path + ": study.samples = " + std::to_string(n) + " with " +
                         std::to_string(d) + " sampled fields is " + std::to_string(evaluations) +
                         " evaluations of " + std::to_string(analysed) +
                         " columns, more than this run keeps in memory (" +
                         std::to_string(kMaxSensitivityValues) + " values); lower study.samples");
  }
  // y[c][t * n + j]: column c of row kind t (0 = A, 1 = B, 2 + i = A_B^i) of base row j.
  std::vector<std::vector<double>> y(static_cast<size_t>(analysed),
                                     std::vector<double>(evaluations));

  constexpr uint64_t kBlock = 256;  // base rows per block
  struct Slot {
    std::vector<double> u, point, values, outputs;
    std::vector<uint8_t> status;
    std::vector<uint32_t> failures;
  };
  const SampleLoop loop(options.threads);
  r.threads = loop.threads();
  std::vector<Slot> slots(static_cast<size_t>(loop.slots()));
  const size_t k_out = columns.size();
  loop.run(
      n, kBlock,
      [&](int slot, uint64_t first, uint64_t m) {
        Slot& s = slots[static_cast<size_t>(slot)];
        s.u.resize(static_cast<size_t>(2 * d) * m);
        s.point.resize(static_cast<size_t>(d) * m);
        s.values.resize(static_cast<size_t>(d) * m);
        s.outputs.resize(k_out * m);
        s.status.resize(m);
        s.failures.resize(m);
        sampler.uniforms_block(first, m, s.u.data(), m);
        for (uint64_t t = 0; t < rows_per_base; ++t) {
          // Row kind t: column i from B when t == 1 or t == 2 + i, else from A.
          for (int i = 0; i < d; ++i) {
            const bool from_b = t == 1 || t == static_cast<uint64_t>(2 + i);
            const double* src = s.u.data() + static_cast<size_t>(from_b ? d + i : i) * m;
            std::copy(src, src + m, s.point.data() + static_cast<size_t>(i) * m);
          }
          values_of.values_of_uniforms(s.point.data(), m, m, s.values.data());
          // The base row's per-sample streams (the transition's turbulence) for every row kind:
          // common random numbers, so that A, B and A_B^i differ only in their inputs.
          kernel->evaluate_values(first, m, s.values.data(), m, s.outputs.data(), s.status.data(),
                                  s.failures.data());
          const size_t at = static_cast<size_t>(t * n + first);
          for (int c = 0; c < analysed_outputs; ++c) {
            const double* col = s.outputs.data() + static_cast<size_t>(c) * m;
            std::copy(col, col + m, y[static_cast<size_t>(c)].data() + at);
          }
          double* fail = y[static_cast<size_t>(analysed_outputs)].data() + at;
          for (uint64_t j = 0; j < m; ++j) {
            fail[j] = s.status[j] == static_cast<uint8_t>(SampleStatus::success) ? 0.0 : 1.0;
          }
        }
      },
      [](int, uint64_t, uint64_t) {});

  BootstrapOptions boot;
  boot.resamples = r.resamples;
  boot.seed = r.seed;
  for (int c = 0; c < analysed; ++c) {
    SensitivityOutput o;
    if (c < analysed_outputs) {
      o.name = columns[static_cast<size_t>(c)].name;
      o.unit = columns[static_cast<size_t>(c)].unit;
    } else {
      o.name = "failure";
      o.unit = "-";
    }
    const double* f = y[static_cast<size_t>(c)].data();
    loop.execute([&] { o.indices = saltelli_indices(f, f + n, f + 2 * n, n, d, boot); });
    r.outputs.push_back(std::move(o));
  }
  const double* fail_a = y[static_cast<size_t>(analysed_outputs)].data();
  for (uint64_t j = 0; j < n; ++j) r.failures_a += fail_a[j] != 0.0 ? 1 : 0;
  r.p_failure_a = static_cast<double>(r.failures_a) / static_cast<double>(n);
  r.p_failure_a_ci95 = wilson_interval(r.failures_a, n);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace h2vtol
