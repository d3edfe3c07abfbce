#include "h2vtol/engine/exec/run.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <limits>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "h2vtol/engine/exec/distribution.hpp"
#include "h2vtol/engine/exec/sample_loop.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

// Results of a block of consecutive samples, with the block's own statistics: moments per
// reduction leaf (merged leaf by leaf into the run's, so that the association of the floating
// point merges is fixed by the sample index, not by the block), exact counts and sketches for the
// whole block.
struct Block {
  std::vector<double> inputs;    // [input][row]
  std::vector<double> outputs;   // [output][row]
  std::vector<uint8_t> status;
  std::vector<uint32_t> failures;
  uint64_t leaves = 0;
  std::vector<Moments> moments;            // [leaf][summarised output]
  std::vector<Moments> replicate_moments;  // [leaf][replicate][summarised output] (R > 1)
  std::vector<QuantileSketch> sketches;    // [summarised output]
  std::vector<uint64_t> replicate_successes, replicate_trials;  // [replicate] (R = 1: all)
  std::array<uint64_t, kStatusCount> status_counts{};
  std::array<uint64_t, kFailureBitCount> failure_counts{};
  std::vector<uint64_t> failure_case_counts;  // SampleKernel::failure_case_cells()
  std::vector<uint32_t> flown_rows;  // reduce_block's scratch: the rows flown
  std::vector<double> gathered;      // and an output's values on them

  // Sizes the columns for `rows` rows (every entry is then written by the kernel or read from
  // the file; the statistics are sized by reduce_block).
  void reset(uint64_t rows, int n_inputs, int n_outputs) {
    inputs.resize(static_cast<size_t>(n_inputs) * rows);
    outputs.resize(static_cast<size_t>(n_outputs) * rows);
    status.resize(rows);
    failures.resize(rows);
  }
};

