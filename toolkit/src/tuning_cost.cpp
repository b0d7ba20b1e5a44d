#include "armtune/toolkit/tuning_cost.hpp"

#include <stdexcept>

namespace armtune {

TuningCost::TuningCost(const Experiment& experiment, ParameterSpace space, std::size_t workers)
    : experiment_(experiment), space_(std::move(space)), base_(experiment.controllers.at(space_.law())) {
  if (workers == 0) throw std::invalid_argument("TuningCost: workers must be >= 1");
  for (std::size_t w = 0; w < workers; ++w) loops_.push_back(std::make_unique<ClosedLoop>(experiment.make_loop()));
}

ControllerSpec TuningCost::spec_at(const double* x) const {
  ControllerSpec spec = base_;
  space_.apply(x, spec);
  return spec;
}

Evaluation TuningCost::evaluate(const double* x, double bound, std::size_t worker) const {
  if (worker >= loops_.size()) throw std::out_of_range("TuningCost::evaluate: worker index out of range");
  RunOptions options;
  options.bound = bound;
  const RunResult r = loops_[worker]->run(spec_at(x), options);
  ticks_simulated_ += r.ticks;
  ticks_full_ += loops_[worker]->ticks();
  ++evaluations_;
  if (r.diverged()) ++diverged_;
  if (r.truncated()) ++truncated_;
  return Evaluation{r.J, r.truncated()};
}

RunResult TuningCost::evaluate_detailed(const double* x) const {
  RunOptions options;
  options.record = true;
  options.decimation = experiment_.decimation;
  return loops_.front()->run(spec_at(x), options);
}

}  // namespace armtune
