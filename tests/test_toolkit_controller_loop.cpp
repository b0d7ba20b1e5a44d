// Control laws in the closed loop with X = 0 (true model = nominal): each sliding-mode law
// reaches its boundary layer and tracks (method.md §3); no allocation in compute().
#include <gtest/gtest.h>

#include "controller_fixtures.hpp"

namespace armtune {
namespace {

using namespace ctrl_test;  // NOLINT: the shared test fixtures
using Eigen::MatrixXd;
using Eigen::VectorXd;

// ============================================================================ X = 0 closed loop

// True model = nominal, no friction, no disturbance, RK4 plant: the lumped uncertainty X is 0
// (method.md (1.10)), so each sliding-mode law must drive s into its boundary layer and e to 0 (method.md (3.4)).
struct IdealRun {
  RunResult r;
  double t_enter = 0.0;                 // s: from here on |s_i| <= Phi_i on every joint
  VectorXd s_max_after, e_max_last;     // max |s_i| over [t_enter, T); max |e_i| over the last second
  VectorXd s_max_last;                  // max |s_i| over the last second
  VectorXd e_max_mid;                   // max |e_i| over the second before the last
};

IdealRun ideal_run(const TestSpec& spec, const VectorXd& layer, double horizon) {
  const ArmModel arm = test::ur3_nominal();
  Scenario sc;
  sc.horizon = horizon;
  sc.control_period = 1e-4;
  SineComponent c{constant(0.5), constant(kPi / 2), VectorXd::Zero(kN)};
  sc.reference = Reference(VectorXd::Zero(kN), {c});
  sc.initial_error = constant(0.05);
  sc.initial_rate_error = VectorXd::Zero(kN);
  sc.loads.friction = false;
  sc.max_abs_error = 1.0;
  sc.max_rate_factor = 10.0;
  PlantSettings ps;
  ps.kind = PlantKind::analytic;
  ps.integrator = Integrator::rk4;
  ps.step = 1e-4;
  MetricsSettings ms;
  ms.t_ss = 2.0;
  CostSettings cs;
  cs.weights.w_ss = 1000;
  cs.weights.w_tv = 0.01;
  cs.weights.w_os = 1;
  cs.weights.w_ts = 1;
  cs.ceiling = 1e6;
  cs.penalty = 1e7;
  ClosedLoop loop(arm, arm, sc, ps, ms, cs);
  RunOptions ro;
  ro.record = true;
  IdealRun out;
  out.r = loop.run(spec_of(spec), ro);
  const Trace& tr = out.r.trace;
  const Eigen::Index rows = tr.rows;
  Eigen::Index last_out = -1;
  for (Eigen::Index k = 0; k < rows; ++k)
    for (int i = 0; i < kN; ++i)
      if (std::abs(tr.s(k, i)) > layer[i]) last_out = k;
  out.t_enter = (last_out + 1) * sc.control_period;
  out.s_max_after = VectorXd::Zero(kN);
  out.s_max_last = VectorXd::Zero(kN);
  out.e_max_last = VectorXd::Zero(kN);
  out.e_max_mid = VectorXd::Zero(kN);
  const Eigen::Index second = std::lround(1.0 / sc.control_period);
  const Eigen::Index last_second = rows - second;
  for (Eigen::Index k = 0; k < rows; ++k)
    for (int i = 0; i < kN; ++i) {
      if (k > last_out) out.s_max_after[i] = std::max(out.s_max_after[i], std::abs(tr.s(k, i)));
      if (k >= last_second) {
        out.s_max_last[i] = std::max(out.s_max_last[i], std::abs(tr.s(k, i)));
        out.e_max_last[i] = std::max(out.e_max_last[i], std::abs(tr.e(k, i)));
      } else if (k >= last_second - second) {
        out.e_max_mid[i] = std::max(out.e_max_mid[i], std::abs(tr.e(k, i)));
      }
    }
  return out;
}

void print_ideal(const char* law, const IdealRun& x) {
  std::printf("[X=0 %s] t_enter = %.4f s, max|s| after = %.3e, max|s| last 1 s = %.3e, max|e| last 1 s = %.3e\n",
              law, x.t_enter, x.s_max_after.maxCoeff(), x.s_max_last.maxCoeff(), x.e_max_last.maxCoeff());
  std::printf("   max|e| over the second before = %.3e; per joint |s| last 1 s:", x.e_max_mid.maxCoeff());
  for (int i = 0; i < kN; ++i) std::printf(" %.2e", x.s_max_last[i]);
  std::printf("\n");
}

TEST(ControllerClosedLoop, ItsmcWithoutUncertaintyReachesTheLayerAndTracks) {
  const TestSpec spec = paper_spec("itsmc");
  const IdealRun x = ideal_run(spec, spec.Phi, 3.0);
  print_ideal("itsmc", x);
  ASSERT_EQ(x.r.status, RunStatus::ok) << x.r.reason;
  EXPECT_GT(x.t_enter, 0.0);  // s(0) = K1 e(0) = 1 starts outside the layer
  EXPECT_LT(x.t_enter, 0.1);  // measured 0.027 s
  EXPECT_LT(x.s_max_last.maxCoeff(), 1e-4);  // measured 7e-6
  EXPECT_LT(x.e_max_last.maxCoeff(), 1e-7);  // measured 5e-10
  EXPECT_LT(x.e_max_last.maxCoeff(), x.e_max_mid.maxCoeff());
}

TEST(ControllerClosedLoop, RbfIitsmcWithoutUncertaintyReachesTheLayerAndTracks) {
  TestSpec spec = paper_spec("rbf-iitsmc");
  spec.fractional.method = "refined_oustaloup";
  spec.fractional.horizon = 3.0;
  const IdealRun x = ideal_run(spec, spec.Phi, 3.0);
  print_ideal("rbf-iitsmc", x);
  ASSERT_EQ(x.r.status, RunStatus::ok) << x.r.reason;
  EXPECT_GT(x.t_enter, 0.0);
  EXPECT_LT(x.t_enter, 0.1);  // measured 0.029 s
  // Inside the layer s does not reach 0: the weights learnt while reaching leak away slowly
  // (σ-modification) and act as a disturbance (measured 4e-4; 7e-6 with γ = 0).
  EXPECT_LT(x.s_max_last.maxCoeff(), 2e-3);
  // On s = 0 the fractional memory decays as a power law, not exponentially: e is ~2e-4 after
  // 2 s (measured 2.1e-4, also with γ = 0), still falling.
  EXPECT_LT(x.e_max_last.maxCoeff(), 5e-4);
  EXPECT_LT(x.e_max_last.maxCoeff(), x.e_max_mid.maxCoeff());
}

TEST(ControllerClosedLoop, SuperTwistingWithoutUncertaintyDrivesSToZeroAndTracks) {
  const TestSpec spec = paper_spec("st-itsmc");
  // Super-twisting has no layer: measure the time s enters |s| <= 0.05 and how small it gets.
  const IdealRun x = ideal_run(spec, constant(0.05), 3.0);
  print_ideal("st-itsmc", x);
  ASSERT_EQ(x.r.status, RunStatus::ok) << x.r.reason;
  EXPECT_GT(x.t_enter, 0.0);
  EXPECT_LT(x.t_enter, 0.3);                 // measured 0.136 s
  EXPECT_LT(x.s_max_last.maxCoeff(), 1e-4);  // measured 1e-5
  EXPECT_LT(x.e_max_last.maxCoeff(), 1e-6);  // measured 5e-9
  EXPECT_LT(x.e_max_last.maxCoeff(), x.e_max_mid.maxCoeff());
}

// ============================================================================ no allocation

TEST(ControllerAllocation, CounterSeesEigenHeap) {
  test::AllocationCount allocations;
  VectorXd v(500);
  v.setOnes();
  EXPECT_GE(allocations.stop(), 1);
  EXPECT_EQ(v.sum(), 500.0);
}

TEST(ControllerAllocation, ComputeDoesNotAllocate) {
  const ArmModel nominal = test::ur3_nominal();
  std::vector<TestSpec> specs;
  for (const std::string& law : law_names()) specs.push_back(paper_spec(law));
  for (const std::string method : {"refined_oustaloup", "grunwald_letnikov"}) {
    TestSpec s = paper_spec("rbf-iitsmc");
    s.fractional.method = method;
    specs.push_back(s);
  }
  std::vector<TickInput> inputs;
  for (int k = 0; k < 50; ++k) inputs.push_back(input_at(k, 1e-4));
  for (const TestSpec& spec : specs) {
    auto c = make_controller(spec_of(spec), nominal, 1e-4);
    c->reset();
    VectorXd tau(kN);
    c->compute(inputs[0].t, inputs[0].q, inputs[0].dq, inputs[0].qd, inputs[0].dqd, inputs[0].ddqd, tau);
    test::AllocationCount allocations;
    for (const TickInput& in : inputs) c->compute(in.t, in.q, in.dq, in.qd, in.dqd, in.ddqd, tau);
    EXPECT_EQ(allocations.stop(), 0) << spec.law << " (" << spec.fractional.method << ")";
    EXPECT_TRUE(tau.allFinite());
  }
}

}  // namespace
}  // namespace armtune
