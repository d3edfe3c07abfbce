#include "h2vtol/engine/mpi/session.hpp"

#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <list>
#include <map>
#include <stdexcept>
#include <vector>


namespace h2vtol::mpi {
namespace {

using Clock = std::chrono::steady_clock;

// Message tags. Every message between two ranks is matched in the order it was sent (MPI's
// non-overtaking rule): a rank's results come before its kBye.
enum Tag : int {
  kJob = 11,        // 0 -> r: u8 1 (a run: u64 samples, seed, chunk, first, end; the study TOML) or u8 0
  kWork = 12,       // 0 -> r: u64 pairs (first, n) of blocks to compute; none: the run is over
  kResult = 13,     // r -> 0: u64 first, n, then the block's packed columns
  kHeartbeat = 14,  // both ways, empty: still here
  kError = 15,      // r -> 0: what failed on r (text)
  kBye = 16,        // r -> 0: r has sent everything and computes nothing more
  kReady = 17,      // r -> 0: u64 capacity (blocks it takes at once)
};

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// How often a rank says it is alive: a quarter of the timeout, between 50 ms and 10 s.
double heartbeat_interval(double timeout_s) { return std::clamp(timeout_s / 4.0, 0.05, 10.0); }

// Sleeps while nothing happens: 100 us, growing to 2 ms (a polling rank costs no core).
struct Backoff {
  int idle = 0;
  void reset() { idle = 0; }
  void wait() {
    const int us = std::min(2000, 100 << std::min(idle, 5));
    ++idle;
    std::this_thread::sleep_for(std::chrono::microseconds(us));
  }
};

void put_u64(std::vector<unsigned char>* b, uint64_t v) {
  const size_t at = b->size();
  b->resize(at + sizeof v);
  std::memcpy(b->data() + at, &v, sizeof v);
}

uint64_t get_u64(const std::vector<unsigned char>& b, size_t at) {
  uint64_t v = 0;
  if (at + sizeof v > b.size()) throw std::runtime_error("a short MPI message");
  std::memcpy(&v, b.data() + at, sizeof v);
  return v;
}

int message_size(size_t size) {
  if (size > static_cast<size_t>(INT_MAX)) {
    throw std::runtime_error("a block of " + std::to_string(size) +
                             " bytes is too large for one MPI message: use a smaller --chunk");
  }
  return static_cast<int>(size);
}

void send(int dest, int tag, const std::vector<unsigned char>& bytes) {
  MPI_Send(bytes.data(), message_size(bytes.size()), MPI_BYTE, dest, tag, MPI_COMM_WORLD);
}

// A message waiting from `source` (MPI_ANY_SOURCE: any), received whole.
bool receive(int source, int* from, int* tag, std::vector<unsigned char>* bytes) {
  int flag = 0;
  MPI_Status st;
  MPI_Iprobe(source, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
  if (!flag) return false;
  int count = 0;
  MPI_Get_count(&st, MPI_BYTE, &count);
  bytes->resize(static_cast<size_t>(count));
  MPI_Recv(bytes->data(), count, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  *from = st.MPI_SOURCE;
  *tag = st.MPI_TAG;
  return true;
}

std::string what_of(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "an unknown exception";
  }
}

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

// A worker that has heard nothing from rank 0 within the timeout ends the whole job.
[[noreturn]] void abort_rank_0_silent(int rank, double timeout_s) {
  std::fprintf(stderr, "h2vtol run (rank %d): nothing from rank 0 for %s s (run --mpi-timeout): "
               "ending the job\n", rank, seconds_text(timeout_s).c_str());
  std::fflush(stderr);
  MPI_Abort(MPI_COMM_WORLD, kRankLostExitCode);
  std::abort();  // MPI_Abort does not return
}

}  // namespace

bool launched() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

// Both sides of a distributed run (engine/exec/distribution.hpp): rank 0 coordinates, every
// other rank serves.
class Distribution final : public BlockDistribution {
 public:
  Distribution(int rank, int size, double timeout_s)
      : rank_(rank), size_(size), timeout_s_(timeout_s), peers_(static_cast<size_t>(size)) {
    for (Peer& p : peers_) p.heard = Clock::now();
  }

  bool coordinator() const override { return rank_ == 0; }
  int processes() const override { return size_; }
  std::string failure() const override { return failure_; }
  // Every rank has said kBye: none computes or sends any more.
  bool drained() const { return drained_; }
  // The run was left (stopped by a signal, a rank lost or failed) without waiting for the
  // ranks: the job is ended by MPI_Abort.
  bool abandoned() const { return abandoned_; }

