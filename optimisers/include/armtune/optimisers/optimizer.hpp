// One interface for every optimiser (method.md §7.1): ASPSO, standard PSO and the NLopt global
// baselines all minimise an `armtune::Objective` on the normalised box [0,1]^D, from an
// explicit seed, and return the best point, a stop reason and one record per iteration.
#pragma once

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "armtune/optimisers/settings.hpp"
#include "armtune/toolkit/objective.hpp"

namespace armtune {

// Cap on an evaluation budget (tuning.budget, --budget): 1e8 evaluations of a 20 s scenario are
// years of CPU; a larger number is a typo (or a negative one wrapped to 2^64 - 5).
inline constexpr long kMaxEvaluations = 100000000;

// Stop when any enabled criterion holds. Every optimiser counts evaluations the same way: each
// Objective::evaluate call is one, whether or not it was truncated by its bound.
struct StopCriteria {
  std::size_t max_evaluations = 1860;  // hard cap on evaluate calls (>= 1), never exceeded
  // Cap on iterations after the initial one (a swarm iteration moves every particle once; for
  // NLopt a pseudo-iteration is NloptSettings::record_every evaluations). Max = off.
  std::size_t max_iterations = std::numeric_limits<std::size_t>::max();
  std::size_t stall_iterations = 0;  // stop after this many iterations without a new best; 0 = off
  double target_value = -std::numeric_limits<double>::infinity();  // stop once best <= this
  double max_wall_seconds = 0.0;  // stop once this much wall time has passed, s; 0 = off

  // By stop_fields(): std::invalid_argument("stop.<field> = <value>: must be ..."). Caps:
  // max_evaluations, max_iterations (unless off) and stall_iterations <= 1e8; target finite or
  // -inf (off); max_wall_seconds finite and >= 0.
  void validate() const;
  bool wall_limited() const { return max_wall_seconds > 0.0 && std::isfinite(max_wall_seconds); }
};

// The [tuning] keys of the stopping rule (budget, iterations, stall_iterations, target,
// wall_seconds), described once (settings.cpp). Include armtune/config/fields.hpp to use it.
const FieldTable<StopCriteria>& stop_fields();

// Wall time since a run started, s (steady clock).
// A resumed run's clock starts at the seconds the run had already taken (method.md §7.7).
class RunClock {
 public:
  explicit RunClock(double already = 0.0) : start_(std::chrono::steady_clock::now()), already_(already) {}
  double seconds() const {
    return already_ + std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
  double already_;
};

// Where a run stands when its stop criteria are checked.
struct RunProgress {
  double best = 0.0;               // best cost so far
  std::size_t evaluations = 0;     // evaluate calls so far
  std::size_t iterations = 0;      // iterations completed after the initial one
  bool iteration_complete = true;  // at the end of an iteration: max_iterations is checked only there
  std::size_t stalled = 0;         // iterations in a row without a new best
};

// The first criterion of `stop` that holds, in this order: "target", "max_evaluations",
// "max_iterations", "stall", "wall_time"; nullptr while none does. Every optimiser stops by this
// one rule; the clock is read only when a wall limit is set.
const char* reached_stop(const StopCriteria& stop, const RunProgress& now, const RunClock& clock);

// Value used in a record for a quantity an optimiser does not have (e.g. diversity of NLopt).
inline constexpr double kNotApplicable = -1.0;

// One line of an optimiser's log, written after each iteration (iteration 0 = the initial
// population, or NLopt's first record_every evaluations).
struct IterationRecord {
  std::size_t iteration = 0;    // 0, 1, 2, ...
  std::size_t evaluations = 0;  // evaluate calls so far, cumulative
  double best = 0.0;            // best cost found so far
  // Swarms: mean of the personal-best costs (exact even with early termination, since a pbest
  // is only ever replaced by an untruncated value). NLopt: mean of the costs evaluated in this
  // pseudo-iteration (exact; NLopt never passes a finite bound).
  double mean = 0.0;
  double diversity = kNotApplicable;  // normalised diversity d̂ in [0,1] (method.md §7.2) or N/A
  std::string state = "-";            // "exploration" | "exploitation" | "convergence" | "stagnation" | "-"
  double w = kNotApplicable;          // inertia used for this iteration's move, or N/A
  double c1 = kNotApplicable;         // cognitive coefficient used, or N/A
  double c2 = kNotApplicable;         // social coefficient used, or N/A
  std::size_t mutated = 0;            // particles moved by the DE/rand/1 stagnation branch
  double wall_seconds = 0.0;          // wall time since minimize() started, s
};

struct OptimizationResult {
  std::vector<double> best_x;                                   // best point found, normalised, D values in [0,1]
  double best_value = std::numeric_limits<double>::infinity();  // its exact cost
  std::size_t evaluations = 0;                                  // evaluate calls made
  std::size_t iterations = 0;  // records in `log` after the initial one (log.size() - 1)
  // "max_evaluations" | "max_iterations" | "stall" | "target" | "wall_time", or for NLopt a
  // result of its own: "nlopt:success" | "nlopt:ftol_reached" | "nlopt:xtol_reached" |
  // "nlopt:roundoff_limited".
  std::string stop_reason;
  std::vector<IterationRecord> log;  // one record per iteration, iteration 0 first
  double wall_seconds = 0.0;         // wall time of the whole run, s
};

// Called after each iteration's record is complete (progress output); runs on the caller's
// thread. An exception it throws aborts the run and propagates out of minimize().
using IterationCallback = std::function<void(const IterationRecord&)>;

struct RunControl;  // run_control.hpp: interrupt, checkpoint, resume

class Optimizer {
 public:
  virtual ~Optimizer() = default;
  // Minimises `objective` over [0,1]^D. Same seed and settings -> identical result and log
  // (wall times aside), at any thread count. An exception thrown by the objective propagates.
  // control (optional, run_control.hpp): stop on request at a boundary, hand out checkpoints,
  // continue from one — a continued run's result and log are the uninterrupted run's.
  virtual OptimizationResult minimize(const Objective& objective, const StopCriteria& stop, std::uint64_t seed,
                                      const IterationCallback& cb = {}, const RunControl* control = nullptr) = 0;
  // The name make_optimizer knows it by, e.g. "aspso", "nlopt:GN_DIRECT_L".
  virtual std::string name() const = 0;
};

// Names make_optimizer accepts: "aspso", "pso", "nlopt:GN_DIRECT_L", "nlopt:GN_CRS2_LM",
// "nlopt:GN_ISRES", "nlopt:GN_ESCH", "nlopt:GN_MLSL_LDS" (local LN_BOBYQA).
std::vector<std::string> optimizer_names();

// Builds the optimiser called `name` from the matching part of `settings` (validated here).
// Unknown name -> std::invalid_argument listing the allowed names.
std::unique_ptr<Optimizer> make_optimizer(const std::string& name, const OptimizerSettings& settings);

}  // namespace armtune
