#include "h2vtol/engine/exec/distribution.hpp"

namespace h2vtol {

BlockWorker::BlockWorker(const SampleLoop& loop, SampleLoop::BlockFunction compute, PackBlock pack)
    : loop_(loop), compute_(std::move(compute)), pack_(std::move(pack)), capacity_(loop.slots()) {
  thread_ = std::thread([this] { work(); });
}

BlockWorker::~BlockWorker() {
  stop();
  if (thread_.joinable()) thread_.join();
}

void BlockWorker::give(uint64_t first, uint64_t n) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    todo_.emplace_back(first, n);
    ++outstanding_;
  }
  wake_.notify_one();
}

void BlockWorker::finish() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    finishing_ = true;
  }
  wake_.notify_one();
}

void BlockWorker::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    outstanding_ -= todo_.size();
    todo_.clear();
    finishing_ = true;
  }
  wake_.notify_one();
}

bool BlockWorker::take(Done* done) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (done_.empty()) return false;
  *done = std::move(done_.front());
  done_.pop_front();
  --outstanding_;
  return true;
}

uint64_t BlockWorker::outstanding() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return outstanding_;
}

bool BlockWorker::idle() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return ended_ && done_.empty();
}

std::exception_ptr BlockWorker::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

// Runs the loop over the queue while it holds blocks (the loop's input stage never waits: an
// empty queue ends the pass), then waits for more, until finish() or stop().
void BlockWorker::work() {
  try {
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [&] { return !todo_.empty() || finishing_; });
        if (todo_.empty()) break;
      }
      loop_.run(
          [&](uint64_t* first, uint64_t* n) {
            std::lock_guard<std::mutex> lock(mutex_);
            if (todo_.empty()) return false;
            *first = todo_.front().first;
            *n = todo_.front().second;
            todo_.pop_front();
            return true;
          },
          compute_,
          [&](int slot, uint64_t first, uint64_t n) {
            Done d;
            d.first = first;
            d.n = n;
            pack_(slot, first, n, &d.bytes);
            std::lock_guard<std::mutex> lock(mutex_);
            done_.push_back(std::move(d));
          });
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    error_ = std::current_exception();
  }
  std::lock_guard<std::mutex> lock(mutex_);
  ended_ = true;
}

}  // namespace h2vtol
