// Issue 2: the analytic dynamics of the paper's true UR3 (nominal × 1.2) — RNEA, CRBA, the
// Christoffel product C·v, the two-rate inverse dynamics M a + C(q,dq) v + G (the sliding-mode
// laws' nominal model) and one forward-dynamics evaluation — at states taken along the
// paper's computed-torque trajectory (256 states cycled, so no benchmark sees one fixed input).
#include <benchmark/benchmark.h>

#include <random>

#include "armtune/plants/dynamics.hpp"
#include "bench_support.hpp"

namespace armtune::bench {
namespace {

struct DynamicsFixture {
  ArmModel model;
  std::vector<Eigen::VectorXd> q, dq, ddq, tau;
  DynamicsFixture() : model(paper_experiment("analytic", Integrator::ode3).true_model) {
    const RecordedRun& run = recorded_ct_run();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-5.0, 5.0);
    const long stride = run.ticks / 256;
    for (long i = 0; i < 256; ++i) {
      q.emplace_back(run.q.row(i * stride).transpose());
      dq.emplace_back(run.dq.row(i * stride).transpose());
      tau.emplace_back(run.tau.row(i * stride).transpose());
      Eigen::VectorXd a(model.dof());
      for (Eigen::Index j = 0; j < a.size(); ++j) a[j] = u(rng);
      ddq.push_back(a);
    }
  }
};

const DynamicsFixture& fixture() {
  static const DynamicsFixture f;
  return f;
}

void BM_rnea(benchmark::State& state) {
  const DynamicsFixture& f = fixture();
  ArmData data(f.model);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(inverse_dynamics(f.model, data, f.q[i], f.dq[i], f.ddq[i]).data());
    i = (i + 1) & 255u;
  }
}

void BM_crba(benchmark::State& state) {
  const DynamicsFixture& f = fixture();
  ArmData data(f.model);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mass_matrix(f.model, data, f.q[i]).data());
    i = (i + 1) & 255u;
  }
}

void BM_coriolis_times(benchmark::State& state) {
  const DynamicsFixture& f = fixture();
  ArmData data(f.model);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(coriolis_times(f.model, data, f.q[i], f.dq[i], f.ddq[i]).data());
    i = (i + 1) & 255u;
  }
}

void BM_two_rate(benchmark::State& state) {
  const DynamicsFixture& f = fixture();
  ArmData data(f.model);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t j = (i + 1) & 255u;  // a second rate vector from another state
    benchmark::DoNotOptimize(inverse_dynamics_two_rate(f.model, data, f.q[i], f.dq[i], f.dq[j], f.ddq[i]).data());
    i = j;
  }
}

void BM_forward_dynamics(benchmark::State& state) {
  const DynamicsFixture& f = fixture();
  ArmData data(f.model);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(forward_dynamics(f.model, data, f.q[i], f.dq[i], f.tau[i]).data());
    i = (i + 1) & 255u;
  }
}

BENCHMARK(BM_rnea)->Name("dynamics/rnea");
BENCHMARK(BM_crba)->Name("dynamics/crba");
BENCHMARK(BM_coriolis_times)->Name("dynamics/coriolis_times");
BENCHMARK(BM_two_rate)->Name("dynamics/inverse_dynamics_two_rate");
BENCHMARK(BM_forward_dynamics)->Name("dynamics/forward_dynamics");

}  // namespace
}  // namespace armtune::bench
