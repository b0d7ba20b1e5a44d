// NLopt global baselines behind the Optimizer interface (method.md §7.5): GN_DIRECT_L, GN_CRS2_LM,
// GN_ISRES, GN_ESCH and GN_MLSL_LDS with a local LN_BOBYQA, on the box [0,1]^D.
//
// - The handle is an nlopt::opt (RAII) created per run; bounds [0,1]^D; maxeval = the budget.
// - Seeding: nlopt::srand(seed) right before optimize. NLopt's generator is per process (or per
//   thread where NLopt was built with thread-local storage), so a process-wide mutex is held
//   from srand to the end of optimize: concurrent NLopt runs are serialised, and each run's
//   random stream is its own whatever else runs. The start point x0 ~ U[0,1]^D is drawn from
//   std::mt19937_64(seed) (CRS2/ISRES/ESCH put it in their first population, MLSL starts
//   there; DIRECT ignores it and samples the box centre first). GN_DIRECT_L and GN_MLSL_LDS
//   (Sobol' start points) turned out deterministic: their results do not depend on the seed.
// - Evaluations are serial (worker 0) and exact (bound +inf). The adapter counts them itself,
//   tracks the best point itself (never opt.last_optimum_value) and never lets the objective
//   be called more than max_evaluations times.
// - An exception from the objective (or the iteration callback) is caught inside the NLopt
//   callback, opt.force_stop() is called, the best point so far is kept in last_result(), and
//   the exception is rethrown unchanged after optimize returns. nlopt::roundoff_limited ends a
//   run normally (stop_reason "nlopt:roundoff_limited"); our own stop criteria (target, wall
//   time, max_iterations, stall) use force_stop too and end normally.
// - Records: one per NloptSettings::record_every evaluations (a pseudo-iteration; a last,
//   shorter one when the run ends between), iteration 0 first; mean = mean cost of that
//   pseudo-iteration's evaluations; diversity, w, c1, c2 = kNotApplicable; state "-".
// - GN_MLSL_LDS: each LN_BOBYQA local search stops at local_xtol_rel or local_maxeval
//   evaluations (0 = max(4 (D + 1), budget / 10)); the global budget counts every evaluation.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "armtune/optimisers/optimizer.hpp"
#include "armtune/optimisers/settings.hpp"

namespace armtune {

// The algorithms the adapter runs, by NLopt's name: GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, GN_ESCH,
// GN_MLSL_LDS.
std::vector<std::string> nlopt_algorithm_names();

class NloptOptimizer final : public Optimizer {
 public:
  // algorithm: "GN_DIRECT_L" | "GN_CRS2_LM" | "GN_ISRES" | "GN_ESCH" | "GN_MLSL_LDS" (without
  //   the "nlopt:" prefix); anything else -> std::invalid_argument.
  // settings: validated here.
  NloptOptimizer(const std::string& algorithm, const NloptSettings& settings);
  OptimizationResult minimize(const Objective& objective, const StopCriteria& stop, std::uint64_t seed,
                              const IterationCallback& cb = {}, const RunControl* control = nullptr) override;
  std::string name() const override { return "nlopt:" + algorithm_; }

  // The last run's result; after minimize() threw, what was known when it stopped (best point
  // and value so far, evaluations, log) with stop_reason "exception".
  const OptimizationResult& last_result() const { return last_result_; }

 private:
  std::string algorithm_;
  NloptSettings settings_;
  OptimizationResult last_result_;
};

}  // namespace armtune
