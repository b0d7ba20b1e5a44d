// The cost every optimiser minimises (SPEC §6): J(θ) of one closed-loop run of the
// experiment's scenario, plant and law with θ written into the law's parameters.
// Thread-safe by construction: worker w owns closed loop w (plant and workspaces).
#pragma once

#include <atomic>
#include <memory>
#include <vector>

#include "armtune/toolkit/closed_loop.hpp"
#include "armtune/toolkit/experiment.hpp"
#include "armtune/toolkit/objective.hpp"
#include "armtune/toolkit/parameter_space.hpp"

namespace armtune {

class TuningCost final : public Objective {
 public:
  // workers: how many evaluations may run at once (one closed loop each, built here).
  TuningCost(const Experiment& experiment, ParameterSpace space, std::size_t workers);

  std::size_t dimension() const override { return space_.dimension(); }
  std::size_t max_workers() const override { return loops_.size(); }
  // J at normalised x. With a finite bound the run stops as soon as its cost's lower bound
  // passes it (exact early termination: the returned value then exceeds the bound). A failed
  // run (divergence, non-finite values, a state bound, the ceiling) returns the penalty.
  Evaluation evaluate(const double* x, double bound, std::size_t worker) const override;
  // The full run at x with signals and metrics (worker 0's loop; not concurrent with evaluate).
  RunResult evaluate_detailed(const double* x) const;
  // The controller spec at x.
  ControllerSpec spec_at(const double* x) const;

  const ParameterSpace& space() const { return space_; }
  // Control ticks simulated so far over all evaluations, and what they would have been without
  // early stops (for the early-termination saving).
  long ticks_simulated() const { return ticks_simulated_.load(); }
  long ticks_full() const { return ticks_full_.load(); }
  long evaluations() const { return evaluations_.load(); }
  long diverged() const { return diverged_.load(); }
  long truncated() const { return truncated_.load(); }

 private:
  const Experiment& experiment_;
  ParameterSpace space_;
  ControllerSpec base_;
  std::vector<std::unique_ptr<ClosedLoop>> loops_;
  mutable std::atomic<long> ticks_simulated_{0}, ticks_full_{0}, evaluations_{0}, diverged_{0}, truncated_{0};
};

}  // namespace armtune
