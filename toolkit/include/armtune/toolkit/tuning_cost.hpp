// The cost every optimiser minimises (method.md §6): J(θ) of closed-loop runs with θ written into
// the law's parameters — one run of the experiment's scenario, or an ensemble of scenarios
// (method.md §6.6: J(θ) = the mean or the max of the members' J, each member its own scenario,
// plant and perturbation; the law and its untuned values are the experiment's).
// Thread-safe by construction: worker w owns closed loops w (one per member), and with lanes its
// lane batches w (one per member the lane kernel simulates; docs/lanes.md).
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

namespace lanes {
class LaneBatch;
}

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

  ~TuningCost() override;

  // Evaluates through SIMD lanes (toolkit/lanes, docs/lanes.md): lanes = 1 is the scalar path
  // (ClosedLoop), 0 one vector of `target`, N > 1 at least N lanes (whole vectors); target "" =
  // the widest this CPU runs. Members the lane kernel does not simulate (the ODE plant,
  // Grünwald–Letnikov) stay on the scalar path. Every evaluation then runs in lanes, evaluate()
  // included, so a θ's J has the same bits at any lane and thread count. Call before evaluating.
  void use_lanes(int lanes, const std::string& target = "");
  // "scalar", or the SIMD target of the lane batches ("sse2" | "avx2" | "avx512"), for records.
  std::string simd_target() const;
  // Lanes per worker and member 0 (1 on the scalar path).
  int lanes() const;
  bool batches_points() const override { return !lanes_.empty(); }
  void evaluate_queue(PointQueue& queue, std::size_t worker) const override;

  std::size_t dimension() const override { return space_.dimension(); }
  std::size_t max_workers() const override { return loops_.size(); }
  // J at normalised x. With a finite bound the runs stop as soon as the aggregate's lower bound
  // passes it (exact early termination, method.md §6.3 and §6.6: the returned value then exceeds
  // the bound and is a lower bound of J). A failed run (divergence, non-finite values, a state
  // bound, the ceiling) costs the penalty.
  Evaluation evaluate(const double* x, double bound, std::size_t worker) const override;
  // The full run of member 0 at x with signals and metrics (worker 0; not concurrent with evaluate):
  // run_recorded's one run, so its J is evaluate(x, +inf)'s bits for a single member.
  RunResult evaluate_detailed(const double* x) const;
  // Every member's full run at x, recorded, in member order (worker 0); aggregate_costs of their J
  // is evaluate(x, +inf)'s value, bit for bit.
  std::vector<RunResult> evaluate_members(const double* x) const;
  // The controller spec at x.
  ControllerSpec spec_at(const double* x) const;
  // A new lane batch of member k as use_lanes builds its own (the same lane count and SIMD target),
  // with every lane streaming its metrics when `metrics` (LaneOptions::metrics); null when lanes
  // are off or the member's plant or law runs on the scalar path. For callers that run their own
  // batches next to the cost's (armtune evaluate).
  std::unique_ptr<lanes::LaneBatch> member_batch(std::size_t member, bool metrics) const;
  // Whether member k runs in lanes (member_batch is not null).
  bool member_in_lanes(std::size_t member) const;
  // One recorded run of member k (options as ClosedLoop::run; no bound) on worker w's kernel: lane
  // 0 of its lane batch when lanes are on and the member runs in lanes (LaneBatch::run_recorded),
  // else its scalar loop. Signals, metrics, status and J all come from that one run, and J is the
  // value evaluate() aggregates. Not concurrent with another call on the same worker.
  RunResult run_recorded(std::size_t member, std::size_t worker, const ControllerSpec& spec,
                         const RunOptions& options) const;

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
  struct WorkerLanes;
  // One evaluation's way through the members (method.md §6.6).
  struct Progress {
    std::size_t member = 0;
    double sum = 0.0, worst = 0.0;
  };
  RunResult run_member(std::size_t member, std::size_t worker, const ControllerSpec& spec, double bound) const;
  void count_run(const RunResult& r, long full_ticks) const;
  double member_bound(const Progress& p, double bound) const;
  // Takes member p.member's result; true when the evaluation is done (*out written).
  bool member_done(Progress& p, const RunResult& r, double bound, Evaluation* out) const;

  std::vector<const Experiment*> members_;
  EnsembleAggregate aggregate_;
  ParameterSpace space_;
  ControllerSpec base_;
  std::vector<std::vector<std::unique_ptr<ClosedLoop>>> loops_;  // [worker][member]
  std::vector<std::unique_ptr<WorkerLanes>> lanes_;              // [worker]; empty = scalar path
  int lane_count_ = 1;                                           // use_lanes' arguments
  std::string lane_target_;
  mutable std::atomic<long> ticks_simulated_{0}, ticks_full_{0}, evaluations_{0}, diverged_{0}, truncated_{0};
};

}  // namespace armtune
