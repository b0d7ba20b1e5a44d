// Evaluates batches of points of one Objective on a persistent ParallelRunner (method.md §7: a
// swarm's particles are independent within an iteration). Results are stored by point index,
// so a batch's results do not depend on the thread count or on scheduling.
#pragma once

#include <cstddef>

#include "armtune/toolkit/objective.hpp"
#include "armtune/toolkit/parallel.hpp"

namespace armtune {

class BatchEvaluator {
 public:
  // objective: evaluated by every batch; must outlive this pool.
  // threads: workers to use; 0 = every core (resolve_threads, at most kMaxThreads), then at
  //   most objective.max_workers(). The calling thread is worker 0, so threads − 1 threads are
  //   started here once and reused by every batch. std::invalid_argument for threads >
  //   kMaxThreads; std::system_error when a thread cannot be started.
  BatchEvaluator(const Objective& objective, std::size_t threads);

  // Workers in use (>= 1); worker indices passed to Objective::evaluate are in [0, threads()).
  std::size_t threads() const { return runner_.workers(); }

  // Evaluates `count` points and blocks until all are done.
  // points: count × D values, row-major (point i at points + i·D), normalised, in [0,1].
  // bounds: count values; bounds[i] is passed as point i's bound (+inf for an exact value).
  // out: count results; out[i] belongs to point i.
  // If any evaluation throws, the remaining points are skipped and the exception of the
  // lowest-indexed failing point seen is rethrown here once all workers have stopped (`out`
  // is then partly unspecified).
  void evaluate(const double* points, const double* bounds, std::size_t count, Evaluation* out);

 private:
  const Objective& objective_;
  std::size_t dimension_;
  ParallelRunner runner_;
};

}  // namespace armtune
