#include "armtune/optimisers/pso.hpp"

#include <algorithm>

#include "armtune/optimisers/swarm_core.hpp"

namespace armtune {

double pso_inertia(std::size_t t, std::size_t planned, const PsoSettings& s) {
  if (planned <= 1) return s.w_start;
  const double u = static_cast<double>(std::clamp<std::size_t>(t, 1, planned) - 1) / static_cast<double>(planned - 1);
  return s.w_start + (s.w_end - s.w_start) * u;
}

PsoOptimizer::PsoOptimizer(const PsoSettings& settings) : settings_(settings) { settings_.validate(); }

OptimizationResult PsoOptimizer::minimize(const Objective& objective, const StopCriteria& stop, std::uint64_t seed,
                                          const IterationCallback& cb, const RunControl* control) {
  const PsoSettings s = settings_;
  auto planner = [s](const SwarmStatus& status) {
    SwarmMove move;
    move.w = pso_inertia(status.iteration, status.planned_iterations, s);
    move.c1 = s.c1;
    move.c2 = s.c2;
    return move;
  };
  return run_swarm(objective, stop, seed, cb, settings_, planner, DeMutation{}, control);
}

}  // namespace armtune
