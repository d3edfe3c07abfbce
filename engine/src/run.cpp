#include "h2vtol/engine/run.hpp"

#include <tbb/concurrent_queue.h>
#include <tbb/info.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>

#include "h2vtol/engine/fields.hpp"
#include "h2vtol/engine/h5file.hpp"
#include "h2vtol/engine/sampling.hpp"
#include "h2vtol/models/error.hpp"

namespace h2vtol {
namespace {

constexpr uint64_t kStreamInner = 4;
constexpr uint64_t kStreamTurbulence = 5;  // transition: the Dryden seed of sample i
constexpr int kNestedExtraOutputs = 3;  // p_success, p_success_ci95_lo, p_success_ci95_hi

// Results of a block of consecutive samples, with the block's own statistics.
struct Block {
  uint64_t first = 0;
  uint64_t n = 0;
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

  void reset(uint64_t first_row, uint64_t rows, int n_inputs, int n_outputs) {
    first = first_row;
    n = rows;
    inputs.assign(static_cast<size_t>(n_inputs) * rows, 0.0);
    outputs.assign(static_cast<size_t>(n_outputs) * rows, 0.0);
    status.assign(rows, 0);
    failures.assign(rows, 0);
    moments.assign(static_cast<size_t>(n_outputs), Moments{});
    sketches.resize(static_cast<size_t>(n_outputs));
    for (QuantileSketch& s : sketches) s.clear();
    successes = trials = 0;
    status_counts.fill(0);
    failure_counts.fill(0);
  }
};

bool flown(SampleStatus s) {
  return s == SampleStatus::success || s == SampleStatus::criteria_failed;
}

// What one study kind needs to evaluate a sample.
class Evaluator {
 public:
  Evaluator(const Study& study, uint64_t samples, uint64_t seed) : study_(study), seed_(seed) {
    std::vector<int> design, flight;
    for (size_t k = 0; k < study.sampled.size(); ++k) {
      const bool is_design = study.run.kind == StudyKind::design_space ||
                             (study.run.kind == StudyKind::nested &&
                              study.sampled[k].stage == Stage::design);
      (is_design ? design : flight).push_back(static_cast<int>(k));
    }
    switch (study.run.kind) {
      case StudyKind::design_space:
        outer_ = std::make_unique<StudySampler>(study, design, samples, seed);
        break;
      case StudyKind::reliability:
      case StudyKind::transition:
        outer_ = std::make_unique<StudySampler>(study, flight, samples, seed);
        break;
      case StudyKind::nested:
        outer_ = std::make_unique<StudySampler>(study, design, samples, seed);
        flight_fields_ = flight;
        break;
      case StudyKind::sizing:
        throw InputError(study.source_path + ": study.kind = \"sizing\" has nothing to sample: " +
                         "use `h2vtol size`, or set study.kind to design_space, reliability or nested");
    }
    for (const SampledField& sf : study.sampled) {
      atmosphere_sampled_ = atmosphere_sampled_ || sf.path.starts_with("atmosphere.");
    }
    air_ = study_air(study);
    if (study.flight.transition_model == TransitionModel::simulated &&
        (study.run.kind == StudyKind::design_space || study.run.kind == StudyKind::nested)) {
      throw InputError(study.source_path + ": mission.transition_model = \"simulated\" sizes each "
                       "design with repeated 6-DOF transitions; it is available for sizing, "
                       "reliability and transition studies, not " + std::string(study_kind_name(study.run.kind)));
    }
    if (study.run.kind == StudyKind::reliability || study.run.kind == StudyKind::transition) {
      nominal_ = size_nominal(study);
      if (nominal_.sizing.status != SizingStatus::converged) {
        throw InputError(study.source_path + ": the nominal design does not size (status " +
                         std::string(sizing_status_name(nominal_.sizing.status)) +
                         "); `h2vtol size` shows why");
      }
    }
  }

  int inputs() const { return outer_->dimensions(); }
  // Per-sample outputs of the kind (transition: its own set), then nested's extras.
  int base_outputs() const {
    return study_.run.kind == StudyKind::transition ? kTransitionOutputCount : kOutputCount;
  }
  int outputs() const {
    return base_outputs() + (study_.run.kind == StudyKind::nested ? kNestedExtraOutputs : 0);
  }
  const NominalDesign& nominal() const { return nominal_; }
  const StudySampler& outer() const { return *outer_; }