// The block [first, first + n)'s statistics from its columns: the same for rows just evaluated
// and for rows read back from a resumed file. Leaves are the aligned ranges [m leaf, (m + 1) leaf)
// of sample indices, each inside one block; a leaf's moments come from its rows at once
// (moments_of: a fixed association), the sketches from the block's column at once (add_block).
void reduce_block(const SampleKernel& kernel, uint64_t first, uint64_t n, Block& b) {
  const int k_sum = kernel.summarised_outputs();
  const int k_flown = kernel.flown_outputs();
  const uint64_t leaf = kernel.reduction_leaf();
  const uint64_t reps = kernel.replicates();
  const uint64_t leaf0 = first / leaf;
  b.leaves = n == 0 ? 0 : (first + n - 1) / leaf - leaf0 + 1;
  b.moments.assign(static_cast<size_t>(b.leaves * k_sum), Moments{});
  b.replicate_moments.assign(reps > 1 ? static_cast<size_t>(b.leaves * reps * k_sum) : 0, Moments{});
  b.sketches.resize(static_cast<size_t>(k_sum));
  for (QuantileSketch& sk : b.sketches) sk.clear();
  b.replicate_successes.assign(reps, 0);
  b.replicate_trials.assign(reps, 0);
  b.failure_counts.fill(0);
  // Motor-failure cases (a transition study with [failure]), row by row.
  b.failure_case_counts.assign(static_cast<size_t>(kernel.failure_case_cells()), 0);
  if (!b.failure_case_counts.empty()) {
    for (uint64_t j = 0; j < n; ++j) {
      kernel.count_failure_cases(static_cast<SampleStatus>(b.status[j]), b.outputs.data() + j, n,
                                 b.failure_case_counts.data());
    }
  }

  // Flights, successes and failure modes. Statuses are counted a value at a time (a loop of byte
  // compares that vectorises: incrementing one counter per row would chain every row's
  // increment on the last).
  const bool single = kernel.one_flight_per_row();
  const uint8_t* status = b.status.data();
  for (int v = 0; v < kStatusCount; ++v) {
    uint64_t count = 0;
    for (uint64_t j = 0; j < n; ++j) count += status[j] == v ? 1 : 0;
    b.status_counts[static_cast<size_t>(v)] = count;
  }
  const uint64_t flown_count = b.status_counts[static_cast<int>(SampleStatus::success)] +
                               b.status_counts[static_cast<int>(SampleStatus::criteria_failed)];
  const bool all_flown = flown_count == n;
  b.flown_rows.clear();
  if (!all_flown) {
    for (uint64_t j = 0; j < n; ++j) {
      if (flown(static_cast<SampleStatus>(status[j]))) b.flown_rows.push_back(static_cast<uint32_t>(j));
    }
  }
  if (single) {
    if (reps == 1) {
      b.replicate_trials[0] += n;
      b.replicate_successes[0] += b.status_counts[static_cast<int>(SampleStatus::success)];
    } else {
      for (uint64_t j = 0; j < n; ++j) {
        const uint64_t rep = (first + j) % reps;
        ++b.replicate_trials[rep];
        b.replicate_successes[rep] += status[j] == static_cast<uint8_t>(SampleStatus::success) ? 1 : 0;
      }
    }
    for (uint64_t j = 0; j < n; ++j) {
      for (uint32_t f = b.failures[j]; f != 0; f &= f - 1) ++b.failure_counts[std::countr_zero(f)];
    }
  } else {
    for (uint64_t j = 0; j < n; ++j) {
      const uint64_t rep = reps > 1 ? (first + j) % reps : 0;
      const SampleKernel::RowCounts c = kernel.count_flights(
          static_cast<SampleStatus>(status[j]), b.failures[j], b.outputs.data() + j, n,
          b.failure_counts.data());
      b.replicate_trials[rep] += c.trials;
      b.replicate_successes[rep] += c.successes;
    }
  }

  // Outputs [0, k_flown) over the flown rows, the rest (a nested design's p_success) over all.
  b.gathered.resize(n);
  for (int k = 0; k < k_sum; ++k) {
    const double* column = b.outputs.data() + static_cast<size_t>(k) * n;
    const bool every_row = k >= k_flown || all_flown;
    const double* x = column;
    size_t count = n;
    if (!every_row) {
      count = b.flown_rows.size();
      for (size_t i = 0; i < count; ++i) b.gathered[i] = column[b.flown_rows[i]];
      x = b.gathered.data();
    }
    b.sketches[static_cast<size_t>(k)].add_block(x, count);
    // Rows [pos(l), pos(l + 1)) of x are leaf l's.
    size_t pos = 0;
    for (uint64_t l = 0; l < b.leaves; ++l) {
      const uint64_t leaf_end = std::min(first + n, (leaf0 + l + 1) * leaf) - first;  // row
      size_t end = pos;
      if (every_row) {
        end = static_cast<size_t>(leaf_end);
      } else {
        while (end < count && b.flown_rows[end] < leaf_end) ++end;
      }
      b.moments[static_cast<size_t>(l * k_sum + k)] = moments_of(x + pos, end - pos);
      if (reps > 1) {
        Moments* rep_m = b.replicate_moments.data() + l * reps * k_sum;
        for (size_t i = pos; i < end; ++i) {
          const uint64_t row = every_row ? i : b.flown_rows[i];
          rep_m[((first + row) % reps) * k_sum + k].add(x[i]);
        }
      }
      pos = end;
    }
  }
}

// The kernel over the block's rows into the columns.
void evaluate_block(const SampleKernel& kernel, uint64_t first, uint64_t n, Block& b) {
  const int d = static_cast<int>(kernel.input_fields().size());
  const int k_out = static_cast<int>(kernel.outputs().size());
  b.reset(n, d, k_out);
  kernel.evaluate_block(first, n, b.inputs.data(), b.outputs.data(), n, b.status.data(),
                        b.failures.data());
}

// The kernel over the block's rows into the columns, then the block's statistics.
void compute_block(const SampleKernel& kernel, uint64_t first, uint64_t n, Block& b) {
  evaluate_block(kernel, first, n, b);
  reduce_block(kernel, first, n, b);
}

