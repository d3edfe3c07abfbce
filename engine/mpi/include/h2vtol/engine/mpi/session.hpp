#pragma once
// `h2vtol run` over MPI ranks (issue 17; built with -DH2VTOL_MPI=ON, Open MPI from Debian).
// Started by a launcher (mpirun, srun: their environment says so), rank 0 reads the study,
// writes the results file and does everything one process would; every rank, rank 0 included,
// computes blocks of sample indices with its own TBB threads (engine/exec/distribution.hpp).
// Rank 0 hands blocks out as ranks ask (a transition sample's cost varies 3x), collects their
// columns and consumes them in index order: the file and the summary are bit-identical to one
// process's. Adaptive stopping is decided on rank 0 at the same checkpoints. Not launched by
// MPI, nothing here calls MPI at all: the binary behaves as the MPI-free build.
//
// No wait is unbounded: every rank sends a heartbeat every timeout / 4; a rank that hears
// nothing from rank 0 (or rank 0 from a rank) for `timeout_s` ends the run: rank 0 leaves the
// results file resumable (h2vtol run --resume, at any rank count) and aborts the job.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "h2vtol/engine/exec/distribution.hpp"
#include "h2vtol/engine/exec/run.hpp"
#include "h2vtol/engine/study/study.hpp"

namespace h2vtol::mpi {

inline constexpr double kDefaultTimeout_s = 60.0;

// Whether a launcher started this process (Open MPI's, PMI, PMIx, Slurm's srun with them).
bool launched();

class Distribution;

class Session {
 public:
  // MPI_Init_thread when launched(); otherwise inactive (one process, no MPI call).
  Session(int* argc, char*** argv);
  ~Session();  // end(0) when end() was not called
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool active() const { return size_ > 1; }
  bool worker() const { return active() && rank_ != 0; }
  // Seconds without a word from a rank before the run is given up (run --mpi-timeout).
  void set_timeout(double seconds) { timeout_s_.store(seconds); }

  // Rank 0: sends the run's job (the effective study and the options that fix its kernel) to
  // every rank; the returned distribution goes into RunOptions::distribution. Null when not
  // active.
  BlockDistribution* send_job(const Study& study, const RunOptions& options);
  // Rank 0: this command distributes nothing (the ranks end); done at end() when no job was sent.
  void send_no_job();
  // A worker: receives rank 0's job and computes its blocks; the exit code (0: the run ended
  // as rank 0 said, 1: an error, reported on stderr).
  int serve(int threads);

  // Ends MPI and returns `code`: MPI_Finalize when every rank is done with the job, else (a run
  // interrupted, a rank lost or in error) MPI_Abort(code), which ends every rank: no rank waits
  // for one that will not come.
  int end(int code);

 private:
  void start_heartbeat();
  void stop_heartbeat();

  bool initialized_ = false;
  bool ended_ = false;
  bool job_sent_ = false;
  int rank_ = 0;
  int size_ = 1;
  std::atomic<double> timeout_s_{kDefaultTimeout_s};
  std::unique_ptr<Distribution> distribution_;
  std::atomic<bool> heartbeat_stop_{false};
  std::thread heartbeat_;
};

}  // namespace h2vtol::mpi
