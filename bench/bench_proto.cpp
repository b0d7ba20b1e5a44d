// Prototypes behind the optimisation proposals in docs/benchmarks.md (plants/src/dynamics.cpp
// is not ours to edit, so the pieces are measured in isolation):
//   proto/forward_kinematics      one FK pass (each public algorithm starts with one; the
//                                 controller's tick makes two at the same q)
//   proto/llt_solve/dynamic_6x6   what forward_dynamics does now: LLT<MatrixXd> + solveInPlace
//   proto/llt_solve/fixed_6x6     the same factor-and-solve with Eigen::Matrix<double, 6, 6>
// The inputs are the true UR3's mass matrices at 256 states of the paper trajectory; the fixed
// variant is checked against the dynamic one (max_diff counter).
// GCC 12 with -march=native (AVX-512) reports a false -Wmaybe-uninitialized inside
// _mm512_extractf64x4_pd when it inlines Eigen's dynamic-size LLT solve, which is exactly what is
// measured here; the warning is about the intrinsic's don't-care lanes, not about our data.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>

#include "armtune/plants/dynamics.hpp"
#include "bench_support.hpp"

namespace armtune::bench {
namespace {

struct ProtoFixture {
  ArmModel model;
  std::vector<Eigen::VectorXd> q, b;
  std::vector<Eigen::MatrixXd> M;
  ProtoFixture() : model(paper_experiment("analytic", Integrator::ode3).true_model) {
    ArmData data(model);
    const RecordedRun& run = recorded_ct_run();
    const long stride = run.ticks / 256;
    for (long i = 0; i < 256; ++i) {
      q.emplace_back(run.q.row(i * stride).transpose());
      b.emplace_back(run.tau.row(i * stride).transpose());
      M.push_back(mass_matrix(model, data, q.back()));
    }
  }
};

const ProtoFixture& proto() {
  static const ProtoFixture f;
  return f;
}

void BM_forward_kinematics(benchmark::State& state) {
  const ProtoFixture& f = proto();
  ArmData data(f.model);
  std::size_t i = 0;
  for (auto _ : state) {
    forward_kinematics(f.model, data, f.q[i]);
    benchmark::DoNotOptimize(data.inertia_world.back().data());
    i = (i + 1) & 255u;
  }
}

void BM_llt_dynamic(benchmark::State& state) {
  const ProtoFixture& f = proto();
  Eigen::LLT<Eigen::MatrixXd> llt(6);
  Eigen::VectorXd x(6);
  std::size_t i = 0;
  for (auto _ : state) {
    llt.compute(f.M[i]);
    x = f.b[i];
    llt.solveInPlace(x);
    benchmark::DoNotOptimize(x.data());
    i = (i + 1) & 255u;
  }
}

void BM_llt_fixed(benchmark::State& state) {
  const ProtoFixture& f = proto();
  if (f.model.dof() != 6) {
    state.SkipWithError("the fixed-size prototype is for a 6-DOF arm");
    return;
  }
  std::vector<Eigen::Matrix<double, 6, 6>> M(f.M.begin(), f.M.end());
  std::vector<Eigen::Matrix<double, 6, 1>> b(f.b.begin(), f.b.end());
  Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt;
  Eigen::Matrix<double, 6, 1> x;
  std::size_t i = 0;
  for (auto _ : state) {
    llt.compute(M[i]);
    x = b[i];
    llt.solveInPlace(x);
    benchmark::DoNotOptimize(x.data());
    i = (i + 1) & 255u;
  }
  double diff = 0.0;
  for (std::size_t k = 0; k < 256; ++k) {
    const Eigen::VectorXd ref = f.M[k].llt().solve(f.b[k]);
    const Eigen::Matrix<double, 6, 1> fixed = M[k].llt().solve(b[k]);
    for (int j = 0; j < 6; ++j) diff = std::max(diff, std::abs(ref[j] - fixed[j]) / (1.0 + std::abs(ref[j])));
  }
  state.counters["max_rel_diff"] = diff;
}

BENCHMARK(BM_forward_kinematics)->Name("proto/forward_kinematics");
BENCHMARK(BM_llt_dynamic)->Name("proto/llt_solve/dynamic_6x6");
BENCHMARK(BM_llt_fixed)->Name("proto/llt_solve/fixed_6x6");

}  // namespace
}  // namespace armtune::bench