// A block's columns as bytes (another process computed it: engine/exec/distribution.hpp):
// inputs, outputs (doubles), status, failures, in that order; the statistics are reduced from
// them where they are consumed, as for rows read back from a file.
size_t packed_size(uint64_t n, int n_in, int n_out) {
  return static_cast<size_t>(n) * (static_cast<size_t>(n_in + n_out) * sizeof(double) +
                                   sizeof(uint8_t) + sizeof(uint32_t));
}

void pack_columns(const Block& b, uint64_t n, int n_in, int n_out, std::vector<unsigned char>* bytes) {
  bytes->resize(packed_size(n, n_in, n_out));
  unsigned char* p = bytes->data();
  auto put = [&](const void* src, size_t size) {
    if (size) std::memcpy(p, src, size);
    p += size;
  };
  put(b.inputs.data(), static_cast<size_t>(n_in) * n * sizeof(double));
  put(b.outputs.data(), static_cast<size_t>(n_out) * n * sizeof(double));
  put(b.status.data(), n * sizeof(uint8_t));
  put(b.failures.data(), n * sizeof(uint32_t));
}

void unpack_columns(const unsigned char* data, size_t size, uint64_t n, int n_in, int n_out, Block& b) {
  if (size != packed_size(n, n_in, n_out)) {
    throw std::runtime_error("a block of " + std::to_string(n) + " rows came as " +
                             std::to_string(size) + " bytes, not " +
                             std::to_string(packed_size(n, n_in, n_out)));
  }
  b.reset(n, n_in, n_out);
  const unsigned char* p = data;
  auto get = [&](void* dst, size_t bytes) {
    if (bytes) std::memcpy(dst, p, bytes);
    p += bytes;
  };
  get(b.inputs.data(), static_cast<size_t>(n_in) * n * sizeof(double));
  get(b.outputs.data(), static_cast<size_t>(n_out) * n * sizeof(double));
  get(b.status.data(), n * sizeof(uint8_t));
  get(b.failures.data(), n * sizeof(uint32_t));
}

// Whether the stored row `index` (read into `stored`, one row) is what the kernel evaluates now,
// bit for bit as `sink` stores it (RunSink::as_stored): a resumed file must come from this build
// and this study.
bool row_reproduces(const SampleKernel& kernel, uint64_t index, const Block& stored,
                    const RunSink& sink) {
  Block fresh;
  compute_block(kernel, index, 1, fresh);
  sink.as_stored(1, fresh.inputs.data(), fresh.outputs.data());
  auto same = [](const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
  };
  return same(fresh.inputs, stored.inputs) && same(fresh.outputs, stored.outputs) &&
         fresh.status == stored.status && fresh.failures == stored.failures;
}

// What study.stop asks for, resolved against the run's outputs.
struct StopRule {
  bool active = false;
  double p_half_width = 0.0;   // 0: none
  int output = -1;             // summarised output index, -1: none
  StopStatistic statistic = StopStatistic::mean;
  double probability = 0.5;
  double relative_half_width = 0.0;
  uint64_t every = 0;
};

StopRule stop_rule(const Study& study, const RunLayout& layout, int k_sum, uint64_t leaf) {
  StopRule rule;
  const RunParams& run = study.run;
  rule.p_half_width = run.stop_p_success_half_width;
  rule.relative_half_width = run.stop_relative_half_width;
  rule.statistic = run.stop_statistic;
  rule.probability = run.stop_probability;
  rule.every = static_cast<uint64_t>(run.stop_every);
  if (!study.stop_output.empty()) {
    for (int k = 0; k < k_sum; ++k) {
      if (layout.outputs[static_cast<size_t>(k)].name == study.stop_output) rule.output = k;
    }
    if (rule.output < 0) {
      std::string names;
      for (int k = 0; k < k_sum; ++k) names += (k ? ", " : "") + layout.outputs[static_cast<size_t>(k)].name;
      throw InputError(study.source_path + ": study.stop.output = \"" + study.stop_output +
                       "\": not an output of a " + study_kind_name(study.run.kind) +
                       " study (its outputs: " + names + ")");
    }
    if (rule.relative_half_width <= 0.0) {
      throw InputError(study.source_path + ": study.stop.output = \"" + study.stop_output +
                       "\" needs study.stop.relative_half_width in (0, 1]");
    }
  } else if (rule.relative_half_width > 0.0) {
    throw InputError(study.source_path + ": study.stop.relative_half_width = " +
                     exact_number_text(rule.relative_half_width) +
                     " needs study.stop.output (the output whose statistic it resolves)");
  }
  rule.active = rule.p_half_width > 0.0 || rule.output >= 0;
  if (rule.active) {
    if (study.run.sampler == SamplerKind::latin_hypercube) {
      throw InputError(study.source_path + ": study.stop needs study.sampler = \"monte_carlo\" or "
                       "\"sobol\": a Latin hypercube of N points is stratified only as a whole");
    }
    if (rule.every % leaf != 0) {
      throw InputError(study.source_path + ": study.stop.every = " + std::to_string(rule.every) +
                       ": must be a multiple of " + std::to_string(leaf) +
                       " samples (the reduction leaf: the checkpoints are the same at any --chunk)");
    }
  }
  return rule;
}

