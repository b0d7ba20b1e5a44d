// The cost every optimiser minimises (method.md §6): J(θ) of closed-loop runs with θ written into
// the law's parameters — one run of the experiment's scenario, or an ensemble of scenarios
// (method.md §6.6: J(θ) = the mean or the max of the members' J, each member its own scenario,
// plant and perturbation; the law and its untuned values are the experiment's).
// Thread-safe by construction: worker w owns closed loops w (one per member).
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "armtune/toolkit/closed_loop.hpp"
#include "armtune/toolkit/experiment.hpp"
#include "armtune/toolkit/objective.hpp"
#include "armtune/toolkit/parameter_space.hpp"

namespace armtune {

// How the members' costs combine into J(θ) (method.md §6.6).
enum class EnsembleAggregate { mean, max };
const char* aggregate_to_string(EnsembleAggregate a);  // "mean" | "max"
bool string_to_aggregate(const std::string& name, EnsembleAggregate* a);
std::vector<std::string> aggregate_names();

// J of members in order: mean = (Σ J_k) / K summed in member order; max = the largest.
double aggregate_costs(const std::vector<double>& costs, EnsembleAggregate aggregate);

class TuningCost final : public Objective {
 public:
  // One scenario: the experiment's. workers: evaluations that may run at once (loops built here).
  TuningCost(const Experiment& experiment, ParameterSpace space, std::size_t workers);
  // An ensemble: `members` (each must outlive the cost; the first is usually &experiment, all with
  // the experiment's number of joints) combined by `aggregate`.
  TuningCost(const Experiment& experiment, std::vector<const Experiment*> members, EnsembleAggregate aggregate,
             ParameterSpace space, std::size_t workers);

  std::size_t dimension() const override { return space_.dimension(); }
  std::size_t max_workers() const override { return loops_.size(); }
  // J at normalised x. With a finite bound the runs stop as soon as the aggregate's lower bound
  // passes it (exact early termination, method.md §6.3 and §6.6: the returned value then exceeds
  // the bound and is a lower bound of J). A failed run (divergence, non-finite values, a state
  // bound, the ceiling) costs the penalty.
  Evaluation evaluate(const double* x, double bound, std::size_t worker) const override;
  // The full run of member 0 at x with signals and metrics (worker 0; not concurrent with evaluate).
  RunResult evaluate_detailed(const double* x) const;
  // Every member's full run at x, recorded, in member order (worker 0); aggregate_costs of their J
  // is evaluate(x, +inf)'s value, bit for bit.
  std::vector<RunResult> evaluate_members(const double* x) const;
  // The controller spec at x.
  ControllerSpec spec_at(const double* x) const;

  const ParameterSpace& space() const { return space_; }
  std::size_t members() const { return members_.size(); }
  EnsembleAggregate aggregate() const { return aggregate_; }
  // Control ticks simulated so far over all evaluations and members, and what they would have
  // been without early stops (for the early-termination saving).
  long ticks_simulated() const { return ticks_simulated_.load(); }
  long ticks_full() const { return ticks_full_.load(); }
  long evaluations() const { return evaluations_.load(); }
  long diverged() const { return diverged_.load(); }
  long truncated() const { return truncated_.load(); }

 private:
  RunResult run_member(std::size_t member, std::size_t worker, const ControllerSpec& spec, double bound) const;

  std::vector<const Experiment*> members_;
  EnsembleAggregate aggregate_;
  ParameterSpace space_;
  ControllerSpec base_;
  std::vector<std::vector<std::unique_ptr<ClosedLoop>>> loops_;  // [worker][member]
  mutable std::atomic<long> ticks_simulated_{0}, ticks_full_{0}, evaluations_{0}, diverged_{0}, truncated_{0};
};

}  // namespace armtune
