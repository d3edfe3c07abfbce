// The MPI-free half of a run over many processes (engine/exec/distribution.hpp, issue 17): the
// sample loop fed block by block, the computing side (BlockWorker), and run_study through a
// distribution, with an in-process stand-in for the MPI ranks. The MPI transport itself is
// tested under mpirun (tests/mpi/mpi_runs.py, a build with H2VTOL_MPI).
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "h2vtol/engine/exec/distribution.hpp"
#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/exec/sample_loop.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol {
namespace {

// The value of sample j in these tests: any function of the index alone.
double value_of(uint64_t j) { return 1000.0 * static_cast<double>(j) + 0.25; }

TEST(RunSampleLoop, FedBlocksAreConsumedInTheOrderGiven) {
  const SampleLoop loop(2);
  const std::vector<std::pair<uint64_t, uint64_t>> given{{40, 10}, {0, 10}, {20, 5}, {10, 10}, {25, 15}};
  size_t next = 0;
  std::vector<std::vector<double>> slots(static_cast<size_t>(loop.slots()));
  std::vector<std::pair<uint64_t, uint64_t>> consumed;
  bool values_ok = true;
  loop.run(
      [&](uint64_t* first, uint64_t* n) {
        if (next == given.size()) return false;
        *first = given[next].first;
        *n = given[next].second;
        ++next;
        return true;
      },
      [&](int slot, uint64_t first, uint64_t n) {
        std::vector<double>& s = slots[static_cast<size_t>(slot)];
        s.resize(n);
        for (uint64_t j = 0; j < n; ++j) s[j] = value_of(first + j);
      },
      [&](int slot, uint64_t first, uint64_t n) {
        consumed.emplace_back(first, n);
        for (uint64_t j = 0; j < n; ++j) values_ok = values_ok && slots[static_cast<size_t>(slot)][j] == value_of(first + j);
      });
  EXPECT_EQ(consumed, given);
  EXPECT_TRUE(values_ok);
}

// A worker whose blocks hold value_of(index) as bytes.
struct ValueWorker {
  explicit ValueWorker(const SampleLoop& loop, int throw_at = -1, int sleep_ms = 0)
      : slots(static_cast<size_t>(loop.slots())),
        worker(
            loop,
            [this, throw_at, sleep_ms](int slot, uint64_t first, uint64_t n) {
              if (static_cast<int64_t>(first) == throw_at) throw std::runtime_error("block " + std::to_string(first));
              if (sleep_ms) std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
              std::vector<double>& s = slots[static_cast<size_t>(slot)];
              s.resize(n);
              for (uint64_t j = 0; j < n; ++j) s[j] = value_of(first + j);
            },
            [this](int slot, uint64_t, uint64_t n, std::vector<unsigned char>* bytes) {
              bytes->resize(n * sizeof(double));
              std::memcpy(bytes->data(), slots[static_cast<size_t>(slot)].data(), bytes->size());
            }) {}
  std::vector<std::vector<double>> slots;
  BlockWorker worker;
};

// Takes every block until the worker is idle (bounded: 30 s).
std::vector<BlockWorker::Done> take_all(BlockWorker& w) {
  std::vector<BlockWorker::Done> out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!w.idle() && std::chrono::steady_clock::now() < deadline) {
    BlockWorker::Done d;
    if (w.take(&d)) {
      out.push_back(std::move(d));
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  return out;
}

TEST(RunBlockWorker, ComputesTheBlocksGivenInTheOrderGiven) {
  const SampleLoop loop(2);
  ValueWorker v(loop);
  EXPECT_EQ(v.worker.capacity(), loop.slots());
  const std::vector<std::pair<uint64_t, uint64_t>> given{{64, 16}, {0, 32}, {32, 32}, {80, 3}};
  for (const auto& [first, n] : given) v.worker.give(first, n);
  EXPECT_LE(v.worker.outstanding(), given.size());
  v.worker.finish();
  const std::vector<BlockWorker::Done> done = take_all(v.worker);
  ASSERT_EQ(done.size(), given.size());
  for (size_t i = 0; i < done.size(); ++i) {
    EXPECT_EQ(done[i].first, given[i].first);
    EXPECT_EQ(done[i].n, given[i].second);
    ASSERT_EQ(done[i].bytes.size(), done[i].n * sizeof(double));
    for (uint64_t j = 0; j < done[i].n; ++j) {
      double x = 0.0;
      std::memcpy(&x, done[i].bytes.data() + j * sizeof(double), sizeof x);
      EXPECT_EQ(x, value_of(done[i].first + j));
    }
  }
  EXPECT_EQ(v.worker.outstanding(), 0u);
  EXPECT_EQ(v.worker.error(), nullptr);
}

TEST(RunBlockWorker, StopDropsTheBlocksNotStarted) {
  const SampleLoop loop(1);
  ValueWorker v(loop, -1, 5);  // 5 ms a block
  for (uint64_t k = 0; k < 200; ++k) v.worker.give(k, 1);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  v.worker.stop();
  const std::vector<BlockWorker::Done> done = take_all(v.worker);
  EXPECT_TRUE(v.worker.idle());
  EXPECT_LT(done.size(), 200u);  // 1 s of blocks: most were never started
  EXPECT_EQ(v.worker.outstanding(), 0u);
  for (size_t i = 0; i < done.size(); ++i) EXPECT_EQ(done[i].first, i);  // the ones done, in order
}

TEST(RunBlockWorker, AnErrorEndsItAndIsKept) {
  const SampleLoop loop(2);
  ValueWorker v(loop, 30);
  for (uint64_t k = 0; k < 60; k += 10) v.worker.give(k, 10);
  v.worker.finish();
  take_all(v.worker);
  ASSERT_NE(v.worker.error(), nullptr);
  try {
    std::rethrow_exception(v.worker.error());
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "block 30");
  }
}

// run_study through a distribution in one process: its share is one BlockWorker (the
// caller's slots are one process's), given the blocks pairwise swapped (1, 0, 3, 2, ...), so
// that they come back out of index order, as from several ranks, and are consumed in order.
class Scrambled final : public BlockDistribution {
 public:
  bool coordinator() const override { return true; }
  int processes() const override { return 2; }
  std::string failure() const override { return ""; }
  void serve(const SampleLoop&, const SampleLoop::BlockFunction&, const PackBlock&) override {
    throw std::logic_error("no worker here");
  }
  uint64_t coordinate(const SampleLoop& loop, uint64_t samples, const SampleLoop::BlockEnd& block_end,
                      const SampleLoop::BlockFunction& compute, const PackBlock& pack,
                      const UnpackBlock& unpack, const SampleLoop::BlockFunction& consume,
                      uint64_t begin, const std::atomic<bool>*, const std::atomic<bool>* halt) override {
    BlockWorker w(loop, compute, pack);
    std::vector<std::pair<uint64_t, uint64_t>> blocks;
    for (uint64_t first = begin; first < samples;) {
      const uint64_t end = std::min(block_end(first), samples);
      blocks.emplace_back(first, end - first);
      first = end;
    }
    for (size_t i = 0; i + 1 < blocks.size(); i += 2) std::swap(blocks[i], blocks[i + 1]);
    for (const auto& [first, n] : blocks) w.give(first, n);
    w.finish();
    std::vector<BlockWorker::Done> done = take_all(w);
    EXPECT_EQ(done.size(), blocks.size());
    std::map<uint64_t, BlockWorker::Done*> by_first;
    for (BlockWorker::Done& d : done) by_first[d.first] = &d;
    uint64_t consumed = begin;
    const int slot = loop.slots();
    for (auto& [first, d] : by_first) {
      if (halt && halt->load()) break;
      EXPECT_EQ(first, consumed);
      unpack(slot, first, d->n, d->bytes.data(), d->bytes.size());
      consume(slot, first, d->n);
      consumed += d->n;
    }
    blocks_ = blocks.size();
    return consumed;
  }
  size_t blocks_ = 0;
};

void expect_same_result(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.completed, b.completed);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.successes, b.successes);
  EXPECT_EQ(a.trials, b.trials);
  EXPECT_EQ(a.status_counts, b.status_counts);
  EXPECT_EQ(a.failure_counts, b.failure_counts);
  EXPECT_EQ(a.stop_met, b.stop_met);
  ASSERT_EQ(a.outputs.size(), b.outputs.size());
  for (size_t k = 0; k < a.outputs.size(); ++k) {
    // Bit for bit: the same merges in the same order.
    EXPECT_EQ(std::memcmp(&a.outputs[k].moments.mean, &b.outputs[k].moments.mean, sizeof(double)), 0) << a.outputs[k].name;
    EXPECT_EQ(std::memcmp(&a.outputs[k].moments.m2, &b.outputs[k].moments.m2, sizeof(double)), 0) << a.outputs[k].name;
    for (double q : {0.05, 0.5, 0.95}) {
      EXPECT_EQ(a.outputs[k].sketch.quantile(q), b.outputs[k].sketch.quantile(q)) << a.outputs[k].name;
    }
  }
  ASSERT_EQ(a.convergence.size(), b.convergence.size());
  for (size_t i = 0; i < a.convergence.size(); ++i) {
    EXPECT_EQ(a.convergence[i].samples, b.convergence[i].samples);
    EXPECT_EQ(a.convergence[i].p_success, b.convergence[i].p_success);
  }
}