// The P(success) interval the run reports (see IntervalMethod).
void set_p_success_interval(RunResult& r, int nested_p_output) {
  r.wilson = wilson_interval(r.successes, r.trials);
  r.clopper_pearson = clopper_pearson_interval(r.successes, r.trials);
  r.p_success_ci95 = r.wilson;
  r.p_success_ci95_method = IntervalMethod::wilson;
  if (r.replicates > 1) {
    Moments m;
    for (uint64_t k = 0; k < r.replicates; ++k) {
      if (r.replicate_trials[k] > 0) {
        m.add(static_cast<double>(r.replicate_successes[k]) / static_cast<double>(r.replicate_trials[k]));
      }
    }
    // Replicates that all agree (every flight a success) carry no spread: Wilson then.
    if (m.count >= 2 && m.m2 > 0.0) {
      // The symmetric t interval can pass 0 or 1; a probability's interval stops there.
      const Interval t = t_interval(r.p_success(), m.std(), m.count);
      r.p_success_ci95 = {std::clamp(t.lo, 0.0, 1.0), std::clamp(t.hi, 0.0, 1.0)};
      r.p_success_ci95_method = IntervalMethod::student_t_over_replicates;
    }
  } else if (nested_p_output >= 0) {
    // The designs are independent draws; each design's p has the between-design spread and its
    // own binomial error, so the Student t of the designs' p covers both. Widened to contain the
    // pooled Wilson interval (designs that all succeed still leave the binomial uncertainty).
    const Moments& m = r.outputs[static_cast<size_t>(nested_p_output)].moments;
    const Interval t = t_interval(r.p_success(), m.std(), m.count);
    r.p_success_ci95 = {std::clamp(std::min(t.lo, r.wilson.lo), 0.0, 1.0),
                        std::clamp(std::max(t.hi, r.wilson.hi), 0.0, 1.0)};
    r.p_success_ci95_method = IntervalMethod::student_t_over_designs;
  }
}

// Whether every target of the rule holds; `factor`: the largest (achieved / target)^2 of the
// half widths, the samples it would take relative to now (1 / sqrt(n) convergence).
bool stop_reached(const RunResult& r, const StopRule& rule, double* factor) {
  bool met = true;
  *factor = 0.0;
  if (rule.p_half_width > 0.0) {
    const double half = 0.5 * (r.p_success_ci95.hi - r.p_success_ci95.lo);
    met = met && half <= rule.p_half_width;
    *factor = std::max(*factor, std::pow(half / rule.p_half_width, 2));
  }
  if (rule.output >= 0) {
    double v = 0.0;
    Interval ci{};
    statistic_with_interval(r, rule.output, rule.statistic, rule.probability, &v, &ci);
    const double rel = 0.5 * (ci.hi - ci.lo) / std::abs(v);
    const bool ok = std::isfinite(rel) && rel <= rule.relative_half_width;
    met = met && ok;
    *factor = std::max(*factor, std::isfinite(rel) ? std::pow(rel / rule.relative_half_width, 2)
                                                   : std::numeric_limits<double>::infinity());
  }
  return met;
}

}  // namespace

