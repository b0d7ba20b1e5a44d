// Settings of every optimiser behind `make_optimizer` (method.md §7). Each struct's settings are
// described once, in its FieldTable (aspso_fields() …, settings.cpp): config key, member,
// allowed range, unit. That table is the [tuning.*] reader, validate() and the record writer.
// validate() throws std::invalid_argument naming the field, its value and the allowed range,
// e.g. "aspso.theta_lo = 0.4: must be < aspso.theta_hi = 0.3". Every key is required in a
// config, so the initialisers below are what a program using the library directly gets (they
// equal configs/paper.toml); the values a run uses come from its config.
#pragma once

#include <cstddef>
#include <string>

#include <vector>

namespace armtune {

template <class S>
class FieldTable;

// What a particle does at a face of the box [0,1]^D (method.md §7).
enum class BoundHandling {
  clamp,    // x clamped to the face, that velocity component zeroed
  reflect,  // x mirrored at the face, that velocity component negated
};
// Its one string table (settings.cpp): "clamp" | "reflect".
const char* bound_handling_to_string(BoundHandling handling);
// True, and *handling set, for "clamp" or "reflect".
bool string_to_bound_handling(const std::string& text, BoundHandling* handling);
std::vector<std::string> bound_handling_names();

// What ASPSO and standard PSO share: the swarm, its velocity clamp and bound handling, early
// termination and the evaluation threads. Lengths are in normalised units (the box is [0,1]^D,
// so a length of 0.2 is 20 % of every coordinate's range).
struct SwarmSettings {
  std::size_t swarm_size = 60;                          // N, particles
  double velocity_clamp = 0.2;                          // |v_d| <= this, in (0, 1]
  BoundHandling bound_handling = BoundHandling::clamp;  // see BoundHandling
  bool early_termination = true;                        // pass the particle's pbest cost as the evaluation bound
  // Evaluation threads; 0 = every core (resolve_threads, toolkit/parallel.hpp). Not a config key
  // of the optimiser: the caller sets it from tuning.threads or --threads.
  std::size_t threads = 0;
};

// ASPSO, the state-aware adaptive PSO (method.md §7).
struct AspsoSettings : SwarmSettings {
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

  void validate() const;  // by aspso_fields(); swarm_size >= 4 (DE/rand/1 needs three others)
};

// Standard PSO baseline (method.md §7): inertia falls linearly from w_start to w_end over the
// iteration budget, fixed c1, c2; initialisation, clamp and bound handling as ASPSO.
struct PsoSettings : SwarmSettings {
  double w_start = 0.9;  // inertia at the first move, in [0, 1]
  double w_end = 0.4;    // inertia at the last move of the budget, in [0, 1]
  double c1 = 2.0;       // cognitive coefficient, >= 0
  double c2 = 2.0;       // social coefficient, >= 0

  void validate() const;  // by pso_fields()
};

// NLopt global baselines (method.md §7). NLopt evaluates serially, with the exact bound +inf.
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

  void validate() const;  // by nlopt_fields()
};

// Everything `make_optimizer` may need; only the part of the chosen optimiser is read.
struct OptimizerSettings {
  AspsoSettings aspso;
  PsoSettings pso;
  NloptSettings nlopt;
};

// The settings tables ([tuning.aspso], [tuning.pso], [tuning.nlopt]; early_termination is read
// from [tuning], shared by both swarms). Include armtune/config/fields.hpp to use them.
const FieldTable<AspsoSettings>& aspso_fields();
const FieldTable<PsoSettings>& pso_fields();
const FieldTable<NloptSettings>& nlopt_fields();

}  // namespace armtune
