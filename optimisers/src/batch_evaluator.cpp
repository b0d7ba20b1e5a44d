#include "armtune/optimisers/batch_evaluator.hpp"

namespace armtune {

BatchEvaluator::BatchEvaluator(const Objective& objective, std::size_t threads)
    : objective_(objective),
      dimension_(objective.dimension()),
      runner_(resolve_threads(threads, objective.max_workers())) {}

void BatchEvaluator::evaluate(const double* points, const double* bounds, std::size_t count, Evaluation* out) {
  runner_.run(count, [&](std::size_t i, std::size_t worker) {
    out[i] = objective_.evaluate(points + i * dimension_, bounds[i], worker);
  });
}

}  // namespace armtune