  uint64_t coordinate(const SampleLoop& loop, uint64_t samples, const SampleLoop::BlockEnd& block_end,
                      const SampleLoop::BlockFunction& compute, const PackBlock& pack,
                      const UnpackBlock& unpack, const SampleLoop::BlockFunction& consume,
                      uint64_t begin, const std::atomic<bool>* stop,
                      const std::atomic<bool>* halt) override;
  void serve(const SampleLoop& loop, const SampleLoop::BlockFunction& compute,
             const PackBlock& pack) override;
  // Rank 0, the run over (or never started): every rank told so, and waited for (its results
  // discarded) until it says kBye or the timeout passes.
  void end_job();

 private:
  struct Peer {
    bool ready = false;    // kReady came: it takes blocks
    bool stopped = false;  // told that the run is over
    bool bye = false;
    int capacity = 0;
    uint64_t outstanding = 0;  // blocks given, results not yet come
    Clock::time_point heard;
  };
  void tell_stop(int r) {
    Peer& p = peers_[static_cast<size_t>(r)];
    if (p.stopped) return;
    send(r, kWork, {});
    p.stopped = true;
  }
  // The first rank silent past the timeout (not yet kBye), or 0.
  int silent_rank() const {
    for (int r = 1; r < size_; ++r) {
      const Peer& p = peers_[static_cast<size_t>(r)];
      if (!p.bye && seconds_since(p.heard) > timeout_s_) return r;
    }
    return 0;
  }
  bool all_bye() const {
    for (int r = 1; r < size_; ++r) {
      if (!peers_[static_cast<size_t>(r)].bye) return false;
    }
    return true;
  }