  void compute(Block& b) const {
    const int d = inputs();
    const int k_out = outputs();
    const int k_base = base_outputs();
    ScratchValues scratch(d);
    double* v = scratch.data();
    for (uint64_t j = 0; j < b.n; ++j) {
      const uint64_t index = b.first + j;
      outer_->draw(index, v);
      for (int k = 0; k < d; ++k) b.inputs[static_cast<size_t>(k) * b.n + j] = v[k];
      SampleResult r;
      double extra[kNestedExtraOutputs] = {0, 0, 0};
      if (study_.run.kind == StudyKind::reliability) {
        ModelParams p = nominal_.params;
        r = outer_->apply(v, p) ? fly_design(p, nominal_, air_of(p)) : out_of_range_sample();
        ++b.trials;
        if (r.status == SampleStatus::success) ++b.successes;
      } else if (study_.run.kind == StudyKind::transition) {
        ModelParams p = nominal_.params;
        r = outer_->apply(v, p) ? fly_transition(p, nominal_, stream_key(seed_, kStreamTurbulence, index))
                                : out_of_range_sample();
        ++b.trials;
        if (r.status == SampleStatus::success) ++b.successes;
      } else {
        ModelParams p = study_;
        r = outer_->apply(v, p) ? size_design(p, air_of(p)) : out_of_range_sample();
        if (study_.run.kind == StudyKind::design_space) {
          ++b.trials;
          if (r.status == SampleStatus::success) ++b.successes;
        } else {
          fly_inner(p, index, r, extra, b);
        }
      }
      for (int k = 0; k < k_base; ++k) b.outputs[static_cast<size_t>(k) * b.n + j] = r.outputs[k];
      for (int k = k_base; k < k_out; ++k) {
        b.outputs[static_cast<size_t>(k) * b.n + j] = extra[k - k_base];
      }
      b.status[j] = static_cast<uint8_t>(r.status);
      b.failures[j] = r.failures;
      ++b.status_counts[static_cast<int>(r.status)];
      for (int bit = 0; bit < kFailureBitCount; ++bit) {
        if (r.failures & (1u << bit)) ++b.failure_counts[bit];
      }
      if (flown(r.status)) {
        for (int k = 0; k < k_base; ++k) {
          b.moments[k].add(r.outputs[k]);
          b.sketches[k].add(r.outputs[k]);
        }
      }
      for (int k = k_base; k < k_out; ++k) {  // nested: every design's p_success
        b.moments[k].add(extra[k - k_base]);
        b.sketches[k].add(extra[k - k_base]);
      }
    }
  }

 private:
  // nested: the design `p` (sized into r) flown by its own inner reliability sample.
  void fly_inner(const ModelParams& p, uint64_t design_index, SampleResult& r, double* extra,
                 Block& b) const {
    const uint64_t inner = static_cast<uint64_t>(study_.run.inner_samples);
    uint64_t ok = 0;
    if (r.status == SampleStatus::success || r.status == SampleStatus::criteria_failed) {
      NominalDesign design{p, {}, r.outputs[static_cast<int>(Output::hydrogen_loaded_kg)]};
      const StudySampler sampler(study_, flight_fields_, inner,
                                 stream_key(seed_, kStreamInner, design_index));
      ScratchValues scratch(sampler.dimensions());
      double* v = scratch.data();
      for (uint64_t i = 0; i < inner; ++i) {
        sampler.draw(i, v);
        ModelParams q = p;
        const SampleResult f =
            sampler.apply(v, q) ? fly_design(q, design, air_of(q)) : out_of_range_sample();
        if (f.status == SampleStatus::success) ++ok;
      }
    }
    b.trials += inner;
    b.successes += ok;
    const Interval ci = wilson_interval(ok, inner);
    extra[0] = static_cast<double>(ok) / static_cast<double>(inner);
    extra[1] = ci.lo;
    extra[2] = ci.hi;
  }

  Air air_of(const ModelParams& p) const { return atmosphere_sampled_ ? study_air(p) : air_; }

