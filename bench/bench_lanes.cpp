// Issue 13: whole 20 s paper-scenario evaluations (configs/paper.toml, RBF-IITSMC, refined
// Oustaloup, analytic ode3 plant, 200 000 ticks) in SIMD lanes against the scalar ClosedLoop, in
// the same binary; and the lane-ticks lost to lanes idling after early stops, with and without
// refilling. scripts/bench-report runs these in the -march=native build and in the default
// (portable, run-time dispatched) build and writes the ratios into docs/benchmarks.md.
//
// lanes/paper_20s/scalar          8 θ one after another through ClosedLoop::run
// lanes/paper_20s/<target>/<W>    the same 8 θ (W = 16: twice) through a LaneBatch of W lanes
//   counters: evaluations (per iteration), ticks (per evaluation); the report divides CPU time.
//   The 8 θ lie within ±20 % of the hand-set values, so every run covers the whole horizon.
// lanes/idle/refill:<0|1>         60 random θ of the paper's tuning space, bounded by the hand-set
//   J (most stop early, as in a tuning run), through 8 lanes; counters: idle (fraction of
//   simulated lane-ticks in lanes without a run), evaluations.
#include <benchmark/benchmark.h>

#include <limits>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "armtune/config/document.hpp"
#include "armtune/toolkit/lanes/lane_batch.hpp"
#include "armtune/toolkit/parameter_space.hpp"
#include "armtune/toolkit/readers/parameter_space_reader.hpp"
#include "bench_support.hpp"

namespace armtune::bench {
namespace {

constexpr int kThetas = 8;

// kThetas specs within ±20 % of the hand-set gains (fixed seed).
const std::vector<ControllerSpec>& near_hand_set() {
  static const std::vector<ControllerSpec> specs = [] {
    const Experiment& x = paper_experiment("analytic", Integrator::ode3);
    std::mt19937_64 rng(13);
    std::uniform_real_distribution<double> f(0.8, 1.2);
    std::vector<ControllerSpec> out;
    for (int k = 0; k < kThetas; ++k) {
      ControllerSpec s = x.controllers.at(Law::rbf_iitsmc);
      RbfIitsmcParams& p = std::get<RbfIitsmcParams>(s.params);
      for (Eigen::VectorXd* v : {&p.kp, &p.ki, &p.eta, &p.gamma})
        for (Eigen::Index i = 0; i < v->size(); ++i) (*v)[i] *= f(rng);
      p.mu *= f(rng) * 0.1 + 0.9;
      out.push_back(s);
    }
    return out;
  }();
  return specs;
}

bool all_ok(benchmark::State& state, const std::vector<RunResult>& results) {
  for (const RunResult& r : results)
    if (!r.ok()) {
      state.SkipWithError((std::string("a run ended ") + run_status_to_string(r.status) + ": " + r.reason).c_str());
      return false;
    }
  return true;
}

void BM_scalar(benchmark::State& state) {
  const Experiment& x = paper_experiment("analytic", Integrator::ode3);
  ClosedLoop loop = x.make_loop();
  std::vector<RunResult> results(kThetas);
  for (auto _ : state)
    for (int k = 0; k < kThetas; ++k) results[k] = loop.run(near_hand_set()[k], RunOptions{});
  if (!all_ok(state, results)) return;
  state.counters["evaluations"] = kThetas;
  state.counters["ticks"] = static_cast<double>(results.front().ticks);
  state.counters["J0"] = results.front().J;
}

void BM_lanes(benchmark::State& state, lanes::SimdTarget target, int lanes) {
  const Experiment& x = paper_experiment("analytic", Integrator::ode3);
  lanes::LaneOptions options;
  options.target = lanes::simd_target_name(target);
  options.lanes = lanes;
  lanes::LaneBatch batch(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, near_hand_set().front(),
                         options);
  std::vector<ControllerSpec> specs;
  while (static_cast<int>(specs.size()) < std::max(lanes, kThetas))
    for (const ControllerSpec& s : near_hand_set()) specs.push_back(s);
  std::vector<RunResult> results;
  for (auto _ : state) results = lanes::run_all(batch, specs);
  if (!all_ok(state, results)) return;
  state.counters["evaluations"] = static_cast<double>(specs.size());
  state.counters["ticks"] = static_cast<double>(results.front().ticks);
  state.counters["J0"] = results.front().J;
}

void BM_idle(benchmark::State& state, bool refill) {
  const Experiment& x = paper_experiment("analytic", Integrator::ode3);
  static const std::vector<ControllerSpec> specs = [&x] {
    const ParameterSpace space = read_parameter_spaces(x.doc->root().child("tuning"), x.nominal.dof()).at(Law::rbf_iitsmc);
    std::mt19937_64 rng(17);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<ControllerSpec> out;
    for (int k = 0; k < 60; ++k) {
      std::vector<double> theta(space.dimension());
      for (double& v : theta) v = u(rng);
      ControllerSpec s = x.controllers.at(Law::rbf_iitsmc);
      space.apply(theta.data(), s);
      out.push_back(s);
    }
    return out;
  }();
  const std::vector<double> bounds(specs.size(), 33.5);  // the hand-set J
  lanes::LaneOptions options;
  options.lanes = 8;
  double idle = 0.0;
  long ticks = 0;
  for (auto _ : state) {
    lanes::LaneBatch batch(x.nominal, x.true_model, x.scenario, x.plant, x.metrics, x.cost, specs.front(), options);
    lanes::run_all(batch, specs, bounds, refill);
    idle = 1.0 - static_cast<double>(batch.busy_lane_ticks()) / static_cast<double>(batch.lane_ticks());
    ticks = batch.busy_lane_ticks();
  }
  state.counters["idle"] = idle;
  state.counters["evaluations"] = static_cast<double>(specs.size());
  state.counters["busy_lane_ticks"] = static_cast<double>(ticks);
}

[[maybe_unused]] const bool registered = [] {
  benchmark::RegisterBenchmark("lanes/paper_20s/scalar", BM_scalar)->Iterations(1)->Unit(benchmark::kMillisecond);
  for (lanes::SimdTarget t : lanes::supported_simd_targets()) {
    const int width = lanes::simd_target_width(t);
    for (int lanes : {width, 2 * width})
      benchmark::RegisterBenchmark(
          ("lanes/paper_20s/" + std::string(lanes::simd_target_name(t)) + "/" + std::to_string(lanes)).c_str(),
          BM_lanes, t, lanes)
          ->Iterations(1)
          ->Unit(benchmark::kMillisecond);
  }
  for (bool refill : {false, true})
    benchmark::RegisterBenchmark(("lanes/idle/refill:" + std::to_string(refill ? 1 : 0)).c_str(), BM_idle, refill)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  return true;
}();

}  // namespace
}  // namespace armtune::bench
