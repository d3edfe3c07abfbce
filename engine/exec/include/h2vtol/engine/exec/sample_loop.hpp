#pragma once
// The one sample loop: sample indices [0, samples) in consecutive blocks, each block computed on
// any TBB thread and then consumed on one thread in index order. Memory is bounded (at most
// slots() blocks in flight; the caller's per-slot storage is reused) and every reduction that
// consume() does is deterministic: the same at any thread count. `h2vtol run` (every study kind)
// and `h2vtol optimize`'s inner evaluation use it.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>

namespace h2vtol {

class SampleLoop {
 public:
  // `threads` 0: all cores.
  explicit SampleLoop(int threads = 0);
  ~SampleLoop();
  SampleLoop(const SampleLoop&) = delete;
  SampleLoop& operator=(const SampleLoop&) = delete;

  int threads() const { return threads_; }
  // Blocks in flight at most: the number of per-slot buffers a caller needs.
  int slots() const { return 2 * threads_ + 1; }

  // compute(slot, first, n) for the block [first, first + n) in parallel, then
  // consume(slot, first, n) serially in increasing `first`; `slot` in [0, slots()) names the
  // storage the block may use until its consume returns. Blocks start at `begin` and have
  // `block` indices (the last one fewer), so a loop resumed at a block boundary has the blocks
  // of the uninterrupted one. An exception from either stops the loop and is rethrown.
  // When `*stop` becomes true no block is started any more; those in flight are computed and
  // consumed. Returns the end of the consumed range: `samples`, or less when stopped.
  using BlockFunction = std::function<void(int slot, uint64_t first, uint64_t n)>;
  uint64_t run(uint64_t samples, uint64_t block, const BlockFunction& compute,
               const BlockFunction& consume, uint64_t begin = 0,
               const std::atomic<bool>* stop = nullptr) const;
  // The same with the blocks given by `block_end(first)`: the end (> first, <= samples) of the
  // block that starts at `first`. `halt` (set by a consume, e.g. an adaptive stop) also stops
  // the loop; blocks already in flight are still consumed.
  using BlockEnd = std::function<uint64_t(uint64_t first)>;
  uint64_t run(uint64_t samples, const BlockEnd& block_end, const BlockFunction& compute,
               const BlockFunction& consume, uint64_t begin, const std::atomic<bool>* stop,
               const std::atomic<bool>* halt) const;

  // The same with the blocks given one by one by `next(&first, &n)` (false: no more), in any
  // order of `first`; consume() sees them in the order given. Called on one thread at a time;
  // it must not wait for a consume (engine/exec/distribution.hpp's worker feeds it this way).
  using NextBlock = std::function<bool(uint64_t* first, uint64_t* n)>;
  void run(const NextBlock& next, const BlockFunction& compute, const BlockFunction& consume) const;

  // Runs `f` inside this loop's arena (its thread count), e.g. a parallel pre-draw.
  void execute(const std::function<void()>& f) const;

 private:
  struct Arena;  // the TBB task arena of `threads_` threads
  int threads_;
  std::unique_ptr<Arena> arena_;
};

}  // namespace h2vtol