// The study in one process, then through Scrambled: the same result; the first returned.
RunResult expect_same_spread(const std::string& study, const std::vector<Override>& sets,
                             uint64_t samples, uint64_t chunk) {
  const Study s = load_study(std::string(H2VTOL_SOURCE_DIR) + "/studies/" + study, sets);
  RunOptions o;
  o.samples = samples;
  o.threads = 2;
  o.chunk = chunk;
  const RunResult one = run_study(s, o);
  Scrambled two;
  o.distribution = &two;
  const RunResult spread = run_study(s, o);
  EXPECT_EQ(spread.processes, 2);
  EXPECT_GE(two.blocks_, 4u);
  expect_same_result(one, spread);
  return one;
}

TEST(RunDistributed, TheSameRunThroughADistributionOutOfOrder) {
  expect_same_spread("baseline.toml", {}, 20000, 1000);
}

TEST(RunDistributed, AnAdaptiveStopAtTheSameCheckpoint) {
  const RunResult one = expect_same_spread(
      "baseline.toml", {{"study.stop.p_success_half_width", "0.004"}, {"study.stop.every", "8192"}},
      200000, 2048);
  EXPECT_TRUE(one.stop_met);
  EXPECT_LT(one.completed, 200000u);
}

TEST(RunDistributed, ANestedRunThroughADistribution) { expect_same_spread("nested.toml", {}, 6, 1); }

}  // namespace
}  // namespace h2vtol
