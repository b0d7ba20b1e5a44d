// Issue 7: throughput of the tuning cost on the optimisers' thread pool. One batch = 20 points
// of the paper's 15-D space θ = [kp, ki, μ, η_1..η_6, γ_1..γ_6], each a 1 s closed-loop run
// (paper scenario on the analytic ode3 plant, RBF-IITSMC), evaluated by BatchEvaluator over
// TuningCost (one ClosedLoop per worker). The bounds here are ±20 % around the hand-set values
// so that no run diverges or stops early: every evaluation costs the same 10 000 ticks, and the
// thread scaling is not blurred by uneven work. Target (2-core machine): 2 threads >= 1.9× one.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "armtune/optimisers/batch_evaluator.hpp"
#include "armtune/toolkit/parameter_space.hpp"
#include "armtune/toolkit/tuning_cost.hpp"
#include "bench_support.hpp"

namespace armtune::bench {
namespace {

constexpr std::size_t kBatch = 20;

struct ThroughputFixture {
  std::unique_ptr<TuningCost> cost;
  std::vector<double> points, bounds;
  std::vector<double> serial;  // worker-0 values of every point, evaluated one by one
  ThroughputFixture() {
    const Experiment& x = paper_experiment("analytic", Integrator::ode3, 1.0);
    const RbfIitsmcParams& hand = std::get<RbfIitsmcParams>(x.controllers.at(Law::rbf_iitsmc).params);
    const int n = x.nominal.dof();
    std::vector<ParameterDef> defs;
    auto add = [&defs](const char* name, int joint, double lo, double hi) {
      ParameterDef d;
      d.name = name;
      d.joint = joint;
      d.lower = lo;
      d.upper = hi;
      defs.push_back(d);
    };
    add("kp", -1, 0.8 * hand.kp[0], 1.2 * hand.kp[0]);
    add("ki", -1, 0.8 * hand.ki[0], 1.2 * hand.ki[0]);
    add("mu", -1, 0.45, 0.55);
    for (int j = 0; j < n; ++j) add("eta", j, 0.8 * hand.eta[j], 1.2 * hand.eta[j]);
    for (int j = 0; j < n; ++j) add("gamma", j, 0.8 * hand.gamma[j], 1.2 * hand.gamma[j]);
    cost = std::make_unique<TuningCost>(x, ParameterSpace(Law::rbf_iitsmc, n, defs), 2);
    const std::size_t D = cost->dimension();
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    points.resize(kBatch * D);
    for (double& p : points) p = u(rng);
    bounds.assign(kBatch, std::numeric_limits<double>::infinity());
    for (std::size_t i = 0; i < kBatch; ++i) serial.push_back(cost->evaluate(&points[i * D], bounds[i], 0).value);
  }
};

void BM_cost_batch(benchmark::State& state) {
  static const ThroughputFixture f;
  BatchEvaluator pool(*f.cost, static_cast<std::size_t>(state.range(0)));
  std::vector<Evaluation> out(kBatch);
  for (auto _ : state) {
    pool.evaluate(f.points.data(), f.bounds.data(), kBatch, out.data());
    benchmark::ClobberMemory();
  }
  double diff = 0.0;
  for (std::size_t i = 0; i < kBatch; ++i) diff = std::max(diff, std::abs(out[i].value - f.serial[i]));
  state.counters["threads_used"] = static_cast<double>(pool.threads());
  state.counters["evals_per_s"] = benchmark::Counter(static_cast<double>(kBatch), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["max_diff_vs_serial"] = diff;  // must be 0: results do not depend on threads
}

BENCHMARK(BM_cost_batch)
    ->Name("tuning_cost/batch20_1s/threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->MeasureProcessCPUTime()  // cpu_time = CPU of all threads: per-evaluation cost at 1 vs 2 threads
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace armtune::bench
