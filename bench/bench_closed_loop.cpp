// Issue 3: the closed loop of the paper scenario (configs/paper.toml: RBF-IITSMC with the refined
// Oustaloup filter, N = 5, on 6 joints; +20 % true model, friction, disturbance, impact at 5 s).
//
// closed_loop/run_20s/<plant>: one whole ClosedLoop::run (record off, as in tuning): 200 000
//   ticks; per_step = run time / ticks. Target (analytic ode3) <= 2.5 µs per step.
// controller/<law>_tick: one control tick of the law alone, fed the states of a recorded
//   computed-torque run (reference precomputed), so the loop's time can be split into law,
//   plant and bookkeeping.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <string>
#include <utility>

#include "armtune/toolkit/closed_loop.hpp"
#include "bench_support.hpp"

namespace armtune::bench {
namespace {

ClosedLoop& paper_loop(const std::string& kind, Integrator integrator) {
  static std::map<std::string, std::unique_ptr<ClosedLoop>> loops;
  const std::string key = kind + (integrator == Integrator::rk4 ? "/rk4" : "/ode3");
  auto it = loops.find(key);
  if (it == loops.end())
    it = loops.emplace(key, std::make_unique<ClosedLoop>(paper_experiment(kind, integrator).make_loop())).first;
  return *it->second;
}

void BM_closed_loop_run(benchmark::State& state, const std::string& kind, Integrator integrator) {
  const Experiment& x = paper_experiment(kind, integrator);
  ClosedLoop& loop = paper_loop(kind, integrator);
  const ControllerSpec& spec = x.selected();
  RunOptions options;  // record off, no bound: the full horizon
  RunResult r;
  for (auto _ : state) {
    r = loop.run(spec, options);
    benchmark::DoNotOptimize(std::as_const(r.J));  // const: GB 1.7's non-const overload ("+r") garbles doubles
  }
  if (r.status != RunStatus::ok) {
    state.SkipWithError((std::string("run ended ") + run_status_to_string(r.status) + ": " + r.reason).c_str());
    return;
  }
  state.counters["steps"] = static_cast<double>(r.ticks);
  state.counters["per_step"] = benchmark::Counter(
      static_cast<double>(r.ticks), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["J"] = r.J;
}

struct ControllerFixture {
  RowMatrix q_d, dq_d, ddq_d;
  ControllerFixture() {
    const Experiment& x = paper_experiment("analytic", Integrator::ode3);
    const RecordedRun& run = recorded_ct_run();
    const int n = x.nominal.dof();
    q_d.resize(run.ticks, n);
    dq_d.resize(run.ticks, n);
    ddq_d.resize(run.ticks, n);
    Eigen::VectorXd a(n), b(n), c(n);
    for (long k = 0; k < run.ticks; ++k) {
      x.scenario.reference.evaluate(static_cast<double>(k) * run.h, a, b, c);
      q_d.row(k) = a.transpose();
      dq_d.row(k) = b.transpose();
      ddq_d.row(k) = c.transpose();
    }
  }
};

void BM_controller_tick(benchmark::State& state, Law law) {
  static const ControllerFixture f;
  const Experiment& x = paper_experiment("analytic", Integrator::ode3);
  const RecordedRun& run = recorded_ct_run();
  const int n = x.nominal.dof();
  std::unique_ptr<Controller> c = make_controller(x.controllers.at(law), x.nominal, run.h);
  c->reset();
  Eigen::VectorXd q(n), dq(n), qd(n), dqd(n), ddqd(n), tau(n);
  long k = 0;
  for (auto _ : state) {
    if (k == run.ticks) {
      k = 0;
      c->reset();
    }
    q = run.q.row(k).transpose();
    dq = run.dq.row(k).transpose();
    qd = f.q_d.row(k).transpose();
    dqd = f.dq_d.row(k).transpose();
    ddqd = f.ddq_d.row(k).transpose();
    c->compute(static_cast<double>(k) * run.h, q, dq, qd, dqd, ddqd, tau);
    benchmark::DoNotOptimize(tau.data());
    ++k;
  }
}

[[maybe_unused]] const bool registered = [] {
  const struct {
    const char* name;
    const char* kind;
    Integrator integrator;
  } plants[] = {{"analytic_ode3", "analytic", Integrator::ode3},
                {"analytic_rk4", "analytic", Integrator::rk4},
                {"ode", "ode", Integrator::ode3}};
  for (const auto& p : plants) {
    benchmark::RegisterBenchmark((std::string("closed_loop/run_20s/rbf_iitsmc/") + p.name).c_str(),
                                 BM_closed_loop_run, std::string(p.kind), p.integrator)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  }
  for (Law law : {Law::rbf_iitsmc, Law::computed_torque}) {
    std::string name = law_to_string(law);
    for (char& ch : name)
      if (ch == '-') ch = '_';
    benchmark::RegisterBenchmark(("controller/" + name + "_tick").c_str(), BM_controller_tick, law);
  }
  return true;
}();

}  // namespace
}  // namespace armtune::bench