const char* interval_method_name(IntervalMethod m) {
  switch (m) {
    case IntervalMethod::wilson: return "wilson";
    case IntervalMethod::student_t_over_designs: return "student_t_over_designs";
    case IntervalMethod::student_t_over_replicates: return "student_t_over_replicates";
  }
  return "";
}

Interval output_mean_interval(const RunResult& r, int k) {
  const OutputStatistics& o = r.outputs[static_cast<size_t>(k)];
  if (r.replicates <= 1 || o.replicate_moments.empty()) return mean_interval(o.moments);
  // Latin hypercube, Sobol: the replicates' means are independent estimates of the mean.
  Moments m;
  for (const Moments& rep : o.replicate_moments) {
    if (rep.count > 0) m.add(rep.mean);
  }
  if (m.count < 2) return mean_interval(o.moments);  // one replicate flew: no spread to measure
  return t_interval(o.moments.mean, m.std(), m.count);
}

Interval output_quantile_interval(const RunResult& r, int k, double q) {
  return quantile_interval(r.outputs[static_cast<size_t>(k)].sketch, q);
}

double failure_share(const RunResult& r, int bit) {
  return r.trials ? static_cast<double>(r.failure_counts[static_cast<size_t>(bit)]) /
                        static_cast<double>(r.trials)
                  : 0.0;
}

Interval failure_share_interval(const RunResult& r, int bit) {
  return wilson_interval(r.failure_counts[static_cast<size_t>(bit)], r.trials);
}