  const Study& study_;
  uint64_t seed_;
  bool atmosphere_sampled_ = false;
  Air air_{};
  std::unique_ptr<StudySampler> outer_;
  std::vector<int> flight_fields_;
  NominalDesign nominal_{};
};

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

RunResult run_study(const Study& study, const RunOptions& options) {
  RunResult result;
  result.kind = study.run.kind;
  result.samples = options.samples ? options.samples : static_cast<uint64_t>(study.run.samples);
  result.seed = options.has_seed ? options.seed : static_cast<uint64_t>(study.run.seed);
  const int cores = tbb::info::default_concurrency();
  result.threads = options.threads > 0 ? options.threads : cores;
  if (options.chunk < 1) throw InputError("--chunk must be >= 1");

  const Evaluator evaluator(study, result.samples, result.seed);
  if (study.run.kind == StudyKind::reliability || study.run.kind == StudyKind::transition) {
    result.has_nominal = true;
    result.nominal = evaluator.nominal().sizing;
  }
  const int n_in = evaluator.inputs();
  const int n_out = evaluator.outputs();
  for (int k = 0; k < n_out; ++k) {
    OutputStatistics o;
    if (study.run.kind == StudyKind::transition) {
      o.name = transition_output_name(k);
      o.unit = transition_output_unit(k);
    } else if (k < kOutputCount) {
      o.name = output_name(k);
      o.unit = output_unit(k);
    } else {
      static const char* kExtra[kNestedExtraOutputs] = {"p_success", "p_success_ci95_lo",
                                                        "p_success_ci95_hi"};
      o.name = kExtra[k - kOutputCount];
      o.unit = "-";
    }
    result.outputs.push_back(std::move(o));
  }

  uint64_t chunk = options.chunk;
  if (study.run.kind == StudyKind::nested) {
    chunk = std::max<uint64_t>(1, options.chunk / static_cast<uint64_t>(study.run.inner_samples));
  }
  if (study.run.kind == StudyKind::transition) {
    // A transition is ~10^4 RK4 steps (tens of milliseconds, 3x longer when it never reaches
    // cruise): one sample per block at the default chunk (chunk / 4096) keeps the threads
    // balanced; 8 per block measured 67 % parallel efficiency on 2 cores, 1 per block 98 %.
    chunk = std::max<uint64_t>(1, options.chunk / 4096);
  }

  // The names of /status codes and /failure_modes bits (index = code, bit).
  std::vector<std::string> status_names, bit_names;
  for (int s = 0; s < kStatusCount; ++s) status_names.emplace_back(status_name(s));
  for (int b = 0; b < kFailureBitCount; ++b) bit_names.emplace_back(failure_bit_name(b));

  std::unique_ptr<H5ResultWriter> writer;
  if (!options.out_path.empty()) {
    std::vector<H5Column> inputs, outputs;
    for (int k : evaluator.outer().fields()) {
      const SampledField& sf = study.sampled[k];
      H5Column c{sf.path, std::string(sf.field->unit), {}};
      c.extra_string_attrs = {"distribution", distribution_kind_name(sf.distribution.kind)};
      if (sf.field->type == FieldType::choice) {
        std::string names;
        for (size_t i = 0; i < sf.field->choices.size(); ++i) {
          names += (i ? "," : "") + std::string(sf.field->choices[i]);
        }
        c.extra_string_attrs.push_back("choices");
        c.extra_string_attrs.push_back(names);
      }
      inputs.push_back(std::move(c));
    }
    for (const OutputStatistics& o : result.outputs) outputs.push_back({o.name, o.unit, {}});
    // HDF5 chunks of 65536 rows (512 KiB of float64), whatever the block size.
    writer = std::make_unique<H5ResultWriter>(options.out_path, result.samples, uint64_t{1} << 16,
                                              options.compress, inputs, outputs, status_names,
                                              bit_names);
  }

  // Block pool: at most `tokens` blocks in flight, reused, so memory does not grow with N.
  const size_t tokens = static_cast<size_t>(2 * result.threads + 1);
  std::vector<std::unique_ptr<Block>> blocks;
  tbb::concurrent_queue<Block*> pool;
  for (size_t t = 0; t < tokens; ++t) {
    blocks.push_back(std::make_unique<Block>());
    pool.push(blocks.back().get());
  }

  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  double last_progress = -1.0;
  uint64_t next = 0;
  uint64_t done = 0;
  tbb::task_arena arena(result.threads);
  arena.execute([&] {
    tbb::parallel_pipeline(
        tokens,
        tbb::make_filter<void, Block*>(
            tbb::filter_mode::serial_in_order,
            [&](tbb::flow_control& fc) -> Block* {
              if (next >= result.samples) {
                fc.stop();
                return nullptr;
              }
              Block* b = nullptr;
              if (!pool.try_pop(b)) {  // cannot happen (tokens == pool size); stay safe anyway
                blocks.push_back(std::make_unique<Block>());
                b = blocks.back().get();
              }
              const uint64_t rows = std::min(chunk, result.samples - next);
              b->reset(next, rows, n_in, n_out);
              next += rows;
              return b;
            }) &
            tbb::make_filter<Block*, Block*>(tbb::filter_mode::parallel,
                                             [&](Block* b) {
                                               evaluator.compute(*b);
                                               return b;
                                             }) &
            tbb::make_filter<Block*, void>(
                tbb::filter_mode::serial_in_order, [&](Block* b) {
                  if (writer) {
                    writer->write_block(b->first, b->n, b->inputs.data(), b->outputs.data(),
                                        b->status.data(), b->failures.data());
                  }
                  for (int k = 0; k < n_out; ++k) {
                    result.outputs[k].moments.merge(b->moments[k]);
                    result.outputs[k].sketch.merge(b->sketches[k]);
                  }
                  result.successes += b->successes;
                  result.trials += b->trials;
                  for (int s = 0; s < kStatusCount; ++s) result.status_counts[s] += b->status_counts[s];
                  for (int f = 0; f < kFailureBitCount; ++f) result.failure_counts[f] += b->failure_counts[f];
                  done += b->n;
                  pool.push(b);
                  if (options.progress) {
                    const double t = elapsed();
                    if (t - last_progress > 0.2) {
                      print_progress(done, result.samples, t, false);
                      last_progress = t;
                    }
                  }
                }));
  });
  result.seconds = elapsed();
  if (options.progress) print_progress(done, result.samples, result.seconds, true);
  result.wilson = wilson_interval(result.successes, result.trials);
  result.clopper_pearson = clopper_pearson_interval(result.successes, result.trials);

  if (writer) {
    writer->root_string_attribute("h2vtol_version", H2VTOL_VERSION);
    writer->root_string_attribute("format_version", "1.0");
    writer->root_string_attribute("study_toml", study_to_toml(study));
    writer->root_string_attribute("study_name", study.name);
    writer->root_string_attribute("study_kind", study_kind_name(study.run.kind));
    writer->root_uint64_attribute("seed", result.seed);
    writer->root_string_attribute("sampler", sampler_kind_name(study.run.sampler));
    writer->root_uint64_attribute("samples", result.samples);
    if (study.run.kind == StudyKind::nested) {
      writer->root_uint64_attribute("inner_samples", static_cast<uint64_t>(study.run.inner_samples));
    }
    writer->root_string_attribute("created_utc", utc_now());
    writer->dataset("/summary/p_success", {result.p_success()},
                    {"units", "-", "meaning",
                     study.run.kind == StudyKind::nested
                         ? "share of all inner flights (every design) that succeeded"
                         : "share of samples with status success"});
    writer->dataset("/summary/p_success_ci95", {result.wilson.lo, result.wilson.hi},
                    {"units", "-", "method", "Wilson score, 95 %"});
    writer->dataset("/summary/p_success_ci95_clopper_pearson",
                    {result.clopper_pearson.lo, result.clopper_pearson.hi},
                    {"units", "-", "method", "Clopper-Pearson exact, 95 %"});
    writer->dataset_u64("/summary/trials", {result.trials});
    writer->dataset_u64("/summary/successes", {result.successes});
    std::vector<uint64_t> status_counts(result.status_counts.begin(), result.status_counts.end());
    std::vector<uint64_t> failure_counts(result.failure_counts.begin(), result.failure_counts.end());
    writer->dataset_u64("/summary/status_counts", status_counts, status_names);
    writer->dataset_u64("/summary/failure_mode_counts", failure_counts, bit_names);
    const std::vector<double> probs(kSummaryQuantiles.begin(), kSummaryQuantiles.end());
    for (const OutputStatistics& o : result.outputs) {
      const std::string g = "/summary/outputs/" + o.name + "/";
      writer->dataset(g + "count", {static_cast<double>(o.moments.count)}, {"units", "-"});
      writer->dataset(g + "mean", {o.moments.mean}, {"units", o.unit});
      writer->dataset(g + "std", {o.moments.std()}, {"units", o.unit});
      writer->dataset(g + "min", {o.moments.count ? o.moments.min : 0.0}, {"units", o.unit});
      writer->dataset(g + "max", {o.moments.count ? o.moments.max : 0.0}, {"units", o.unit});
      std::vector<double> q;
      for (double p : probs) q.push_back(o.sketch.quantile(p));
      writer->dataset(g + "quantiles", q, {"units", o.unit}, "probabilities", probs);
    }
    writer->commit();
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

std::string run_summary_text(const Study& study, const RunResult& r) {
  std::string out;
  char buf[512];
  std::snprintf(buf, sizeof buf, "h2vtol run: %s (%s, %s, seed %llu): %llu %s in %.2f s on %d thread%s (%.3g per s)\n",
                study.name.c_str(), study_kind_name(r.kind), sampler_kind_name(study.run.sampler),
                static_cast<unsigned long long>(r.seed), static_cast<unsigned long long>(r.samples),
                r.kind == StudyKind::nested ? "designs" : "samples", r.seconds, r.threads,
                r.threads == 1 ? "" : "s", r.seconds > 0 ? static_cast<double>(r.samples) / r.seconds : 0.0);
  out += buf;
  if (r.has_nominal) {
    std::snprintf(buf, sizeof buf, "nominal design: %.4f kg takeoff, %.5f kg hydrogen loaded (sized in %d iterations)\n",
                  r.nominal.masses.total_kg, r.nominal.masses.hydrogen_kg, r.nominal.iterations);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "P(success) = %.5f  95%% CI [%.5f, %.5f] (Wilson), [%.5f, %.5f] (Clopper-Pearson), %llu of %llu%s\n",
                r.p_success(), r.wilson.lo, r.wilson.hi, r.clopper_pearson.lo, r.clopper_pearson.hi,
                static_cast<unsigned long long>(r.successes), static_cast<unsigned long long>(r.trials),
                r.kind == StudyKind::nested ? " inner flights" : "");
  out += buf;
  out += "status:";
  for (int s = 0; s < kStatusCount; ++s) {
    if (r.status_counts[s]) {
      std::snprintf(buf, sizeof buf, " %s %llu;", std::string(status_name(s)).c_str(),
                    static_cast<unsigned long long>(r.status_counts[s]));
      out += buf;
    }
  }
  out += "\nfailure modes:";
  bool any = false;
  for (int f = 0; f < kFailureBitCount; ++f) {
    if (r.failure_counts[f]) {
      std::snprintf(buf, sizeof buf, " %s %llu (%.3f %%);", std::string(failure_bit_name(f)).c_str(),
                    static_cast<unsigned long long>(r.failure_counts[f]),
                    100.0 * static_cast<double>(r.failure_counts[f]) / static_cast<double>(r.samples));
      out += buf;
      any = true;
    }
  }
  out += any ? "\n" : " none\n";
  std::snprintf(buf, sizeof buf, "%-24s %8s %12s %12s %12s %12s %12s %12s\n", "output", "unit", "mean", "std", "q05", "q50", "q95", "q99");
  out += buf;
  for (const OutputStatistics& o : r.outputs) {
    std::snprintf(buf, sizeof buf, "%-24s %8s %12.6g %12.6g %12.6g %12.6g %12.6g %12.6g\n", o.name.c_str(), o.unit.c_str(),
                  o.moments.mean, o.moments.std(), o.sketch.quantile(0.05), o.sketch.quantile(0.5),
                  o.sketch.quantile(0.95), o.sketch.quantile(0.99));
    out += buf;
  }
  return out;
}

}  // namespace h2vtol
