// ASPSO, the paper's state-aware adaptive PSO (method.md §7.3). The swarm loop, its order of
// operations, initialisation and DE/rand/1 move are documented in swarm_core.hpp; this file
// adds what makes it ASPSO: the state machine on the normalised diversity d̂ and the stagnation
// counter c, and the adaptive coefficients.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "armtune/optimisers/optimizer.hpp"
#include "armtune/optimisers/settings.hpp"

namespace armtune {

enum class SwarmState { exploration, exploitation, convergence, stagnation };

// Its one string table (aspso.cpp): "exploration" | "exploitation" | "convergence" | "stagnation"
// (the record's state column).
const char* to_string(SwarmState state);

// method.md §7.3 state table (7.4). d_hat: normalised diversity in [0,1]; stall_count: c, iterations
// without a strict improvement of gbest since the last reset.
//   d̂ > θ_hi → exploration; θ_lo < d̂ ≤ θ_hi → exploitation;
//   d̂ ≤ θ_lo and c < c_max → convergence; d̂ ≤ θ_lo and c ≥ c_max → stagnation.
SwarmState aspso_state(double d_hat, std::size_t stall_count, const AspsoSettings& settings);

struct SwarmCoefficients {
  double w = 0.0;   // inertia
  double c1 = 0.0;  // cognitive (towards pbest)
  double c2 = 0.0;  // social (towards gbest)
};

// method.md §7.3 (7.5): w = w_min + (w_max − w_min) d̂, c1 = c1_min + (c1_max − c1_min) d̂,
// c2 = c2_max − (c2_max − c2_min) d̂. High diversity: inertia and self-trust; low: follow gbest.
SwarmCoefficients aspso_coefficients(double d_hat, const AspsoSettings& settings);

class AspsoOptimizer final : public Optimizer {
 public:
  // settings: validated here (std::invalid_argument on a bad field).
  explicit AspsoOptimizer(const AspsoSettings& settings);
  // In a stagnation iteration the worst mutate_fraction·N particles (by pbest cost) take the
  // DE/rand/1 move and the rest the usual velocity update with the coefficients of d̂; c is
  // then reset. Records carry d̂, the state, w, c1, c2 and the number mutated.
  OptimizationResult minimize(const Objective& objective, const StopCriteria& stop, std::uint64_t seed,
                              const IterationCallback& cb = {}, const RunControl* control = nullptr) override;
  std::string name() const override { return "aspso"; }
  const AspsoSettings& settings() const { return settings_; }

 private:
  AspsoSettings settings_;
};

}  // namespace armtune
