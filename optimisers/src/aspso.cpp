#include "armtune/optimisers/aspso.hpp"

#include "armtune/config/enum_names.hpp"
#include "armtune/optimisers/swarm_core.hpp"

namespace armtune {

namespace {
constexpr EnumName<SwarmState> kSwarmStates[] = {{SwarmState::exploration, "exploration"},
                                                 {SwarmState::exploitation, "exploitation"},
                                                 {SwarmState::convergence, "convergence"},
                                                 {SwarmState::stagnation, "stagnation"}};
}  // namespace

const char* to_string(SwarmState state) { return enum_to_string(kSwarmStates, state); }

SwarmState aspso_state(double d_hat, std::size_t stall_count, const AspsoSettings& settings) {
  if (d_hat > settings.theta_hi) return SwarmState::exploration;
  if (d_hat > settings.theta_lo) return SwarmState::exploitation;
  return stall_count < settings.c_max ? SwarmState::convergence : SwarmState::stagnation;
}

SwarmCoefficients aspso_coefficients(double d_hat, const AspsoSettings& s) {
  return {s.w_min + (s.w_max - s.w_min) * d_hat, s.c1_min + (s.c1_max - s.c1_min) * d_hat,
          s.c2_max - (s.c2_max - s.c2_min) * d_hat};
}

AspsoOptimizer::AspsoOptimizer(const AspsoSettings& settings) : settings_(settings) { settings_.validate(); }

OptimizationResult AspsoOptimizer::minimize(const Objective& objective, const StopCriteria& stop, std::uint64_t seed,
                                            const IterationCallback& cb, const RunControl* control) {
  const AspsoSettings s = settings_;
  auto planner = [s](const SwarmStatus& status) {
    const SwarmState state = aspso_state(status.diversity, status.stall_count, s);
    const SwarmCoefficients k = aspso_coefficients(status.diversity, s);
    SwarmMove move;
    move.state = to_string(state);
    move.w = k.w;
    move.c1 = k.c1;
    move.c2 = k.c2;
    move.mutate = state == SwarmState::stagnation;
    return move;
  };
  return run_swarm(objective, stop, seed, cb, settings_, planner, DeMutation{s.mutate_fraction, s.de_F}, control);
}

}  // namespace armtune