  int rank_, size_;
  double timeout_s_;
  std::vector<Peer> peers_;  // [rank]; rank 0's unused
  std::string failure_;
  bool drained_ = false;
  bool abandoned_ = false;
};

uint64_t Distribution::coordinate(const SampleLoop& loop, uint64_t samples,
                                  const SampleLoop::BlockEnd& block_end,
                                  const SampleLoop::BlockFunction& compute, const PackBlock& pack,
                                  const UnpackBlock& unpack, const SampleLoop::BlockFunction& consume,
                                  uint64_t begin, const std::atomic<bool>* stop,
                                  const std::atomic<bool>* halt) {
  const int consume_slot = loop.slots();
  BlockWorker local(loop, compute, pack);  // rank 0's own share
  for (Peer& p : peers_) p.heard = Clock::now();
  // Blocks come back in any order; they are consumed in index order from here.
  std::map<uint64_t, std::pair<uint64_t, std::vector<unsigned char>>> ready;
  uint64_t next = begin, consumed = begin;
  uint64_t in_flight = 0;  // blocks handed out and not yet consumed
  uint64_t capacity = static_cast<uint64_t>(local.capacity());
  bool stopping = false;
  const auto halted = [&] { return halt && halt->load(std::memory_order_relaxed); };
  const auto stop_all = [&] {
    for (int r = 1; r < size_; ++r) tell_stop(r);
    local.stop();
    stopping = true;
  };
  // The next block, cut as SampleLoop::run cuts it.
  const auto cut = [&](uint64_t* first, uint64_t* n) {
    const uint64_t end = std::clamp(block_end(next), next + 1, samples);
    *first = next;
    *n = end - next;
    next = end;
  };
  const auto give_up = [&](std::string why) {
    failure_ = std::move(why);
    abandoned_ = true;
    local.stop();
    return consumed;
  };
  Backoff backoff;
  std::vector<unsigned char> msg;
  std::vector<unsigned char> work;
  for (;;) {
    bool progress = false;
    int from = 0, tag = 0;
    while (receive(MPI_ANY_SOURCE, &from, &tag, &msg)) {
      progress = true;
      Peer& p = peers_[static_cast<size_t>(from)];
      p.heard = Clock::now();
      if (tag == kReady) {
        p.ready = true;
        p.capacity = static_cast<int>(get_u64(msg, 0));
        capacity += static_cast<uint64_t>(p.capacity);
      } else if (tag == kResult) {
        const uint64_t first = get_u64(msg, 0), n = get_u64(msg, 8);
        --p.outstanding;
        if (!halted()) {
          ready.emplace(first, std::make_pair(n, std::vector<unsigned char>(msg.begin() + 16, msg.end())));
        }
      } else if (tag == kError) {
        return give_up("rank " + std::to_string(from) + ": " + std::string(msg.begin(), msg.end()));
      } else if (tag == kBye) {
        p.bye = true;
      }
    }
    if (const std::exception_ptr e = local.error()) return give_up("rank 0: " + what_of(e));
    BlockWorker::Done d;
    while (local.take(&d)) {
      progress = true;
      if (!halted()) ready.emplace(d.first, std::make_pair(d.n, std::move(d.bytes)));
    }
    // In index order, as one process consumes them.
    for (auto it = ready.find(consumed); it != ready.end() && !halted(); it = ready.find(consumed)) {
      const uint64_t n = it->second.first;
      unpack(consume_slot, consumed, n, it->second.second.data(), it->second.second.size());
      consume(consume_slot, consumed, n);
      consumed += n;
      --in_flight;
      ready.erase(it);
      progress = true;
    }
    if (stop && stop->load(std::memory_order_relaxed)) {
      // SIGINT, SIGTERM (mpirun sends it to every rank when one dies or it is stopped): the
      // other ranks are going too; what is consumed is suspended at once, no rank waited for.
      stop_all();
      abandoned_ = true;
      return consumed;
    }
    if (!stopping && (halted() || consumed >= samples)) stop_all();
    if (stopping) {
      if (all_bye() && local.idle()) {
        drained_ = true;
        return consumed;
      }
    } else {
      // Blocks to whoever has room, at most 2x every rank's capacity ahead of the consumed
      // index (memory is bounded when one rank is slow).
      const uint64_t window = 2 * capacity;
      while (next < samples && in_flight < window &&
             local.outstanding() < static_cast<uint64_t>(local.capacity())) {
        uint64_t first = 0, n = 0;
        cut(&first, &n);
        local.give(first, n);
        ++in_flight;
        progress = true;
      }
      for (int r = 1; r < size_; ++r) {
        Peer& p = peers_[static_cast<size_t>(r)];
        if (!p.ready) continue;
        work.clear();
        while (next < samples && in_flight < window && p.outstanding < static_cast<uint64_t>(p.capacity)) {
          uint64_t first = 0, n = 0;
          cut(&first, &n);
          put_u64(&work, first);
          put_u64(&work, n);
          ++p.outstanding;
          ++in_flight;
        }
        if (!work.empty()) {
          send(r, kWork, work);
          progress = true;
        }
      }
    }
    if (const int r = silent_rank()) {
      return give_up("rank " + std::to_string(r) + " sent nothing for " + seconds_text(timeout_s_) +
                     " s (run --mpi-timeout): lost, or stopped");
    }
    if (progress) {
      backoff.reset();
    } else {
      backoff.wait();
    }
  }
}

void Distribution::serve(const SampleLoop& loop, const SampleLoop::BlockFunction& compute,
                         const PackBlock& pack) {
  BlockWorker w(loop, compute, pack);
  std::vector<unsigned char> ready;
  put_u64(&ready, static_cast<uint64_t>(w.capacity()));
  send(0, kReady, ready);
  struct Pending {
    MPI_Request request;
    std::vector<unsigned char> bytes;
  };
  std::list<Pending> sends;  // results on their way (their buffers stay put until sent)
  bool stopping = false;
  Clock::time_point heard = Clock::now();
  Backoff backoff;
  std::vector<unsigned char> msg;
  for (;;) {
    bool progress = false;
    int from = 0, tag = 0;
    while (receive(0, &from, &tag, &msg)) {
      progress = true;
      heard = Clock::now();
      if (tag == kWork) {
        if (msg.empty()) {
          w.stop();
          stopping = true;
        }
        for (size_t at = 0; at + 16 <= msg.size(); at += 16) w.give(get_u64(msg, at), get_u64(msg, at + 8));
      }
    }
    // Session::serve tells rank 0 (kError) and ends this rank.
    if (const std::exception_ptr e = w.error()) std::rethrow_exception(e);
    BlockWorker::Done d;
    while (w.take(&d)) {
      progress = true;
      Pending& p = sends.emplace_back();
      put_u64(&p.bytes, d.first);
      put_u64(&p.bytes, d.n);
      p.bytes.insert(p.bytes.end(), d.bytes.begin(), d.bytes.end());
      MPI_Isend(p.bytes.data(), message_size(p.bytes.size()), MPI_BYTE, 0, kResult, MPI_COMM_WORLD,
                &p.request);
    }
    for (auto it = sends.begin(); it != sends.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? sends.erase(it) : std::next(it);
    }
    if (stopping && w.idle() && sends.empty()) {
      send(0, kBye, {});
      return;
    }
    if (seconds_since(heard) > timeout_s_) abort_rank_0_silent(rank_, timeout_s_);
    if (progress) {
      backoff.reset();
    } else {
      backoff.wait();
    }
  }
}

void Distribution::end_job() {
  for (int r = 1; r < size_; ++r) tell_stop(r);
  Backoff backoff;
  std::vector<unsigned char> msg;
  while (!all_bye()) {
    int from = 0, tag = 0;
    bool progress = false;
    while (receive(MPI_ANY_SOURCE, &from, &tag, &msg)) {
      progress = true;
      Peer& p = peers_[static_cast<size_t>(from)];
      p.heard = Clock::now();
      if (tag == kBye) p.bye = true;
    }
    if (silent_rank() != 0) return;  // drained_ stays false: end() aborts
    if (progress) {
      backoff.reset();
    } else {
      backoff.wait();
    }
  }
  drained_ = true;
}

Session::Session(int* argc, char*** argv) {
  if (!launched()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_MULTIPLE, &provided);
  initialized_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (size_ > 1 && provided < MPI_THREAD_MULTIPLE) {
    if (rank_ == 0) {
      std::fprintf(stderr, "error: this MPI library does not provide MPI_THREAD_MULTIPLE, which "
                           "h2vtol's ranks need (a heartbeat thread beside the run)\n");
    }
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  if (active()) start_heartbeat();
}

Session::~Session() { end(0); }

// Every interval, rank 0 to every rank and every rank to rank 0: an empty kHeartbeat, from a
// thread of its own, so that a rank busy reading a file or building its kernel is heard.
void Session::start_heartbeat() {
  heartbeat_ = std::thread([this] {
    Clock::time_point last = Clock::now() - std::chrono::hours(1);
    while (!heartbeat_stop_.load()) {
      if (seconds_since(last) >= heartbeat_interval(timeout_s_.load())) {
        last = Clock::now();
        if (rank_ == 0) {
          for (int r = 1; r < size_; ++r) MPI_Send(nullptr, 0, MPI_BYTE, r, kHeartbeat, MPI_COMM_WORLD);
        } else {
          MPI_Send(nullptr, 0, MPI_BYTE, 0, kHeartbeat, MPI_COMM_WORLD);
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  });
}

void Session::stop_heartbeat() {
  heartbeat_stop_.store(true);
  if (heartbeat_.joinable()) heartbeat_.join();
}

BlockDistribution* Session::send_job(const Study& study, const RunOptions& options) {
  if (!active() || rank_ != 0) return nullptr;
  std::vector<unsigned char> job{1};
  put_u64(&job, options.samples ? options.samples : static_cast<uint64_t>(study.run.samples));
  put_u64(&job, options.has_seed ? options.seed : static_cast<uint64_t>(study.run.seed));
  put_u64(&job, options.chunk);
  put_u64(&job, options.range_first);
  put_u64(&job, options.range_end);
  const std::string toml = study_to_toml(study);
  job.insert(job.end(), toml.begin(), toml.end());
  for (int r = 1; r < size_; ++r) send(r, kJob, job);
  job_sent_ = true;
  distribution_ = std::make_unique<Distribution>(rank_, size_, timeout_s_.load());
  return distribution_.get();
}

void Session::send_no_job() {
  if (!active() || rank_ != 0 || job_sent_) return;
  for (int r = 1; r < size_; ++r) send(r, kJob, {0});
  job_sent_ = true;
}

int Session::serve(int threads) {
  // The job: rank 0 speaks (a heartbeat at least) within the timeout.
  std::vector<unsigned char> msg;
  Clock::time_point heard = Clock::now();
  Backoff backoff;
  for (;;) {
    int from = 0, tag = 0;
    if (receive(0, &from, &tag, &msg)) {
      heard = Clock::now();
      backoff.reset();
      if (tag == kJob) break;
      continue;
    }
    if (seconds_since(heard) > timeout_s_.load()) abort_rank_0_silent(rank_, timeout_s_.load());
    backoff.wait();
  }
  if (msg.empty() || msg[0] == 0) return 0;  // rank 0 runs this command alone
  distribution_ = std::make_unique<Distribution>(rank_, size_, timeout_s_.load());
  try {
    RunOptions options;
    options.samples = get_u64(msg, 1);
    options.has_seed = true;
    options.seed = get_u64(msg, 9);
    options.chunk = get_u64(msg, 17);
    options.range_first = get_u64(msg, 25);
    options.range_end = get_u64(msg, 33);
    options.threads = threads;
    options.distribution = distribution_.get();
    const Study study = parse_study(std::string(msg.begin() + 41, msg.end()), "rank 0's study");
    run_study(study, options, nullptr);
  } catch (const std::exception& e) {
    // Rank 0 hears of it (serve() sent kError, or here, before serving) and ends the job.
    const std::string text = e.what();
    send(0, kError, std::vector<unsigned char>(text.begin(), text.end()));
    std::fprintf(stderr, "h2vtol run (rank %d): error: %s\n", rank_, e.what());
    return 1;
  }
  return 0;
}

int Session::end(int code) {
  if (ended_ || !initialized_) return code;
  ended_ = true;
  bool abort = false;
  if (active() && rank_ == 0) {
    if (!job_sent_) {
      send_no_job();
    } else if (distribution_ && !distribution_->drained()) {
      if (!distribution_->abandoned()) distribution_->end_job();
      abort = !distribution_->drained();
    }
  }
  stop_heartbeat();
  if (abort) {
    std::fflush(stdout);
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, code ? code : 1);
  }
  MPI_Finalize();
  return code;
}

}  // namespace h2vtol::mpi