RunResult run_study(const Study& study, const RunOptions& options, RunSink* sink) {
  RunResult result;
  result.kind = study.run.kind;
  result.samples = options.samples ? options.samples : static_cast<uint64_t>(study.run.samples);
  result.max_samples = result.samples;
  result.seed = options.has_seed ? options.seed : static_cast<uint64_t>(study.run.seed);
  if (options.chunk < 1) throw InputError("--chunk must be >= 1");
  if (study.run.kind == StudyKind::sensitivity || study.run.estimator != Estimator::monte_carlo) {
    throw InputError(study.source_path + ": study.kind = \"" + study_kind_name(study.run.kind) +
                     "\" with study.estimator = \"" + estimator_name(study.run.estimator) +
                     "\" is run by run_sensitivity / run_rare_event (h2vtol run dispatches)");
  }

  const std::unique_ptr<SampleKernel> kernel = make_kernel(study, result.samples, result.seed);
  if (const NominalDesign* nominal = kernel->nominal()) {
    result.has_nominal = true;
    result.nominal = nominal->sizing;
  }
  RunLayout layout;
  layout.samples = result.samples;
  layout.chunk = options.chunk;
  // run --range: the shard's rows (checked against N here; the CLI parses START:END).
  const uint64_t range_first = options.range_first;
  const uint64_t range_end = options.range_end ? options.range_end : result.samples;
  if (range_first >= range_end || range_end > result.samples) {
    throw InputError("--range " + std::to_string(range_first) + ":" + std::to_string(range_end) +
                     ": START must be below END and END at most the study's samples (" +
                     std::to_string(result.samples) + ")");
  }
  result.first_row = layout.first_row = range_first;
  result.end_row = layout.end_row = range_end;
  layout.input_fields = kernel->input_fields();
  layout.outputs = kernel->outputs();
  const int k_sum = kernel->summarised_outputs();
  result.replicates = kernel->replicates();
  result.replicate_successes.assign(result.replicates, 0);
  result.replicate_trials.assign(result.replicates, 0);
  result.failure_case_counts.assign(static_cast<size_t>(kernel->failure_case_cells()), 0);
  for (int k = 0; k < k_sum; ++k) {
    OutputStatistics o;
    o.name = layout.outputs[static_cast<size_t>(k)].name;
    o.unit = layout.outputs[static_cast<size_t>(k)].unit;
    if (result.replicates > 1) o.replicate_moments.assign(result.replicates, Moments{});
    result.outputs.push_back(std::move(o));
  }
  int nested_p_output = -1;
  if (study.run.kind == StudyKind::nested) {
    for (int k = 0; k < k_sum; ++k) {
      if (result.outputs[static_cast<size_t>(k)].name == "p_success") nested_p_output = k;
    }
  }
  const int n_in = static_cast<int>(layout.input_fields.size());
  const int n_out = static_cast<int>(layout.outputs.size());
  const uint64_t leaf = kernel->reduction_leaf();
  // Blocks are whole reduction leaves (the summary is then the same at any --chunk).
  const uint64_t block = (kernel->block_size(options.chunk) + leaf - 1) / leaf * leaf;
  const StopRule rule = stop_rule(study, layout, k_sum, leaf);
  for (const OutputExpectation& x : study.expect.outputs) {
    if (find_output(result, x.output) < 0) {
      std::string names;
      for (const OutputStatistics& o : result.outputs) names += (names.empty() ? "" : ", ") + o.name;
      throw InputError(study.source_path + ":" + std::to_string(x.line) + ": expect.output: \"" +
                       x.output + "\" is not an output of a " + study_kind_name(study.run.kind) +
                       " study (its outputs: " + names + ")");
    }
  }
  result.adaptive = rule.active;
  if (rule.active && result.shard()) {
    throw InputError(study.source_path + ": --range with study.stop: an adaptive run ends where "
                     "its own statistics say, which a shard of it cannot know; run it whole");
  }

  // Convergence checkpoints (blocks end at each): every study.stop.every samples in an adaptive
  // run, else at leaf 2^k; and the last sample.
  std::vector<uint64_t> checkpoints;
  if (rule.active) {
    for (uint64_t c = rule.every; c < result.samples; c += rule.every) checkpoints.push_back(c);
  } else {
    for (uint64_t c = leaf; c < result.samples; c *= 2) checkpoints.push_back(c);
  }
  checkpoints.push_back(result.samples);
  // A shard: the checkpoints inside its rows, and its end (its blocks are then the whole run's
  // blocks inside its rows when it starts on one).
  if (result.shard()) {
    std::vector<uint64_t> inside;
    for (uint64_t c : checkpoints) {
      if (c > range_first && c < range_end) inside.push_back(c);
    }
    inside.push_back(range_end);
    checkpoints = std::move(inside);
  }
  auto block_end = [&](uint64_t first) {
    uint64_t end = std::min(range_end, (first / block + 1) * block);
    const auto it = std::upper_bound(checkpoints.begin(), checkpoints.end(), first);
    if (it != checkpoints.end()) end = std::min(end, *it);
    return end;
  };

  const SampleLoop loop(options.threads);
  result.threads = loop.threads();
  BlockDistribution* const dist =
      options.distribution && options.distribution->processes() > 1 ? options.distribution : nullptr;
  result.processes = dist ? dist->processes() : 1;
  // Several processes: blocks travel as their columns (evaluated here, reduced where consumed).
  std::vector<Block> blocks(static_cast<size_t>(loop.slots()) + (dist ? 1 : 0));
  const auto evaluate = [&](int slot, uint64_t first, uint64_t n) {
    evaluate_block(*kernel, first, n, blocks[static_cast<size_t>(slot)]);
  };
  const PackBlock pack = [&](int slot, uint64_t, uint64_t n, std::vector<unsigned char>* bytes) {
    pack_columns(blocks[static_cast<size_t>(slot)], n, n_in, n_out, bytes);
  };
  if (dist && !dist->coordinator()) {
    result.worker = true;
    dist->serve(loop, evaluate, pack);
    return result;
  }
  const uint64_t stored = sink ? sink->begin(study, layout, result) : range_first;

  auto merge = [&](const Block& b) {
    for (uint64_t l = 0; l < b.leaves; ++l) {
      for (int k = 0; k < k_sum; ++k) {
        OutputStatistics& o = result.outputs[static_cast<size_t>(k)];
        o.moments.merge(b.moments[l * k_sum + k]);
        for (uint64_t rep = 0; rep < o.replicate_moments.size(); ++rep) {
          o.replicate_moments[rep].merge(b.replicate_moments[(l * result.replicates + rep) * k_sum + k]);
        }
      }
    }
    for (int k = 0; k < k_sum; ++k) result.outputs[static_cast<size_t>(k)].sketch.merge(b.sketches[k]);
    for (uint64_t rep = 0; rep < result.replicates; ++rep) {
      result.replicate_successes[rep] += b.replicate_successes[rep];
      result.replicate_trials[rep] += b.replicate_trials[rep];
      result.successes += b.replicate_successes[rep];
      result.trials += b.replicate_trials[rep];
    }
    for (int s = 0; s < kStatusCount; ++s) result.status_counts[s] += b.status_counts[s];
    for (int f = 0; f < kFailureBitCount; ++f) result.failure_counts[f] += b.failure_counts[f];
    for (size_t c = 0; c < b.failure_case_counts.size(); ++c) {
      result.failure_case_counts[c] += b.failure_case_counts[c];
    }
  };

  // After the block ending at `end`: at a checkpoint, the convergence record and the stop rule.
  std::atomic<bool> halt{false};
  uint64_t stop_at = result.samples;
  double need_factor = 0.0;
  auto after_block = [&](uint64_t end) {
    if (!std::binary_search(checkpoints.begin(), checkpoints.end(), end)) return;
    set_p_success_interval(result, nested_p_output);
    ConvergencePoint c;
    c.samples = end;
    c.p_success = result.p_success();
    c.p_success_ci95 = result.p_success_ci95;
    if (rule.output >= 0) statistic_with_interval(result, rule.output, rule.statistic, rule.probability, &c.watched, &c.watched_ci95);
    result.convergence.push_back(c);
    if (rule.active) {
      if (stop_reached(result, rule, &need_factor)) {
        result.stop_met = true;
        stop_at = end;
        halt.store(true, std::memory_order_relaxed);
      }
    }
  };

  // A resumed file: its rows up to the last whole block are reduced again, block by block as
  // the uninterrupted run reduced them (the statistics are bit-identical); the run goes on from
  // there. Its last row must be what this build evaluates.
  // Rows held to the end (h2vtol merge) are all re-reduced: the last leaf is whole in the file.
  uint64_t begin = range_first;
  if (stored > range_first) {
    begin = stored >= range_end ? range_end : std::max(range_first, stored / leaf * leaf);
    if (begin > range_first) {
      Block last;
      last.reset(1, n_in, n_out);
      sink->read_rows(begin - 1, 1, last.inputs.data(), last.outputs.data(), last.status.data(),
                      last.failures.data());
      if (!row_reproduces(*kernel, begin - 1, last, *sink)) {
        throw InputError(study.source_path + ": the stored sample " + std::to_string(begin - 1) +
                         " is not what this build computes for it (another h2vtol version, or a "
                         "damaged file): cannot resume; run the study again");
      }
    }
    Block b;
    for (uint64_t first = range_first; first < begin && !result.stop_met;) {
      const uint64_t n = std::min(block_end(first), begin) - first;
      b.reset(n, n_in, n_out);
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
      reduce_block(*kernel, first, n, b);
      merge(b);
      first += n;
      after_block(first);
    }
    if (result.stop_met) begin = stop_at;
    sink->continue_at(begin);
  }
  result.resumed_from = begin;

  // One block per slot of the loop (`blocks`, above), reused: memory does not grow with N.
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  ProgressMeter progress(options.progress, range_end - begin);
  uint64_t done = begin;
  if (begin == range_end) {
    result.completed = range_end;  // every row re-reduced (h2vtol merge)
  } else if (!result.stop_met) {
    const SampleLoop::BlockFunction consume = [&](int slot, uint64_t first, uint64_t n) {
      if (result.stop_met) return;  // in flight past the adaptive stop: not part of the run
      const Block& b = blocks[static_cast<size_t>(slot)];
      if (sink) {
        sink->block(first, n, b.inputs.data(), b.outputs.data(), b.status.data(),
                    b.failures.data());
      }
      merge(b);
      done += n;
      after_block(first + n);
      if (options.progress != ProgressStyle::none) progress.update(done - begin, elapsed());
    };
    if (dist) {
      result.completed = dist->coordinate(
          loop, range_end, block_end, evaluate, pack,
          [&](int slot, uint64_t first, uint64_t n, const unsigned char* data, size_t size) {
            Block& b = blocks[static_cast<size_t>(slot)];
            unpack_columns(data, size, n, n_in, n_out, b);
            reduce_block(*kernel, first, n, b);
          },
          consume, begin, options.stop, &halt);
    } else {
      result.completed = loop.run(
          range_end, block_end,
          [&](int slot, uint64_t first, uint64_t n) {
            compute_block(*kernel, first, n, blocks[static_cast<size_t>(slot)]);
          },
          consume, begin, options.stop, &halt);
    }
  }
  if (result.stop_met) {
    result.completed = stop_at;
    result.samples = stop_at;  // the run is the samples [0, stop_at)
    result.end_row = stop_at;
  } else if (rule.active && result.completed == result.samples) {
    result.stop_needed = std::isfinite(need_factor)
                             ? static_cast<uint64_t>(std::ceil(need_factor * static_cast<double>(result.samples)))
                             : 0;
  }
  result.interrupted = result.completed < result.end_row;
  result.seconds = elapsed();
  progress.finish(done - begin, result.seconds);
  set_p_success_interval(result, nested_p_output);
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
  char buf[512];
  // One line per bound that the interval [lo, hi] of `what` (value `value`) does not clear.
  auto gate = [&](bool has, const char* field, const std::string& what, const char* relation,
                  double limit, bool holds, double value, const std::string& unit, Interval ci,
                  const std::string& over) {
    if (!has || holds) return;
    std::snprintf(buf, sizeof buf, "%s%s %s %s not demonstrated: %.6g%s%s, 95 %% interval [%.6g, %.6g] %s\n",
                  field, what.c_str(), relation, exact_number_text(limit).c_str(), value,
                  unit.empty() ? "" : " ", unit.c_str(), ci.lo, ci.hi, over.c_str());
    *message += buf;
    ok = false;
  };
  const Expectations& e = study.expect;
  const std::string method = std::string("(") + interval_method_name(r.p_success_ci95_method) + ")";
  gate(e.has_p_success_min, "expect.p_success_min", "", "=", e.p_success_min,
       r.p_success_ci95.lo >= e.p_success_min, r.p_success(), "", r.p_success_ci95, method);
  gate(e.has_p_success_max, "expect.p_success_max", "", "=", e.p_success_max,
       r.p_success_ci95.hi <= e.p_success_max, r.p_success(), "", r.p_success_ci95, method);
  for (const OutputExpectation& x : e.outputs) {
    const int k = find_output(r, x.output);
    if (k < 0) continue;  // checked before the run (run_study)
    const OutputStatistics& o = r.outputs[static_cast<size_t>(k)];
    double value = 0.0;
    Interval ci{};
    statistic_with_interval(r, k, x.statistic, x.probability, &value, &ci);
    char what[160];
    if (x.statistic == StopStatistic::mean) {
      std::snprintf(what, sizeof what, " (line %d): mean of %s", x.line, x.output.c_str());
    } else {
      std::snprintf(what, sizeof what, " (line %d): %.6g quantile of %s", x.line, x.probability,
                    x.output.c_str());
    }
    const std::string over = "over " + std::to_string(o.moments.count) + " samples";
    gate(x.has_min, "expect.output", what, ">=", x.min, ci.lo >= x.min, value, o.unit, ci, over);
    gate(x.has_max, "expect.output", what, "<=", x.max, ci.hi <= x.max, value, o.unit, ci, over);
  }
  return ok;
}

void statistic_with_interval(const RunResult& r, int k, StopStatistic statistic, double probability,
                             double* value, Interval* ci) {
  const OutputStatistics& o = r.outputs[static_cast<size_t>(k)];
  if (statistic == StopStatistic::mean) {
    *value = o.moments.mean;
    *ci = output_mean_interval(r, k);
  } else {
    *value = o.sketch.quantile(probability);
    *ci = output_quantile_interval(r, k, probability);
  }
}

int find_output(const RunResult& r, const std::string& name) {
  for (size_t k = 0; k < r.outputs.size(); ++k) {
    if (r.outputs[k].name == name) return static_cast<int>(k);
  }
  return -1;
}

}  // namespace h2vtol
