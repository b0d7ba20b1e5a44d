// Control laws (method.md §3): every law's torque over several ticks against an independent
// implementation written here from mass_matrix(), coriolis_matrix() (the matrix, not the
// product), gravity() and the operators of method.md §2 (tests/controller_fixtures.hpp),
// including the laws' own states (∫ψ(e), the super-twisting v, the fractional integral, the RBF
// weights). The closed loop with X = 0: test_toolkit_controller_loop.cpp; parameters: _params.cpp.
#include <gtest/gtest.h>

#include "controller_fixtures.hpp"

namespace armtune {
namespace {

using namespace ctrl_test;  // NOLINT: the shared test fixtures
using Eigen::MatrixXd;
using Eigen::VectorXd;

// Gaussian RBF network of method.md §2.3 written here: centres spread evenly per dimension over
// [lo, hi], width b; weights integrated exactly over one period with s held.
struct RefRbf {
  int m;
  VectorXd c;  // scalar centre per node (every dimension)
  double b, sigma;
  VectorXd gamma;
  MatrixXd W;  // m × n
  RefRbf(const RbfSettings& s, int n)
      : m(s.nodes), c(s.nodes), b(s.width), sigma(s.sigma), gamma(s.gamma), W(MatrixXd::Zero(s.nodes, n)) {
    for (int i = 0; i < m; ++i) c[i] = s.centre_lo + i * (s.centre_hi - s.centre_lo) / (m - 1);
  }
  VectorXd hidden(const VectorXd& s) const {
    VectorXd h(m);
    for (int i = 0; i < m; ++i) {
      double d2 = 0.0;
      for (Eigen::Index j = 0; j < s.size(); ++j) d2 += (s[j] - c[i]) * (s[j] - c[i]);
      h[i] = std::exp(-d2 / (2.0 * b * b));
    }
    return h;
  }
  // Returns Ŵᵀh(s) with the current weights, then integrates ŵ̇_j = γ_j(h s_j − σ ŵ_j) over T.
  VectorXd output_then_adapt(const VectorXd& s, double T) {
    const VectorXd h = hidden(s);
    const VectorXd out = W.transpose() * h;
    for (Eigen::Index j = 0; j < s.size(); ++j) {
      const double a = gamma[j] * sigma;
      const double decay = std::exp(-a * T);
      const double drive = sigma > 0.0 ? (1.0 - decay) / sigma : gamma[j] * T;
      W.col(j) = decay * W.col(j) + drive * s[j] * h;
    }
    return out;
  }
};

// ============================================================================ computed torque

TEST(ControllerLaw, ComputedTorqueMatchesSpec) {
  const ArmModel nominal = test::ur3_nominal();
  TestSpec spec = paper_spec("computed-torque");
  spec.ct_kp = vec({400, 300, 200, 100, 50, 25});
  spec.ct_kd = vec({40, 35, 30, 20, 10, 5});
  const double T = 1e-3;
  auto c = make_controller(spec_of(spec), nominal, T);
  c->reset();
  EXPECT_EQ(c->surface(), nullptr);
  EXPECT_EQ(c->name(), "computed-torque");
  VectorXd tau(kN);
  for (int k = 0; k < 5; ++k) {
    const TickInput in = input_at(k, T);
    c->compute(in.t, in.q, in.dq, in.qd, in.dqd, in.ddqd, tau);
    const NominalTerms nt = nominal_terms(nominal, in.q, in.dq);
    const VectorXd e = in.q - in.qd, ed = in.dq - in.dqd;
    const VectorXd a = in.ddqd - spec.ct_kd.cwiseProduct(ed) - spec.ct_kp.cwiseProduct(e);
    const VectorXd expected = nt.M * a + nt.C * in.dq + nt.G;
    EXPECT_VEC_NEAR(tau, expected, tol_for(expected));
  }
}

// ============================================================================ ITSMC

// s = ė + K1 e + K2 z, z = ∫ψ(e) integrated by the held sample: z_{k+1} = z_k + T ψ(e_k), z_0 = 0.
TEST(ControllerLaw, ItsmcTorqueAndIntegralStateMatchSpec) {
  const ArmModel nominal = test::ur3_nominal();
  TestSpec spec = paper_spec("itsmc");
  spec.K1 = vec({20, 15, 10, 25, 30, 20});
  spec.K2 = vec({50, 80, 40, 60, 100, 70});
  spec.K = vec({10, 5, 8, 12, 6, 9});
  const double T = 1e-3;
  auto c = make_controller(spec_of(spec), nominal, T);
  c->reset();
  EXPECT_EQ(c->name(), "itsmc");
  VectorXd tau(kN), z = VectorXd::Zero(kN);
  int inside = 0, outside = 0;
  for (int k = 0; k < 25; ++k) {
    const TickInput in = input_at(k, T);
    c->compute(in.t, in.q, in.dq, in.qd, in.dqd, in.ddqd, tau);
    const NominalTerms nt = nominal_terms(nominal, in.q, in.dq);
    const VectorXd e = in.q - in.qd, ed = in.dq - in.dqd;
    VectorXd psi(kN), s(kN), dq_r(kN), ddq_r(kN), reach(kN);
    for (int i = 0; i < kN; ++i) {
      psi[i] = psi_ref(e[i], spec.alpha);
      s[i] = ed[i] + spec.K1[i] * e[i] + spec.K2[i] * z[i];
      dq_r[i] = in.dqd[i] - spec.K1[i] * e[i] - spec.K2[i] * z[i];
      ddq_r[i] = in.ddqd[i] - spec.K1[i] * ed[i] - spec.K2[i] * psi[i];
      reach[i] = spec.K[i] * s[i] + spec.eta[i] * sat1(s[i] / spec.Phi[i]);
      (std::abs(s[i]) <= spec.Phi[i] ? inside : outside)++;
    }
    const VectorXd expected = spec_torque(nt, dq_r, ddq_r, reach);
    EXPECT_VEC_NEAR(tau, expected, tol_for(expected)) << "tick " << k;
    ASSERT_NE(c->surface(), nullptr);
    EXPECT_VEC_NEAR(*c->surface(), s, 1e-12) << "tick " << k;
    z += T * psi;
  }
  // The test exercised both branches of sat and an integral state that matters.
  EXPECT_GT(inside, 0);
  EXPECT_GT(outside, 0);
  EXPECT_GT(spec.K2.cwiseProduct(z).cwiseAbs().maxCoeff(), 1e-2);
}

// reset() zeroes ∫ψ(e): the same inputs after reset give the first tick's torque again.
TEST(ControllerLaw, ResetZeroesTheLawsStates) {
  const ArmModel nominal = test::ur3_nominal();
  for (const std::string law : {"itsmc", "st-itsmc", "rbf-iitsmc"}) {
    TestSpec spec = paper_spec(law);
    spec.rbf.gamma = constant(1e4);
    auto c = make_controller(spec_of(spec), nominal, 1e-3);
    c->reset();
    VectorXd first(kN), tau(kN);
    const TickInput in0 = input_at(0, 1e-3);
    c->compute(in0.t, in0.q, in0.dq, in0.qd, in0.dqd, in0.ddqd, first);
    for (int k = 1; k < 20; ++k) {
      const TickInput in = input_at(k, 1e-3);
      c->compute(in.t, in.q, in.dq, in.qd, in.dqd, in.ddqd, tau);
    }
    c->compute(in0.t, in0.q, in0.dq, in0.qd, in0.dqd, in0.ddqd, tau);
    EXPECT_GT((tau - first).cwiseAbs().maxCoeff(), 1e-6) << law << ": its states should have moved";
    c->reset();
    c->compute(in0.t, in0.q, in0.dq, in0.qd, in0.dqd, in0.ddqd, tau);
    EXPECT_VEC_NEAR(tau, first, 1e-12) << law;
  }
}

// ============================================================================ ST-ITSMC

// τ_sw = −M0 [k1 |s|^½ sign(s) − v], v̇ = −k2 sign(s): v_{k+1} = v_k − T k2 sign(s_k), v_0 = 0.
TEST(ControllerLaw, SuperTwistingTorqueAndVMatchSpec) {
  const ArmModel nominal = test::ur3_nominal();
  TestSpec spec = paper_spec("st-itsmc");
  const double T = 1e-3;
  auto c = make_controller(spec_of(spec), nominal, T);
  c->reset();
  EXPECT_EQ(c->name(), "st-itsmc");
  VectorXd tau(kN), z = VectorXd::Zero(kN), v = VectorXd::Zero(kN);
  for (int k = 0; k < 25; ++k) {
    const TickInput in = input_at(k, T);
    c->compute(in.t, in.q, in.dq, in.qd, in.dqd, in.ddqd, tau);
    const NominalTerms nt = nominal_terms(nominal, in.q, in.dq);
    const VectorXd e = in.q - in.qd, ed = in.dq - in.dqd;
    VectorXd psi(kN), s(kN), dq_r(kN), ddq_r(kN), reach(kN);
    for (int i = 0; i < kN; ++i) {
      psi[i] = psi_ref(e[i], spec.alpha);
      s[i] = ed[i] + spec.K1[i] * e[i] + spec.K2[i] * z[i];
      dq_r[i] = in.dqd[i] - spec.K1[i] * e[i] - spec.K2[i] * z[i];
      ddq_r[i] = in.ddqd[i] - spec.K1[i] * ed[i] - spec.K2[i] * psi[i];
      reach[i] = spec.k1[i] * std::sqrt(std::abs(s[i])) * sgn(s[i]) - v[i];
    }
    const VectorXd expected = spec_torque(nt, dq_r, ddq_r, reach);
    EXPECT_VEC_NEAR(tau, expected, tol_for(expected)) << "tick " << k;
    EXPECT_VEC_NEAR(*c->surface(), s, 1e-12) << "tick " << k;
    z += T * psi;
    for (int i = 0; i < kN; ++i) v[i] -= T * spec.k2[i] * sgn(s[i]);
  }
  // v has grown to a size that shows in the torque (k2 T · 25 ticks on the wrist: 37.5).
  EXPECT_GT(v.cwiseAbs().maxCoeff(), 1.0);
}

// ============================================================================ RBF-IITSMC

// Grünwald–Letnikov written here: y_k = T^μ Σ_{j=0..k} w_j u_{k−j}, w_j = Γ(j+μ)/(Γ(μ) j!)
// (the coefficients of (1 − z)^{−μ}), ẏ_k = (y_k − y_{k−1})/T; method.md §2.2.5.
struct RefGl {
  double mu, T;
  std::vector<VectorXd> u;
  VectorXd y_prev = VectorXd::Zero(kN);
  void step(const VectorXd& uk, VectorXd& y, VectorXd& yd) {
    u.push_back(uk);
    const std::size_t k = u.size() - 1;
    y.setZero(kN);
    for (std::size_t j = 0; j <= k; ++j) {
      const double w = std::exp(std::lgamma(j + mu) - std::lgamma(mu) - std::lgamma(j + 1.0));
      y += w * u[k - j];
    }
    y *= std::pow(T, mu);
    yd = (y - y_prev) / T;
    y_prev = y;
  }
};

// The expected RBF-IITSMC torque at one tick from the fractional value y, its derivative yd and
// τ_nn (method.md §3.5); writes the surface.
VectorXd rbf_iitsmc_torque(const ArmModel& nominal, const TestSpec& spec, const TickInput& in,
                           const VectorXd& y, const VectorXd& yd, const VectorXd& tau_nn, VectorXd& s) {
  const NominalTerms nt = nominal_terms(nominal, in.q, in.dq);
  const VectorXd e = in.q - in.qd, ed = in.dq - in.dqd;
  VectorXd dq_r(kN), ddq_r(kN), reach(kN);
  s.resize(kN);
  for (int i = 0; i < kN; ++i) {
    s[i] = ed[i] + spec.kp[i] * e[i] + spec.ki[i] * y[i];
    dq_r[i] = in.dqd[i] - spec.kp[i] * e[i] - spec.ki[i] * y[i];
    ddq_r[i] = in.ddqd[i] - spec.kp[i] * ed[i] - spec.ki[i] * yd[i];
    reach[i] = spec.K[i] * s[i] + spec.eta[i] * sat1(s[i] / spec.Phi[i]);
  }
  return spec_torque(nt, dq_r, ddq_r, reach) - tau_nn;
}

VectorXd phi_of(const VectorXd& e, const TestSpec& spec) {
  VectorXd u(kN);
  for (int i = 0; i < kN; ++i) u[i] = phi_ref(e[i], spec.alpha, spec.delta);
  return u;
}

// Zero RBF weights (γ = 0) and Grünwald–Letnikov memory tracked here, over several ticks.
TEST(ControllerLaw, RbfIitsmcWithGrunwaldLetnikovAndZeroWeightsMatchesSpec) {
  const ArmModel nominal = test::ur3_nominal();
  TestSpec spec = paper_spec("rbf-iitsmc");
  spec.fractional.method = "grunwald_letnikov";
  spec.fractional.memory = 0;
  spec.kp = vec({20, 10, 30, 15, 25, 20});
  spec.ki = vec({50, 80, 20, 40, 60, 100});
  spec.rbf.gamma = constant(0.0);
  const double T = 1e-3;
  auto c = make_controller(spec_of(spec), nominal, T);
  c->reset();
  EXPECT_EQ(c->name(), "rbf-iitsmc");
  RefGl gl{spec.mu, T, {}};
  VectorXd tau(kN), y, yd, s;
  for (int k = 0; k < 30; ++k) {
    const TickInput in = input_at(k, T);
    c->compute(in.t, in.q, in.dq, in.qd, in.dqd, in.ddqd, tau);
    gl.step(phi_of(in.q - in.qd, spec), y, yd);
    const VectorXd expected = rbf_iitsmc_torque(nominal, spec, in, y, yd, VectorXd::Zero(kN), s);
    EXPECT_VEC_NEAR(tau, expected, tol_for(expected)) << "tick " << k;
    EXPECT_VEC_NEAR(*c->surface(), s, 1e-10) << "tick " << k;
  }
  EXPECT_GT((spec.ki.cwiseProduct(y)).cwiseAbs().maxCoeff(), 1e-2);  // the memory term matters
}

// The first tick with the Oustaloup filter, in closed form: all section states are zero, so
// the biproper cascade passes its high-frequency gain K = ω_h^{−μ}: y_0 = K u_0, and
// ẏ_0 = K (u̇_0 + u_0 Σ_k (ω'_k − ω_k)) with the method.md (2.11) Oustaloup zeros ω'_k and poles ω_k.
TEST(ControllerLaw, RbfIitsmcFirstTickWithOustaloupInClosedForm) {
  const ArmModel nominal = test::ur3_nominal();
  TestSpec spec = paper_spec("rbf-iitsmc");
  spec.fractional.method = "oustaloup";
  const double T = 1e-4;
  auto c = make_controller(spec_of(spec), nominal, T);
  c->reset();
  const TickInput in = input_at(0, T);
  VectorXd tau(kN);
  c->compute(in.t, in.q, in.dq, in.qd, in.dqd, in.ddqd, tau);
  const double r = -spec.mu, wb = spec.fractional.omega_b, wh = spec.fractional.omega_h;
  const int N = spec.fractional.order;
  double sum_c = 0.0;
  for (int k = -N; k <= N; ++k) {
    const double zero = wb * std::pow(wh / wb, (k + N + 0.5 * (1 - r)) / (2 * N + 1));
    const double pole = wb * std::pow(wh / wb, (k + N + 0.5 * (1 + r)) / (2 * N + 1));
    sum_c += zero - pole;
  }
  const double K = std::pow(wh, r);
  const VectorXd e = in.q - in.qd, ed = in.dq - in.dqd;
  const VectorXd u = phi_of(e, spec);
  VectorXd du(kN);
  for (int i = 0; i < kN; ++i) du[i] = dphi_ref(e[i], spec.alpha, spec.delta) * ed[i];
  const VectorXd y = K * u, yd = K * (du + sum_c * u);
  VectorXd s;
  const VectorXd expected = rbf_iitsmc_torque(nominal, spec, in, y, yd, VectorXd::Zero(kN), s);
  EXPECT_VEC_NEAR(tau, expected, tol_for(expected));
  EXPECT_VEC_NEAR(*c->surface(), s, 1e-10);
}

// Several ticks with the Oustaloup and refined Oustaloup filters (an own instance fed φ_δ(e) and
// φ_δ'(e) ė) and the RBF network with learning on, tracked here: τ_nn is checked on its own too.
TEST(ControllerLaw, RbfIitsmcWithAdaptingNetworkMatchesSpec) {
  const ArmModel nominal = test::ur3_nominal();
  for (const std::string method : {"oustaloup", "refined_oustaloup"}) {
    TestSpec spec = paper_spec("rbf-iitsmc");
    spec.fractional.method = method;
    // γσT from 0.2 to 2: the exact integration over the period matters.
    spec.rbf.gamma = vec({2e4, 1e4, 5e4, 1e5, 3e4, 2e5});
    spec.rbf.sigma = 0.01;
    const double T = 1e-3;
    auto c = make_controller(spec_of(spec), nominal, T);
    c->reset();
    auto filter = make_fractional_integral(spec.fractional, kN, T);
    RefRbf net(spec.rbf, kN);
    // Without the network, for the size of τ_nn.
    TestSpec plain = spec;
    plain.rbf.gamma = constant(0.0);
    auto c0 = make_controller(spec_of(plain), nominal, T);
    c0->reset();
    VectorXd tau(kN), tau0(kN), s;
    double max_nn = 0.0;
    for (int k = 0; k < 30; ++k) {
      const TickInput in = input_at(k, T);
      c->compute(in.t, in.q, in.dq, in.qd, in.dqd, in.ddqd, tau);
      c0->compute(in.t, in.q, in.dq, in.qd, in.dqd, in.ddqd, tau0);
      const VectorXd e = in.q - in.qd, ed = in.dq - in.dqd;
      VectorXd du(kN);
      for (int i = 0; i < kN; ++i) du[i] = dphi_ref(e[i], spec.alpha, spec.delta) * ed[i];
      filter->step(phi_of(e, spec), du);
      // s does not depend on the network, so it is known before τ_nn.
      VectorXd s_pre;
      rbf_iitsmc_torque(nominal, spec, in, filter->value(), filter->derivative(), VectorXd::Zero(kN), s_pre);
      const VectorXd nn = net.output_then_adapt(s_pre, T);
      const VectorXd expected = rbf_iitsmc_torque(nominal, spec, in, filter->value(), filter->derivative(), nn, s);
      EXPECT_VEC_NEAR(tau, expected, tol_for(expected)) << method << " tick " << k;
      EXPECT_VEC_NEAR(*c->surface(), s, 1e-10) << method << " tick " << k;
      EXPECT_VEC_NEAR(tau0 - tau, nn, 1e-9 * (1.0 + nn.cwiseAbs().maxCoeff())) << method << " τ_nn at tick " << k;
      max_nn = std::max(max_nn, nn.cwiseAbs().maxCoeff());
    }
    EXPECT_GT(max_nn, 1.0) << method << ": the network's output should matter";
  }
}

// spec.mu is the parameter (validated, tuned, reported); the filter must use it even when the
// fractional settings were left as built (their mu starts as NaN).
TEST(ControllerLaw, RbfIitsmcUsesTheSpecsMu) {
  const ArmModel nominal = test::ur3_nominal();
  TestSpec spec = paper_spec("rbf-iitsmc");
  spec.fractional = FractionalSettings();  // mu = NaN
  spec.fractional.method = "grunwald_letnikov";
  spec.fractional.horizon = 1.0;
  spec.mu = 0.3;
  spec.rbf.gamma = constant(0.0);
  const double T = 1e-3;
  std::unique_ptr<Controller> c;
  ASSERT_NO_THROW(c = make_controller(spec_of(spec), nominal, T));
  c->reset();
  RefGl gl{0.3, T, {}};
  VectorXd tau(kN), y, yd, s;
  for (int k = 0; k < 10; ++k) {
    const TickInput in = input_at(k, T);
    c->compute(in.t, in.q, in.dq, in.qd, in.dqd, in.ddqd, tau);
    gl.step(phi_of(in.q - in.qd, spec), y, yd);
    const VectorXd expected = rbf_iitsmc_torque(nominal, spec, in, y, yd, VectorXd::Zero(kN), s);
    EXPECT_VEC_NEAR(tau, expected, tol_for(expected)) << "tick " << k;
  }
}

}  // namespace
}  // namespace armtune
