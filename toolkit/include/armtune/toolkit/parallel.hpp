// The one way armtune runs work in parallel: a persistent pool of workers that runs `count`
// indexed jobs (a swarm's particles, a sweep's points, compare's schemes), and the one place
// where a requested thread count ("0 = every core") becomes a number of workers.
//
// Reproducibility: job i writes only its own result (slot i of an output array) and state owned
// by the worker that runs it, so results never depend on the number of workers or on which
// worker ran which job (method.md §7: a swarm's evaluations within an iteration are independent).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace armtune {

// Upper cap on workers: a mistyped thread count must not start 100 000 threads (on a machine
// with more cores, "every core" means kMaxThreads).
inline constexpr std::size_t kMaxThreads = 1024;

// The workers to use for a requested thread count.
//   requested: 0 = every core (std::thread::hardware_concurrency(), 1 when unknown), else that
//              many; more than kMaxThreads -> std::invalid_argument.
//   limit:     at most this many (e.g. the number of jobs, or an objective's max_workers());
//              0 counts as 1.
// Returns a count in [1, min(limit, kMaxThreads)].
std::size_t resolve_threads(std::size_t requested, std::size_t limit = kMaxThreads);

class ParallelRunner {
 public:
  // How a worker thread is started: runs `body` on a new thread and returns it, or throws
  // (std::system_error when the system has no thread left). Replaceable for tests.
  using ThreadStarter = std::function<std::thread(std::function<void()> body)>;

  // workers: in [1, kMaxThreads] (else std::invalid_argument); normally resolve_threads(...).
  // The calling thread is worker 0, so workers − 1 threads are started here, once, and reused
  // by every run(). If one cannot be started, the ones already running are stopped and joined
  // and std::system_error is thrown naming how many were asked for.
  explicit ParallelRunner(std::size_t workers);
  ParallelRunner(std::size_t workers, const ThreadStarter& start_thread);
  ~ParallelRunner();
  ParallelRunner(const ParallelRunner&) = delete;
  ParallelRunner& operator=(const ParallelRunner&) = delete;

  std::size_t workers() const { return threads_.size() + 1; }

  // Calls job(index, worker) for every index in [0, count) and returns when all are done.
  // Indices are handed out in increasing order to whichever worker is free; worker is in
  // [0, workers()). If a job throws, no further index is started, and once every worker has
  // stopped the exception of the lowest failing index is rethrown here. One run at a time: a
  // job must not call run() on the same runner. Does not allocate (the job is not copied).
  template <class Job>
  void run(std::size_t count, Job&& job) {
    using J = std::remove_reference_t<Job>;
    run_erased(count, const_cast<void*>(static_cast<const void*>(&job)),
               [](void* j, std::size_t i, std::size_t w) { (*static_cast<J*>(j))(i, w); });
  }

 private:
  using Call = void (*)(void* job, std::size_t index, std::size_t worker);

  void run_erased(std::size_t count, void* job, Call call);
  void work(std::size_t worker);  // takes indices until the run is exhausted or failed
  void worker_loop(std::size_t worker);
  void stop_threads();

  std::mutex mutex_;
  std::condition_variable start_cv_;  // a new run (or shutdown) for the pool threads
  std::condition_variable done_cv_;   // the pool threads finished the run
  std::size_t generation_ = 0;        // incremented per run; pool threads wait for a change
  std::size_t busy_ = 0;              // pool threads still in the current run
  bool shutdown_ = false;

  // The current run, written under mutex_ before a generation change.
  void* job_ = nullptr;
  Call call_ = nullptr;
  std::size_t count_ = 0;
  std::size_t next_ = 0;  // next index to hand out (under mutex_)
  bool failed_ = false;
  std::size_t failed_index_ = 0;
  std::exception_ptr error_;

  std::vector<std::thread> threads_;  // workers 1 .. workers() − 1
};

}  // namespace armtune
