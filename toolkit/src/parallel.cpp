#include "armtune/toolkit/parallel.hpp"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <system_error>

namespace armtune {

std::size_t resolve_threads(std::size_t requested, std::size_t limit) {
  if (requested > kMaxThreads)
    throw std::invalid_argument("threads = " + std::to_string(requested) + ": must be in [0, " +
                                std::to_string(kMaxThreads) + "] (0 = every core)");
  const std::size_t every_core = std::max<std::size_t>(1, std::thread::hardware_concurrency());
  const std::size_t wanted = requested == 0 ? every_core : requested;
  return std::clamp<std::size_t>(wanted, 1, std::max<std::size_t>(1, std::min(limit, kMaxThreads)));
}

namespace {

// The fault hook of the command-line tests (pthread_create cannot be made to fail from a test):
// ARMTUNE_FAULT_THREAD=N makes the N-th worker thread this process starts fail as a system out
// of threads does (EAGAIN).
std::thread start_worker(std::function<void()> body) {
  static const long fail_at = [] {
    const char* v = std::getenv("ARMTUNE_FAULT_THREAD");
    return v ? std::atol(v) : 0L;
  }();
  static std::atomic<long> started{0};
  if (fail_at > 0 && ++started == fail_at)
    throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again));
  return std::thread(std::move(body));
}

}  // namespace

ParallelRunner::ParallelRunner(std::size_t workers) : ParallelRunner(workers, start_worker) {}

ParallelRunner::ParallelRunner(std::size_t workers, const ThreadStarter& start_thread) {
  if (workers < 1 || workers > kMaxThreads)
    throw std::invalid_argument("ParallelRunner: workers = " + std::to_string(workers) + ": must be in [1, " +
                                std::to_string(kMaxThreads) + "]");
  threads_.reserve(workers - 1);
  for (std::size_t w = 1; w < workers; ++w) {
    try {
      threads_.push_back(start_thread([this, w] { worker_loop(w); }));
    } catch (...) {
      // The threads already running wait on start_cv_: stop and join them before the members
      // they use are destroyed (destroying a waited-on condition variable deadlocks).
      stop_threads();
      const std::string what =
          "cannot start worker thread " + std::to_string(w) + " of " + std::to_string(workers - 1) + ": ";
      try {
        throw;
      } catch (const std::system_error& e) {
        throw std::system_error(e.code(), what.substr(0, what.size() - 2));  // what() appends the code's text
      } catch (const std::exception& e) {
        throw std::system_error(std::make_error_code(std::errc::resource_unavailable_try_again), what + e.what());
      }
    }
  }
}

ParallelRunner::~ParallelRunner() { stop_threads(); }

void ParallelRunner::stop_threads() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shutdown_ = true;
  }
  start_cv_.notify_all();
  for (std::thread& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

void ParallelRunner::work(std::size_t worker) {
  for (;;) {
    std::size_t i;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (failed_ || next_ >= count_) return;
      i = next_++;
    }
    try {
      call_(job_, i, worker);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      // The lowest failing index wins, so the error reported is as stable as scheduling allows.
      if (!failed_ || i < failed_index_) {
        failed_index_ = i;
        error_ = std::current_exception();
      }
      failed_ = true;
      return;
    }
  }
}

void ParallelRunner::worker_loop(std::size_t worker) {
  std::size_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_cv_.wait(lock, [&] { return shutdown_ || generation_ != seen; });
      if (shutdown_) return;
      seen = generation_;
    }
    work(worker);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      --busy_;
    }
    done_cv_.notify_one();
  }
}

void ParallelRunner::run_erased(std::size_t count, void* job, Call call) {
  if (count == 0) return;
  if (threads_.empty()) {  // one worker: in order on the caller, the first failure is the lowest
    for (std::size_t i = 0; i < count; ++i) call(job, i, 0);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = job;
    call_ = call;
    count_ = count;
    next_ = 0;
    failed_ = false;
    failed_index_ = 0;
    error_ = nullptr;
    busy_ = threads_.size();
    ++generation_;
  }
  start_cv_.notify_all();
  work(0);  // the caller is worker 0
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [&] { return busy_ == 0; });
    error = error_;
    error_ = nullptr;
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace armtune
