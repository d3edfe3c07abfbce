#include "h2vtol/engine/exec/run.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <memory>

#include "h2vtol/engine/exec/sample_loop.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

// Results of a block of consecutive samples, with the block's own statistics.
struct Block {
  std::vector<double> inputs;    // [input][row]
  std::vector<double> outputs;   // [output][row]
  std::vector<uint8_t> status;
  std::vector<uint32_t> failures;
  std::vector<Moments> moments;
  std::vector<QuantileSketch> sketches;
  uint64_t successes = 0;
  uint64_t trials = 0;
  std::array<uint64_t, kStatusCount> status_counts{};
  std::array<uint64_t, kFailureBitCount> failure_counts{};

  void reset(uint64_t rows, int n_inputs, int n_outputs) {
    inputs.assign(static_cast<size_t>(n_inputs) * rows, 0.0);
    outputs.assign(static_cast<size_t>(n_outputs) * rows, 0.0);
    status.assign(rows, 0);
    failures.assign(rows, 0);
    moments.assign(static_cast<size_t>(n_outputs), Moments{});
    sketches.resize(static_cast<size_t>(n_outputs));
    for (QuantileSketch& sk : sketches) sk.clear();
    successes = trials = 0;
    status_counts.fill(0);
    failure_counts.fill(0);
  }
};

// The block's statistics from its columns, row by row in index order: the same for rows just
// evaluated and for rows read back from a resumed file.
void reduce_block(const SampleKernel& kernel, uint64_t n, Block& b) {
  const int k_out = static_cast<int>(kernel.outputs().size());
  const int k_flown = kernel.flown_outputs();
  b.moments.assign(static_cast<size_t>(k_out), Moments{});
  b.sketches.resize(static_cast<size_t>(k_out));
  for (QuantileSketch& sk : b.sketches) sk.clear();
  b.successes = b.trials = 0;
  b.status_counts.fill(0);
  b.failure_counts.fill(0);
  for (uint64_t j = 0; j < n; ++j) {
    const auto status = static_cast<SampleStatus>(b.status[j]);
    const uint32_t failures = b.failures[j];
    const double* out = b.outputs.data() + j;  // output k at out[k * n]
    const SampleKernel::RowCounts c = kernel.row_counts(status, out, n);
    b.trials += c.trials;
    b.successes += c.successes;
    ++b.status_counts[b.status[j]];
    for (int bit = 0; bit < kFailureBitCount; ++bit) {
      if (failures & (1u << bit)) ++b.failure_counts[bit];
    }
    if (flown(status)) {
      for (int k = 0; k < k_flown; ++k) {
        b.moments[k].add(out[static_cast<size_t>(k) * n]);
        b.sketches[k].add(out[static_cast<size_t>(k) * n]);
      }
    }
    for (int k = k_flown; k < k_out; ++k) {  // nested: every design's p_success
      b.moments[k].add(out[static_cast<size_t>(k) * n]);
      b.sketches[k].add(out[static_cast<size_t>(k) * n]);
    }
  }
}

// The kernel over the block's rows into the columns, then the block's statistics.
void compute_block(const SampleKernel& kernel, uint64_t first, uint64_t n, Block& b) {
  const int d = static_cast<int>(kernel.input_fields().size());
  const int k_out = static_cast<int>(kernel.outputs().size());
  b.reset(n, d, k_out);
  ScratchValues in_scratch(d);
  ScratchValues out_scratch(k_out);
  double* in = in_scratch.data();
  double* out = out_scratch.data();
  for (uint64_t j = 0; j < n; ++j) {
    const SampleOutcome r = kernel.evaluate(first + j, in, out);
    for (int k = 0; k < d; ++k) b.inputs[static_cast<size_t>(k) * n + j] = in[k];
    for (int k = 0; k < k_out; ++k) b.outputs[static_cast<size_t>(k) * n + j] = out[k];
    b.status[j] = static_cast<uint8_t>(r.status);
    b.failures[j] = r.failures;
  }
  reduce_block(kernel, n, b);
}

// Whether the stored row `index` (read into `stored`, one row) is what the kernel evaluates now,
// bit for bit: a resumed file must come from this build and this study.
bool row_reproduces(const SampleKernel& kernel, uint64_t index, const Block& stored) {
  Block fresh;
  compute_block(kernel, index, 1, fresh);
  auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  };
  return same(fresh.inputs, stored.inputs) && same(fresh.outputs, stored.outputs) &&
         fresh.status == stored.status && fresh.failures == stored.failures;
}

void print_progress(uint64_t done, uint64_t total, double seconds, bool final_line) {
  const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
  const int width = 30;
  const int filled = total ? static_cast<int>(width * static_cast<double>(done) / static_cast<double>(total)) : width;
  std::string bar(static_cast<size_t>(filled), '#');
  bar.resize(width, ' ');
  std::fprintf(stderr, "\r[%s] %5.1f%% %llu/%llu  %.3g samples/s  ETA %.0f s%s", bar.c_str(),
               total ? 100.0 * static_cast<double>(done) / static_cast<double>(total) : 100.0,
               static_cast<unsigned long long>(done), static_cast<unsigned long long>(total), rate,
               eta, final_line ? "\n" : "");
  std::fflush(stderr);
}

}  // namespace

