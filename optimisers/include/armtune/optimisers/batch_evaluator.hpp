// A persistent thread pool that evaluates batches of points of one Objective (SPEC §7: a
// swarm's particles are independent within an iteration). Results are stored by point index,
// so a batch's results do not depend on the thread count or on scheduling.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "armtune/toolkit/objective.hpp"

namespace armtune {

class BatchEvaluator {
 public:
  // objective: evaluated by every batch; must outlive this pool.
  // threads: workers to use; 0 = std::thread::hardware_concurrency(). Clamped to
  //   [1, objective.max_workers()]. The calling thread is worker 0, so threads - 1 threads are
  //   started here once and reused by every batch.
  BatchEvaluator(const Objective& objective, std::size_t threads);
  ~BatchEvaluator();
  BatchEvaluator(const BatchEvaluator&) = delete;
  BatchEvaluator& operator=(const BatchEvaluator&) = delete;

  // Workers in use (>= 1); worker indices passed to Objective::evaluate are in [0, threads()).
  std::size_t threads() const { return threads_; }

  // Evaluates `count` points and blocks until all are done.
  // points: count × D values, row-major (point i at points + i·D), normalised, in [0,1].
  // bounds: count values; bounds[i] is passed as point i's bound (+inf for an exact value).
  // out: count results; out[i] belongs to point i.
  // If any evaluation throws, the remaining points are skipped and the exception of the
  // lowest-indexed failing point seen is rethrown here once all workers have stopped (`out`
  // is then partly unspecified).
  void evaluate(const double* points, const double* bounds, std::size_t count, Evaluation* out);

 private:
  void worker_loop(std::size_t worker);
  void run_share(std::size_t worker);  // take point indices until the batch is exhausted

  const Objective& objective_;
  std::size_t dimension_;
  std::size_t threads_;
  std::vector<std::thread> pool_;

  std::mutex mutex_;
  std::condition_variable start_cv_;  // a new batch (or shutdown) for the pool threads
  std::condition_variable done_cv_;   // the pool threads finished the batch
  std::size_t generation_ = 0;        // incremented per batch; pool threads wait for a change
  std::size_t busy_ = 0;              // pool threads still working on the current batch
  bool shutdown_ = false;

  // Current batch, written by evaluate() under mutex_ before a generation change.
  const double* points_ = nullptr;
  const double* bounds_ = nullptr;
  Evaluation* out_ = nullptr;
  std::size_t count_ = 0;
  std::size_t next_ = 0;  // next point index to take (under mutex_)
  bool failed_ = false;   // some point threw: take no further points
  std::size_t failed_index_ = 0;
  std::exception_ptr error_;
};

}  // namespace armtune
