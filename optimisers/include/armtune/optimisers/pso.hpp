// Standard PSO baseline (method.md §7.4): the swarm loop of swarm_core.hpp (same initialisation,
// velocity clamp, bound handling and budget as ASPSO) with a linearly falling inertia and fixed
// c1, c2, and no DE move. Records carry d̂ (for comparison), state "-", w, c1, c2.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "armtune/optimisers/optimizer.hpp"
#include "armtune/optimisers/settings.hpp"

namespace armtune {

// Inertia of move t (1-based) of T planned moves: w_start at t = 1, w_end at t = T, linear in
// between (w_start when T = 1); held at w_end for t > T.
double pso_inertia(std::size_t t, std::size_t planned, const PsoSettings& settings);

class PsoOptimizer final : public Optimizer {
 public:
  // settings: validated here (std::invalid_argument on a bad field).
  explicit PsoOptimizer(const PsoSettings& settings);
  OptimizationResult minimize(const Objective& objective, const StopCriteria& stop, std::uint64_t seed,
                              const IterationCallback& cb = {}, const RunControl* control = nullptr) override;
  std::string name() const override { return "pso"; }
  const PsoSettings& settings() const { return settings_; }

 private:
  PsoSettings settings_;
};

}  // namespace armtune