RunResult run_study(const Study& study, const RunOptions& options, RunSink* sink) {
  RunResult result;
  result.kind = study.run.kind;
  result.samples = options.samples ? options.samples : static_cast<uint64_t>(study.run.samples);
  result.seed = options.has_seed ? options.seed : static_cast<uint64_t>(study.run.seed);
  if (options.chunk < 1) throw InputError("--chunk must be >= 1");

  const std::unique_ptr<SampleKernel> kernel = make_kernel(study, result.samples, result.seed);
  if (const NominalDesign* nominal = kernel->nominal()) {
    result.has_nominal = true;
    result.nominal = nominal->sizing;
  }
  RunLayout layout;
  layout.samples = result.samples;
  layout.chunk = options.chunk;
  layout.input_fields = kernel->input_fields();
  layout.outputs = kernel->outputs();
  for (const OutputColumn& c : layout.outputs) {
    OutputStatistics o;
    o.name = c.name;
    o.unit = c.unit;
    result.outputs.push_back(std::move(o));
  }
  const int n_out = static_cast<int>(layout.outputs.size());
  const uint64_t block = kernel->block_size(options.chunk);

  const SampleLoop loop(options.threads);
  result.threads = loop.threads();
  const uint64_t stored = sink ? sink->begin(study, layout, result) : 0;

  auto merge = [&](const Block& b) {
    for (int k = 0; k < n_out; ++k) {
      result.outputs[k].moments.merge(b.moments[k]);
      result.outputs[k].sketch.merge(b.sketches[k]);
    }
    result.successes += b.successes;
    result.trials += b.trials;
    for (int s = 0; s < kStatusCount; ++s) result.status_counts[s] += b.status_counts[s];
    for (int f = 0; f < kFailureBitCount; ++f) result.failure_counts[f] += b.failure_counts[f];
  };

  // A resumed file: its rows up to the last whole block are reduced again, block by block as
  // the uninterrupted run reduced them (the statistics are bit-identical); the run goes on from
  // there. Its last row must be what this build evaluates.
  uint64_t begin = 0;
  if (stored > 0) {
    begin = std::min(stored, result.samples) / block * block;
    if (begin > 0) {
      Block last;
      last.reset(1, static_cast<int>(layout.input_fields.size()), n_out);
      sink->read_rows(begin - 1, 1, last.inputs.data(), last.outputs.data(), last.status.data(),
                      last.failures.data());
      if (!row_reproduces(*kernel, begin - 1, last)) {
        throw InputError(study.source_path + ": the stored sample " + std::to_string(begin - 1) +
                         " is not what this build computes for it (another h2vtol version, or a "
                         "damaged file): cannot resume; run the study again");
      }
    }
    Block b;
    for (uint64_t first = 0; first < begin; first += block) {
      const uint64_t n = std::min(block, begin - first);
      b.reset(n, static_cast<int>(layout.input_fields.size()), n_out);
      sink->read_rows(first, n, b.inputs.data(), b.outputs.data(), b.status.data(),
                      b.failures.data());
      // A stored status is an index into the counts: a damaged file must not write past them.
      for (uint64_t j = 0; j < n; ++j) {
        if (b.status[j] >= kStatusCount) {
          throw InputError(study.source_path + ": stored sample " + std::to_string(first + j) +
                           " has status " + std::to_string(b.status[j]) + " (codes 0 to " +
                           std::to_string(kStatusCount - 1) + "): a damaged file; cannot resume");
        }
      }
      reduce_block(*kernel, n, b);
      merge(b);
    }
    sink->continue_at(begin);
  }
  result.resumed_from = begin;

  // One block per slot of the loop, reused: memory does not grow with N.
  std::vector<Block> blocks(static_cast<size_t>(loop.slots()));
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  double last_progress = -1.0;
  uint64_t done = begin;
  result.completed = loop.run(
      result.samples, block,
      [&](int slot, uint64_t first, uint64_t n) {
        compute_block(*kernel, first, n, blocks[static_cast<size_t>(slot)]);
      },
      [&](int slot, uint64_t first, uint64_t n) {
        const Block& b = blocks[static_cast<size_t>(slot)];
        if (sink) {
          sink->block(first, n, b.inputs.data(), b.outputs.data(), b.status.data(),
                      b.failures.data());
        }
        merge(b);
        done += n;
        if (options.progress) {
          const double t = elapsed();
          if (t - last_progress > 0.2) {
            print_progress(done - begin, result.samples - begin, t, false);
            last_progress = t;
          }
        }
      },
      begin, options.stop);
  result.interrupted = result.completed < result.samples;
  result.seconds = elapsed();
  if (options.progress) print_progress(done - begin, result.samples - begin, result.seconds, true);
  result.wilson = wilson_interval(result.successes, result.trials);
  result.clopper_pearson = clopper_pearson_interval(result.successes, result.trials);
  if (sink) {
    if (result.interrupted) {
      sink->suspend(study, result);
    } else {
      sink->finish(study, result);
    }
  }
  return result;
}

bool check_expectations(const Study& study, const RunResult& r, std::string* message) {
  bool ok = true;
  char buf[256];
  if (study.expect.has_p_success_min && r.wilson.lo < study.expect.p_success_min) {
    std::snprintf(buf, sizeof buf,
                  "expect.p_success_min = %g not demonstrated: p_success = %.5f, 95 %% interval "
                  "[%.5f, %.5f]\n",
                  study.expect.p_success_min, r.p_success(), r.wilson.lo, r.wilson.hi);
    *message += buf;
    ok = false;
  }
  if (study.expect.has_p_success_max && r.wilson.hi > study.expect.p_success_max) {
    std::snprintf(buf, sizeof buf,
                  "expect.p_success_max = %g not demonstrated: p_success = %.5f, 95 %% interval "
                  "[%.5f, %.5f]\n",
                  study.expect.p_success_max, r.p_success(), r.wilson.lo, r.wilson.hi);
    *message += buf;
    ok = false;
  }
  return ok;
}

}  // namespace h2vtol
