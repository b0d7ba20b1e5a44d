// The one cost interface every optimiser uses (method.md §6.3, §7.1). An objective is defined on the
// normalised box [0,1]^D; the mapping to physical parameters lives with the objective
// (toolkit/parameter_space.hpp), never in an optimiser.
#pragma once

#include <atomic>
#include <cstddef>
#include <limits>

namespace armtune {

struct Evaluation {
  // The cost. When `truncated` is true the run stopped early because its partial cost already
  // exceeded the bound passed in: then `value` is a lower bound of the true cost and > bound,
  // so a caller that only compares against the bound can never be misled (method.md §6.3).
  double value = std::numeric_limits<double>::infinity();
  bool truncated = false;
};

// A batch of points that workers take one at a time (BatchEvaluator with an objective that runs
// in SIMD lanes: each worker keeps its lanes full from the shared batch, method.md §7).
struct PointQueue {
  const double* points = nullptr;  // count × dimension, row-major, normalised
  const double* bounds = nullptr;  // count
  Evaluation* out = nullptr;       // count; out[i] belongs to point i
  std::size_t count = 0, dimension = 0;
  std::atomic<std::size_t> next{0};
  // The next point's index, or false when the batch is exhausted.
  bool take(std::size_t* index) {
    *index = next.fetch_add(1, std::memory_order_relaxed);
    return *index < count;
  }
};

class Objective {
 public:
  virtual ~Objective() = default;
  // D, the number of tuned coordinates.
  virtual std::size_t dimension() const = 0;
  // Largest number of calls that may run concurrently; a caller runs at most this many workers.
  virtual std::size_t max_workers() const { return 1; }
  // Cost at x (normalised, D values in [0,1]). `bound`: the run may stop as soon as its cost
  // provably exceeds it (pass +inf for an exact value). `worker` in [0, max_workers()): calls
  // with different worker indices may run concurrently; the same x gives the same result for
  // any worker. Must be finite (a diverging run returns a documented finite penalty).
  virtual Evaluation evaluate(const double* x, double bound, std::size_t worker) const = 0;
  // Whether evaluate_queue() evaluates several points at once (SIMD lanes); then BatchEvaluator
  // hands each worker the whole queue instead of one point at a time.
  virtual bool batches_points() const { return false; }
  // Evaluates points taken from `queue` until it is exhausted, as worker `worker`; every result
  // must equal evaluate(point, bound, worker)'s for the same objective. Default: one at a time.
  virtual void evaluate_queue(PointQueue& queue, std::size_t worker) const {
    std::size_t i = 0;
    while (queue.take(&i)) queue.out[i] = evaluate(queue.points + i * queue.dimension, queue.bounds[i], worker);
  }
};

}  // namespace armtune
