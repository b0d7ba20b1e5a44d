// Issue 7: optimiser overhead per evaluation — armtune's ASPSO and standard PSO against
// pagmo2's pso (when built with pagmo) on a cheap 15-D function at the paper's budget
// (N = 60 particles, 30 iterations after the initial swarm = 1860 evaluations), one thread.
//   overhead per evaluation = time of a whole run / 1860 − the objective's own time per call
// (optimiser/objective_only: 1860 calls of the same function through armtune's Objective).
// Kept in its own binary: libpagmo adds ~60 ms to every process start (NOTES.md).
#include <benchmark/benchmark.h>

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "armtune/optimisers/aspso.hpp"
#include "armtune/optimisers/pso.hpp"
#include "armtune/toolkit/objective.hpp"

#ifdef ARMTUNE_BENCH_HAVE_PAGMO
#include <pagmo/algorithms/pso.hpp>
#include <pagmo/population.hpp>
#include <pagmo/problem.hpp>
#include <pagmo/types.hpp>
#endif

namespace armtune::bench {
namespace {

constexpr std::size_t kDim = 15;
constexpr std::size_t kSwarm = 60;
constexpr std::size_t kIterations = 30;
constexpr std::size_t kBudget = kSwarm * (kIterations + 1);  // 1860

// Shifted sphere on [0,1]^15: Σ (x_i − 0.3)², minimum 0 at x = 0.3.
inline double sphere(const double* x) {
  double s = 0.0;
  for (std::size_t i = 0; i < kDim; ++i) {
    const double d = x[i] - 0.3;
    s += d * d;
  }
  return s;
}

class SphereObjective final : public Objective {
 public:
  std::size_t dimension() const override { return kDim; }
  Evaluation evaluate(const double* x, double, std::size_t) const override { return Evaluation{sphere(x), false}; }
};

void set_counters(benchmark::State& state, std::size_t evaluations, double best) {
  state.counters["evaluations"] = static_cast<double>(evaluations);
  state.counters["per_eval"] = benchmark::Counter(static_cast<double>(evaluations),
                                                  benchmark::Counter::kIsIterationInvariantRate |
                                                      benchmark::Counter::kInvert);
  state.counters["best"] = best;
}

void BM_objective_only(benchmark::State& state) {
  const SphereObjective f;
  const Objective& obj = f;
  std::vector<double> xs(kBudget * kDim);
  for (std::size_t i = 0; i < xs.size(); ++i) xs[i] = static_cast<double>((i * 7919) % 1000) / 1000.0;
  double acc = 0.0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < kBudget; ++i) acc += obj.evaluate(&xs[i * kDim], 0.0, 0).value;
    benchmark::DoNotOptimize(std::as_const(acc));  // const: GB 1.7's non-const overload ("+r") garbles doubles
  }
  set_counters(state, kBudget, 0.0);
}

StopCriteria paper_budget() {
  StopCriteria stop;
  stop.max_evaluations = kBudget;
  return stop;
}

// A whole run of a swarm optimiser at the paper's budget on one thread.
template <class Optimizer, class Settings>
void BM_swarm(benchmark::State& state) {
  Settings s;
  s.swarm_size = kSwarm;
  s.threads = 1;
  Optimizer opt(s);
  const SphereObjective f;
  OptimizationResult r;
  std::uint64_t seed = 1;
  for (auto _ : state) {
    r = opt.minimize(f, paper_budget(), seed++);
    benchmark::DoNotOptimize(std::as_const(r.best_value));
  }
  set_counters(state, r.evaluations, r.best_value);
}

BENCHMARK(BM_objective_only)->Name("optimiser/objective_only")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_swarm<AspsoOptimizer, AspsoSettings>)->Name("optimiser/aspso")->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_swarm<PsoOptimizer, PsoSettings>)->Name("optimiser/pso")->Unit(benchmark::kMicrosecond);

#ifdef ARMTUNE_BENCH_HAVE_PAGMO
// The same function as a pagmo user-defined problem.
struct SphereProblem {
  pagmo::vector_double fitness(const pagmo::vector_double& x) const { return {sphere(x.data())}; }
  std::pair<pagmo::vector_double, pagmo::vector_double> get_bounds() const {
    return {pagmo::vector_double(kDim, 0.0), pagmo::vector_double(kDim, 1.0)};
  }
};

void BM_pagmo_pso(benchmark::State& state) {
  const pagmo::problem prob{SphereProblem{}};
  unsigned seed = 1;
  unsigned long long fevals = 0;
  double best = 0.0;
  for (auto _ : state) {
    // Population (60 evaluations) + 30 generations of 60: the same 1860 evaluations. pagmo's
    // default pso settings (variant 5, constriction, lbest ring of 4 neighbours).
    pagmo::population pop{prob, kSwarm, seed};
    pagmo::pso algo{static_cast<unsigned>(kIterations), 0.7298, 2.05, 2.05, 0.5, 5u, 2u, 4u, false, seed};
    pop = algo.evolve(pop);
    ++seed;
    fevals = pop.get_problem().get_fevals();
    best = pop.champion_f()[0];
    benchmark::DoNotOptimize(std::as_const(best));
  }
  set_counters(state, static_cast<std::size_t>(fevals), best);
}

BENCHMARK(BM_pagmo_pso)->Name("optimiser/pagmo_pso")->Unit(benchmark::kMicrosecond);
#endif

}  // namespace
}  // namespace armtune::bench
