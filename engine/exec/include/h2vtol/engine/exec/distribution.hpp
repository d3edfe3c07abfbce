#pragma once
// A run's blocks spread over processes (engine/mpi: MPI ranks; issue 17). The coordinator
// (rank 0) cuts [begin, samples) into exactly the blocks SampleLoop::run would, hands them out
// to every process (itself included) as they ask, collects each block's columns (packed by the
// process that computed it) and consumes them in index order: the consumer (run_study's merge
// and the results file) sees what one process would, so every dataset and statistic is
// bit-identical at any process count. Each process computes its blocks with its own SampleLoop
// (TBB threads). This header is MPI-free: run_study only sees the interface.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "h2vtol/engine/exec/sample_loop.hpp"

namespace h2vtol {

// The exit code of a run given up because a process was lost or failed (h2vtol's exit 8,
// cli_common.hpp; also MPI_Abort's, so that mpirun returns it).
inline constexpr int kRankLostExitCode = 8;

// A block's columns as bytes: pack(slot, first, n, &bytes) from the slot compute() filled;
// unpack(slot, first, n, data, size) into a slot, ready for consume().
using PackBlock = std::function<void(int slot, uint64_t first, uint64_t n, std::vector<unsigned char>* bytes)>;
using UnpackBlock =
    std::function<void(int slot, uint64_t first, uint64_t n, const unsigned char* data, size_t size)>;

class BlockDistribution {
 public:
  virtual ~BlockDistribution() = default;
  virtual bool coordinator() const = 0;
  virtual int processes() const = 0;
  // Coordinator: SampleLoop::run(samples, block_end, compute, consume, begin, stop, halt) over
  // every process. compute() and pack() run on this process's own share; consume() gets slot
  // loop.slots() (the caller holds loop.slots() + 1 slots), filled by unpack(). Returns the end
  // of the consumed range: `samples`, or less when stopped, halted or failed().
  virtual uint64_t coordinate(const SampleLoop& loop, uint64_t samples,
                              const SampleLoop::BlockEnd& block_end,
                              const SampleLoop::BlockFunction& compute, const PackBlock& pack,
                              const UnpackBlock& unpack, const SampleLoop::BlockFunction& consume,
                              uint64_t begin, const std::atomic<bool>* stop,
                              const std::atomic<bool>* halt) = 0;
  // Worker: computes and sends the blocks the coordinator hands out until it says the run is
  // over. Throws what compute() or pack() threw (after telling the coordinator).
  virtual void serve(const SampleLoop& loop, const SampleLoop::BlockFunction& compute,
                     const PackBlock& pack) = 0;
  // Why coordinate() returned early without stop or halt (a process silent past the timeout,
  // or an error on one): the message; empty otherwise.
  virtual std::string failure() const = 0;
};

// One process's computing side: a thread running `loop` over the blocks given to it (give()),
// in the order given, each packed into bytes as it is done (take()). The transport (MPI, or the
// coordinator's own share) feeds it from its own thread; nothing here blocks that thread for
// longer than a queue operation. One per process and loop: compute() fills the caller's
// per-slot storage, the slots of `loop`.
class BlockWorker {
 public:
  struct Done {
    uint64_t first = 0, n = 0;
    std::vector<unsigned char> bytes;
  };
  BlockWorker(const SampleLoop& loop, SampleLoop::BlockFunction compute, PackBlock pack);
  ~BlockWorker();  // stop() and join
  BlockWorker(const BlockWorker&) = delete;
  BlockWorker& operator=(const BlockWorker&) = delete;

  void give(uint64_t first, uint64_t n);
  // No more blocks: those given are computed, then the thread ends (idle() then holds).
  void finish();
  // Blocks given and not started are dropped; those being computed are finished.
  void stop();
  // A computed block (false: none ready now).
  bool take(Done* done);
  // Given and not yet taken.
  uint64_t outstanding() const;
  // The thread has ended and every computed block was taken.
  bool idle() const;
  // What compute or pack threw (then the thread has ended), or null.
  std::exception_ptr error() const;
  int capacity() const { return capacity_; }

 private:
  void work();

  const SampleLoop& loop_;
  SampleLoop::BlockFunction compute_;
  PackBlock pack_;
  int capacity_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::pair<uint64_t, uint64_t>> todo_;
  std::deque<Done> done_;
  uint64_t outstanding_ = 0;
  bool finishing_ = false;
  bool ended_ = false;
  std::exception_ptr error_;
  std::thread thread_;
};

}  // namespace h2vtol
