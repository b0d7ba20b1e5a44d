#include "armtune/optimisers/batch_evaluator.hpp"

namespace armtune {

BatchEvaluator::BatchEvaluator(const Objective& objective, std::size_t threads)
    : objective_(objective),
      dimension_(objective.dimension()),
      runner_(resolve_threads(threads, objective.max_workers())) {}

void BatchEvaluator::evaluate(const double* points, const double* bounds, std::size_t count, Evaluation* out) {
  if (objective_.batches_points()) {
    // Each worker keeps its lanes full from the shared queue; results go by point index, and a
    // point's result does not depend on its lane or neighbours, so nor on the thread count.
    PointQueue queue;
    queue.points = points;
    queue.bounds = bounds;
    queue.out = out;
    queue.count = count;
    queue.dimension = dimension_;
    runner_.run(runner_.workers(), [&](std::size_t, std::size_t worker) { objective_.evaluate_queue(queue, worker); });
    return;
  }
  runner_.run(count, [&](std::size_t i, std::size_t worker) {
    out[i] = objective_.evaluate(points + i * dimension_, bounds[i], worker);
  });
}

}  // namespace armtune
