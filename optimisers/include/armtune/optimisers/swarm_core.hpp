// The particle-swarm machinery ASPSO and standard PSO share (method.md §7.2): initialisation,
// velocity update, velocity clamp, bound handling, the DE/rand/1 stagnation move, parallel
// evaluation with per-particle bounds, pbest/gbest bookkeeping, stop criteria and the log.
// The two optimisers differ only in how they choose each iteration's coefficients (a
// SwarmPlanner), so neither duplicates this loop.
//
// Order of operations (all in normalised coordinates, all random numbers drawn serially on the
// calling thread from one std::mt19937_64 seeded with the run's seed):
//   Initialisation (iteration 0):
//     x_i ~ U[0,1]^D for i = 0..N-1 (particle by particle, coordinate by coordinate), then
//     v_i ~ U[-vmax/2, vmax/2]^D in the same order (vmax = velocity_clamp);
//     evaluate every x_i exactly (bound +inf); pbest_i = x_i; gbest = lowest pbest cost
//     (ties: lowest index); D_max = D(0); record 0; check the stop criteria.
//   Iteration t = 1, 2, ...:
//     1. diversity D(t) = (1/N) Σ_i ‖x_i − x̄‖² of the current positions (the ones evaluated
//        last); D_max = max(D_max, D(t)); d̂ = D(t) / D_max (0 if D_max = 0);
//     2. the planner picks state, w, c1, c2 and whether to mutate from (t, T, d̂, c), where c
//        counts consecutive iterations without a strict improvement of gbest;
//     3. move, particle by particle in index order (gbest is that of step 0: synchronous):
//        - if mutating, the worst m = round(mutate_fraction·N) particles ranked by pbest cost
//          (ties: higher index counts as worse) get DE/rand/1: x_i ← x_r1 + F (x_r2 − x_r3),
//          r1, r2, r3 distinct and ≠ i, uniform over the whole swarm, using the positions
//          before this move (a snapshot, so the order of mutation does not matter); v_i ← 0;
//          bound handling; c ← 0;
//        - every other particle: per coordinate d draw r1 then r2 ~ U[0,1),
//          v ← w v + c1 r1 (pbest − x) + c2 r2 (gbest − x), clamp v to ±vmax, x ← x + v,
//          bound handling ("clamp": x clamped to [0,1] and that velocity component zeroed;
//          "reflect": x mirrored at the violated face and that velocity component negated);
//     4. evaluate the moved particles in parallel, particle i with bound pbest_i's cost when
//        early termination is on (else +inf); a truncated value exceeds the bound, so it can
//        never replace a pbest and the bookkeeping stays exact;
//     5. pbest_i ← x_i where the cost is strictly lower; gbest likewise; c ← 0 if gbest
//        improved strictly, else c + 1;
//     6. record t, callback, stop criteria.
// Budget: every iteration costs N evaluations; when fewer remain, only particles 0..r−1 move
// and are evaluated, so a run uses exactly max_evaluations (or stops earlier on another
// criterion). T, the planned number of iterations passed to the planner, is
// min(max_iterations, ceil((max_evaluations − N) / N)).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <random>
#include <string>

#include "armtune/optimisers/optimizer.hpp"
#include "armtune/optimisers/settings.hpp"

namespace armtune {

// ASPSO's stagnation move (method.md §7); a planner that never mutates needs none.
struct DeMutation {
  double mutate_fraction = 0.0;  // share of the swarm the move mutates, in (0, 1]
  double de_F = 0.0;             // DE/rand/1 scale factor
};

// What a planner sees at the start of iteration t.
struct SwarmStatus {
  std::size_t iteration = 1;           // t >= 1
  std::size_t planned_iterations = 1;  // T (see the file comment), >= 1
  double diversity = 0.0;              // d̂(t) in [0,1]
  std::size_t stall_count = 0;         // c: iterations without strict gbest improvement
};

// What a planner decides for iteration t.
struct SwarmMove {
  std::string state = "-";  // written to the record
  double w = 0.0, c1 = 0.0, c2 = 0.0;
  bool mutate = false;  // apply the DE/rand/1 move to the worst particles, reset c
};

using SwarmPlanner = std::function<SwarmMove(const SwarmStatus&)>;

// Runs the loop described in the file comment with the shared settings of either swarm
// (already validated) and, when the planner mutates, ASPSO's DE move. Throws
// std::invalid_argument for a bad stop criterion, an objective of dimension 0 or a resume state
// of other sizes; rethrows an exception of the objective.
// control (optional, run_control.hpp): after each iteration's record and callback, the stop
// criteria are checked, then control->stop_requested (only when none holds), then
// control->checkpoint is handed the state — everything the next iteration reads, the generator
// included. Continuing from such a state (control->resume) gives the uninterrupted run's bits.
OptimizationResult run_swarm(const Objective& objective, const StopCriteria& stop, std::uint64_t seed,
                             const IterationCallback& cb, const SwarmSettings& swarm, const SwarmPlanner& planner,
                             const DeMutation& mutation = {}, const RunControl* control = nullptr);

// D = (1/N) Σ_i ‖x_i − x̄‖² (method.md §7.2). positions: n × d values, row-major.
double swarm_diversity(const double* positions, std::size_t n, std::size_t d);

// Applies bound handling to one coordinate: x to [0,1]; v (its velocity component) zeroed by
// clamp, negated by each reflection.
void handle_bounds(double& x, double& v, BoundHandling handling);

// Portable draws from a 64-bit Mersenne Twister (the standard distributions' algorithms are
// implementation-defined, these are not): a double in [0,1) with 53 random bits, and an index
// in [0, n) without modulo bias (n >= 1).
double uniform01(std::mt19937_64& rng);
std::size_t uniform_index(std::mt19937_64& rng, std::size_t n);

}  // namespace armtune
