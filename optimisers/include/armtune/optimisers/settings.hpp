// Settings of every optimiser behind `make_optimizer` (SPEC §7). Plain aggregates so a config
// reader can fill them field by field; each has `validate()`, which throws
// std::invalid_argument naming the field and its allowed range. Defaults are ours where the
// paper gives none (SPEC §7 lists them); a config file should restate them, not rely on them.
#pragma once

#include <cstddef>
#include <string>

namespace armtune {

// ASPSO, the state-aware adaptive PSO (SPEC §7). All lengths are in normalised units (the box
// is [0,1]^D, so a length of 0.2 is 20 % of every coordinate's range).
struct AspsoSettings {
  std::size_t swarm_size = 60;   // N, particles (>= 4: DE/rand/1 needs three others)
  double theta_hi = 0.3;         // d̂ above this: exploration, in (theta_lo, 1]
  double theta_lo = 0.05;        // d̂ at or below this: convergence/stagnation, in (0, theta_hi)
  std::size_t c_max = 3;         // iterations without gbest improvement that mean stagnation (>= 1)
  double w_min = 0.4;            // inertia at d̂ = 0 ...
  double w_max = 0.9;            // ... and at d̂ = 1; 0 <= w_min <= w_max <= 1
  double c1_min = 0.5;           // cognitive coefficient at d̂ = 0 ...
  double c1_max = 2.5;           // ... and at d̂ = 1; 0 <= c1_min <= c1_max
  double c2_min = 0.5;           // social coefficient at d̂ = 1 ...
  double c2_max = 2.5;           // ... and at d̂ = 0; 0 <= c2_min <= c2_max
  double mutate_fraction = 0.4;  // share of the swarm (worst by pbest cost) mutated, in (0, 1]
  double de_F = 0.5;             // DE/rand/1 scale factor F, in (0, 2]
  double velocity_clamp = 0.2;   // |v_d| <= this, normalised units, in (0, 1]
  std::string bound_handling = "clamp";  // "clamp" (and zero that velocity) or "reflect"
  bool early_termination = true;         // pass the particle's pbest cost as the evaluation bound
  std::size_t threads = 0;  // evaluation threads; 0 = hardware concurrency (<= max_workers)

  void validate() const;  // throws std::invalid_argument("aspso.<field> must be ...")
};

// Standard PSO baseline (SPEC §7): inertia falls linearly from w_start to w_end over the
// iteration budget, fixed c1, c2; initialisation, clamp and bound handling as ASPSO.
struct PsoSettings {
  std::size_t swarm_size = 60;           // N, particles (>= 1)
  double w_start = 0.9;                  // inertia at the first move, in [0, 1]
  double w_end = 0.4;                    // inertia at the last move of the budget, in [0, 1]
  double c1 = 2.0;                       // cognitive coefficient, >= 0
  double c2 = 2.0;                       // social coefficient, >= 0
  double velocity_clamp = 0.2;           // |v_d| <= this, normalised units, in (0, 1]
  std::string bound_handling = "clamp";  // "clamp" or "reflect"
  bool early_termination = true;         // pass the particle's pbest cost as the evaluation bound
  std::size_t threads = 0;  // evaluation threads; 0 = hardware concurrency (<= max_workers)

  void validate() const;  // throws std::invalid_argument("pso.<field> must be ...")
};

// NLopt global baselines (SPEC §7). NLopt evaluates serially, with the exact bound +inf.
struct NloptSettings {
  // Evaluations per pseudo-iteration record, so convergence curves line up with a swarm's
  // (one record per swarm_size evaluations); set it to the swarm size used for comparison.
  std::size_t record_every = 60;  // >= 1
  // Population of GN_CRS2_LM / GN_ISRES / GN_ESCH; 0 = NLopt's own default.
  std::size_t population = 0;
  // Evaluation cap of each LN_BOBYQA local search inside GN_MLSL_LDS; 0 = automatic:
  // max(4 (D + 1), budget / 10), i.e. room for BOBYQA's 2D + 1 start-up points plus a few
  // model steps, and at least ~10 local searches per run.
  std::size_t local_maxeval = 0;
  double local_xtol_rel = 1e-6;  // relative x tolerance of each local search, > 0

  void validate() const;  // throws std::invalid_argument("nlopt.<field> must be ...")
};

// Everything `make_optimizer` may need; only the part of the chosen optimiser is read.
struct OptimizerSettings {
  AspsoSettings aspso;
  PsoSettings pso;
  NloptSettings nlopt;
};

}  // namespace armtune
