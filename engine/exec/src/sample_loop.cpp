#include "h2vtol/engine/exec/sample_loop.hpp"

#include "h2vtol/engine/exec/tsan.hpp"

#include <tbb/concurrent_queue.h>
#include <tbb/info.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <vector>

namespace h2vtol {

struct SampleLoop::Arena {
  explicit Arena(int threads) : arena(threads) {}
  tbb::task_arena arena;
};

SampleLoop::SampleLoop(int threads)
    : threads_(threads > 0 ? threads : tbb::info::default_concurrency()),
      arena_(std::make_unique<Arena>(threads_)) {}

SampleLoop::~SampleLoop() = default;

void SampleLoop::execute(const std::function<void()>& f) const {
  tsan::release();
  arena_->arena.execute(f);
  tsan::acquire();
}

uint64_t SampleLoop::run(uint64_t samples, uint64_t block, const BlockFunction& compute,
                         const BlockFunction& consume, uint64_t begin,
                         const std::atomic<bool>* stop) const {
  block = std::max<uint64_t>(block, 1);
  return run(
      samples, [&](uint64_t first) { return first + std::min(block, samples - first); }, compute,
      consume, begin, stop, nullptr);
}

uint64_t SampleLoop::run(uint64_t samples, const BlockEnd& block_end, const BlockFunction& compute,
                         const BlockFunction& consume, uint64_t begin,
                         const std::atomic<bool>* stop, const std::atomic<bool>* halt) const {
  uint64_t next = begin;
  uint64_t consumed = begin;
  run(
      [&](uint64_t* first, uint64_t* n) {
        if (next >= samples || (stop && stop->load(std::memory_order_relaxed)) ||
            (halt && halt->load(std::memory_order_relaxed))) {
          return false;
        }
        const uint64_t end = std::clamp(block_end(next), next + 1, samples);
        *first = next;
        *n = end - next;
        next = end;
        return true;
      },
      compute,
      [&](int slot, uint64_t first, uint64_t n) {
        consume(slot, first, n);
        consumed = first + n;
      });
  return consumed;
}

void SampleLoop::run(const NextBlock& next_block, const BlockFunction& compute,
                     const BlockFunction& consume) const {
  struct Token {
    int slot;
    uint64_t first;
    uint64_t n;
  };
  const int tokens = slots();
  // Free slots: a block takes one when it starts and gives it back after its consume.
  tbb::concurrent_queue<int> free_slots;
  for (int s = 0; s < tokens; ++s) free_slots.push(s);
  std::vector<Token> storage(static_cast<size_t>(tokens));
  tsan::release();
  arena_->arena.execute([&] {
    tbb::parallel_pipeline(
        static_cast<size_t>(tokens),
        tbb::make_filter<void, Token*>(
            tbb::filter_mode::serial_in_order,
            [&](tbb::flow_control& fc) -> Token* {
              tsan::acquire();
              uint64_t first = 0, n = 0;
              if (!next_block(&first, &n)) {
                fc.stop();
                tsan::release();
                return nullptr;
              }
              int slot = 0;
              // Never empty: the pipeline has as many tokens as slots.
              while (!free_slots.try_pop(slot)) {
              }
              Token* t = &storage[static_cast<size_t>(slot)];
              *t = {slot, first, n};
              tsan::release();
              return t;
            }) &
            tbb::make_filter<Token*, Token*>(tbb::filter_mode::parallel,
                                             [&](Token* t) {
                                               tsan::acquire();
                                               compute(t->slot, t->first, t->n);
                                               tsan::release();
                                               return t;
                                             }) &
            tbb::make_filter<Token*, void>(tbb::filter_mode::serial_in_order, [&](Token* t) {
              tsan::acquire();
              consume(t->slot, t->first, t->n);
              tsan::release();
              free_slots.push(t->slot);
            }));
  });
  tsan::acquire();
}

}  // namespace h2vtol
