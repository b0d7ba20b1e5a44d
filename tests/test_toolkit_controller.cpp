// Control laws (SPEC §3–4): every law's torque over several ticks against an independent
// implementation of the SPEC written here from mass_matrix(), coriolis_matrix() (the matrix, not
// the product), gravity() and the operators of SPEC §2 (re-implemented below), including the
// laws' own states (∫ψ(e), the super-twisting v, the fractional integral, the RBF weights);
// the closed loop with X = 0 reaching the boundary layer; no allocation in compute(); parameter
// validation and access.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "arm_fixtures.hpp"
#include "armtune/plants/dynamics.hpp"
#include "armtune/toolkit/closed_loop.hpp"
#include "armtune/toolkit/controller.hpp"
#include "armtune/toolkit/fractional.hpp"

namespace armtune {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr int kN = 6;
constexpr double kPi = 3.14159265358979323846;

// ---- SPEC §2 operators, written here from the formulas (not the library's) -----------------
double sgn(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
double sat1(double x) { return std::max(-1.0, std::min(1.0, x)); }
double psi_ref(double x, double a) { return std::pow(std::abs(x), a) * sgn(x); }
double phi_ref(double x, double a, double d) {
  return std::abs(x) <= d ? sgn(x) * std::pow(std::abs(x), 1.0 + a) / d : psi_ref(x, a);
}
double dphi_ref(double x, double a, double d) {
  return std::abs(x) <= d ? (1.0 + a) * std::pow(std::abs(x), a) / d : a * std::pow(std::abs(x), a - 1.0);
}

VectorXd vec(std::initializer_list<double> v) {
  VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}
VectorXd constant(double x) { return VectorXd::Constant(kN, x); }

// The paper.toml parameter values of every law (method.md §3.6, the prototype values), as the
// test's own flat copy: every law's fields side by side, turned into the library's
// per-law spec by spec_of().
struct TestSpec {
  std::string law;
  VectorXd ct_kp, ct_kd, kp, ki, K1, K2, K, eta, Phi, k1, k2;
  double mu = 0.0, alpha = 0.0, delta = 0.0;
  RbfSettings rbf;
  FractionalSettings fractional;
};

TestSpec paper_spec(const std::string& law) {
  TestSpec s;
  s.law = law;
  s.ct_kp = constant(400.0);
  s.ct_kd = constant(40.0);
  s.kp = constant(20.0);
  s.ki = constant(50.0);
  s.mu = 0.5;
  s.alpha = 0.6;
  s.delta = 0.01;
  s.K1 = constant(20.0);
  s.K2 = constant(50.0);
  s.K = constant(10.0);
  s.eta = vec({30, 30, 30, 100, 100, 500});
  s.Phi = constant(0.05);
  s.k1 = vec({15, 15, 15, 30, 30, 60});
  s.k2 = vec({100, 100, 100, 300, 300, 1500});
  s.rbf.nodes = 7;
  s.rbf.centre_lo = -1.5;
  s.rbf.centre_hi = 1.5;
  s.rbf.width = 1.0;
  s.rbf.gamma = constant(50.0);
  s.rbf.sigma = 0.01;
  s.fractional.method = "oustaloup";
  s.fractional.mu = 0.5;
  s.fractional.horizon = 1.0;
  return s;
}

// The library spec of the test values: the law's own fields, field by field.
ControllerSpec spec_of(const TestSpec& t) {
  Law law = Law::rbf_iitsmc;
  if (!string_to_law(t.law, &law)) throw std::invalid_argument("test: unknown law " + t.law);
  ControllerSpec spec = empty_spec(law);
  if (auto* p = std::get_if<ComputedTorqueParams>(&spec.params)) *p = {t.ct_kp, t.ct_kd};
  if (auto* p = std::get_if<ItsmcParams>(&spec.params)) *p = {t.K1, t.K2, t.alpha, t.K, t.eta, t.Phi};
  if (auto* p = std::get_if<StItsmcParams>(&spec.params)) *p = {t.K1, t.K2, t.alpha, t.k1, t.k2};
  if (auto* p = std::get_if<RbfIitsmcParams>(&spec.params)) {
    p->kp = t.kp;
    p->ki = t.ki;
    p->mu = t.mu;
    p->alpha = t.alpha;
    p->delta = t.delta;
    p->K = t.K;
    p->eta = t.eta;
    p->Phi = t.Phi;
    p->gamma = t.rbf.gamma;
    p->sigma = t.rbf.sigma;
    p->fractional = t.fractional;  // the approximation part; mu is the law's
    p->rbf = t.rbf;                // the layout part
  }
  return spec;
}

// A deterministic, non-trivial tick input: per-joint errors spanning both sides of δ = 0.01
// and of Φ = 0.05 (s = ė + K1 e), so every branch of sat and φ_δ is exercised. The rates need
// not be consistent with the positions: a controller only sees samples.
struct TickInput {
  double t;
  VectorXd q, dq, qd, dqd, ddqd;
};
TickInput input_at(int k, double T) {
  TickInput in;
  in.t = k * T;
  const double t = in.t;
  const VectorXd E = vec({0.05, -0.02, 0.004, -0.0008, 0.03, 1e-4});
  const VectorXd Ed = vec({0.1, -0.3, 0.02, 0.5, -0.05, 0.0});
  in.qd.resize(kN);
  in.dqd.resize(kN);
  in.ddqd.resize(kN);
  in.q.resize(kN);
  in.dq.resize(kN);
  for (int i = 0; i < kN; ++i) {
    const double w = 1.3 + 0.2 * i, ph = 0.5 * i;
    in.qd[i] = 0.1 * i + 0.4 * std::sin(w * t + ph);
    in.dqd[i] = 0.4 * w * std::cos(w * t + ph);
    in.ddqd[i] = -0.4 * w * w * std::sin(w * t + ph);
    in.q[i] = in.qd[i] + E[i] * (1.0 + 0.5 * std::sin(7.0 * t + i));
    in.dq[i] = in.dqd[i] + Ed[i] + 0.3 * std::cos(5.0 * t + i);
  }
  return in;
}

struct NominalTerms {
  MatrixXd M, C;
  VectorXd G;
};
NominalTerms nominal_terms(const ArmModel& m, const VectorXd& q, const VectorXd& dq) {
  ArmData d(m);
  NominalTerms t;
  t.M = mass_matrix(m, d, q);
  t.C = coriolis_matrix(m, d, q, dq);
  t.G = gravity(m, d, q);
  return t;
}

// τ_eq + τ_sw of SPEC §4 for a given virtual reference: M0 ddq_r + C0 dq_r + G0 − M0 reach.
VectorXd spec_torque(const NominalTerms& nt, const VectorXd& dq_r, const VectorXd& ddq_r, const VectorXd& reach) {
  return nt.M * ddq_r + nt.C * dq_r + nt.G - nt.M * reach;
}

double tol_for(const VectorXd& expected) { return 1e-9 * (1.0 + expected.cwiseAbs().maxCoeff()); }

// |a_i − b_i| <= tol for every component (NaN fails).
::testing::AssertionResult vec_near(const VectorXd& a, const VectorXd& b, double tol) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "sizes " << a.size() << " vs " << b.size();
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!(std::abs(a[i] - b[i]) <= tol))
      return ::testing::AssertionFailure() << "component " << i << ": " << a[i] << " vs " << b[i] << " (|diff| "
                                           << std::abs(a[i] - b[i]) << " > " << tol << ")";
  return ::testing::AssertionSuccess();
}
#define EXPECT_VEC_NEAR(a, b, tol) EXPECT_TRUE(vec_near((a), (b), (tol)))

// Gaussian RBF network of SPEC §4 written here: centres spread evenly per dimension over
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
// (the coefficients of (1 − z)^{−μ}), ẏ_k = (y_k − y_{k−1})/T; SPEC §3(b).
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
// τ_nn (SPEC §3–4); writes the surface.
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
// ẏ_0 = K (u̇_0 + u_0 Σ_k (ω'_k − ω_k)) with the SPEC §3 Oustaloup zeros ω'_k and poles ω_k.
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

// ============================================================================ X = 0 closed loop

// True model = nominal, no friction, no disturbance, RK4 plant: the lumped uncertainty X is 0
// (SPEC §1), so each sliding-mode law must drive s into its boundary layer and e to 0 (SPEC §4).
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

// ============================================================================ parameters

void expect_rejected(const TestSpec& test_spec, const std::string& name) {
  const ControllerSpec spec = spec_of(test_spec);
  const ArmModel nominal = test::ur3_nominal();
  try {
    validate(spec, kN);
    ADD_FAILURE() << "validate accepted bad " << name;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
  EXPECT_THROW(make_controller(spec, nominal, 1e-4), std::invalid_argument) << name;
}

TEST(ControllerParameters, BadValuesAreRejectedNamingTheParameter) {
  for (const std::string& law : law_names()) EXPECT_NO_THROW(validate(spec_of(paper_spec(law)), kN)) << law;
  struct Case {
    const char* law;
    const char* name;
    void (*mutate)(TestSpec&);
  };
  const Case cases[] = {
      {"rbf-iitsmc", "mu", [](TestSpec& s) { s.mu = 1.0; }},
      {"rbf-iitsmc", "mu", [](TestSpec& s) { s.mu = 0.0; }},
      {"rbf-iitsmc", "mu", [](TestSpec& s) { s.mu = std::nan(""); }},
      {"rbf-iitsmc", "alpha", [](TestSpec& s) { s.alpha = 0.0; }},
      {"rbf-iitsmc", "alpha", [](TestSpec& s) { s.alpha = 1.0; }},
      {"itsmc", "alpha", [](TestSpec& s) { s.alpha = 0.0; }},
      {"st-itsmc", "alpha", [](TestSpec& s) { s.alpha = 1.2; }},
      {"rbf-iitsmc", "delta", [](TestSpec& s) { s.delta = 0.0; }},
      {"rbf-iitsmc", "delta", [](TestSpec& s) { s.delta = -0.01; }},
      {"rbf-iitsmc", "Phi", [](TestSpec& s) { s.Phi[2] = 0.0; }},
      {"itsmc", "Phi", [](TestSpec& s) { s.Phi[0] = -0.05; }},
      {"rbf-iitsmc", "eta", [](TestSpec& s) { s.eta[3] = -1.0; }},
      {"rbf-iitsmc", "kp", [](TestSpec& s) { s.kp[0] = -20.0; }},
      {"rbf-iitsmc", "ki", [](TestSpec& s) { s.ki[5] = -1.0; }},
      {"rbf-iitsmc", "gamma", [](TestSpec& s) { s.rbf.gamma[1] = -5.0; }},
      {"rbf-iitsmc", "sigma", [](TestSpec& s) { s.rbf.sigma = -0.01; }},
      {"rbf-iitsmc", "K", [](TestSpec& s) { s.K[4] = std::nan(""); }},
      {"itsmc", "K1", [](TestSpec& s) { s.K1[0] = -1.0; }},
      {"itsmc", "K2", [](TestSpec& s) { s.K2[1] = -1.0; }},
      {"st-itsmc", "k1", [](TestSpec& s) { s.k1[2] = -1.0; }},
      {"st-itsmc", "k2", [](TestSpec& s) { s.k2[5] = -1.0; }},
      {"computed-torque", "kp", [](TestSpec& s) { s.ct_kp[0] = -1.0; }},
      {"computed-torque", "kd", [](TestSpec& s) { s.ct_kd[0] = -1.0; }},
      // wrong vector length
      {"rbf-iitsmc", "eta", [](TestSpec& s) { s.eta = VectorXd::Constant(5, 30.0); }},
      {"itsmc", "K", [](TestSpec& s) { s.K = VectorXd::Constant(7, 10.0); }},
      {"st-itsmc", "k2", [](TestSpec& s) { s.k2 = VectorXd(); }},
      {"rbf-iitsmc", "gamma", [](TestSpec& s) { s.rbf.gamma = VectorXd::Constant(5, 50.0); }},
      {"computed-torque", "kd", [](TestSpec& s) { s.ct_kd = VectorXd::Constant(3, 40.0); }},
  };
  for (const Case& c : cases) {
    TestSpec s = paper_spec(c.law);
    c.mutate(s);
    SCOPED_TRACE(std::string(c.law) + "." + c.name);
    expect_rejected(s, c.name);
  }
}

TEST(ControllerParameters, UnknownLawAndBadPeriodAreRejected) {
  const ArmModel nominal = test::ur3_nominal();
  Law law = Law::itsmc;
  EXPECT_FALSE(string_to_law("pid", &law));  // an unknown name is no law ...
  EXPECT_EQ(law, Law::itsmc);                // ... and leaves the value alone
  for (Law l : all_laws()) {                 // every law's name reads back to it
    Law back = Law::computed_torque;
    EXPECT_TRUE(string_to_law(law_to_string(l), &back));
    EXPECT_EQ(back, l);
  }
  EXPECT_EQ(law_names(), (std::vector<std::string>{"computed-torque", "itsmc", "st-itsmc", "rbf-iitsmc"}));
  EXPECT_THROW(make_controller(spec_of(paper_spec("itsmc")), nominal, 0.0), std::invalid_argument);
  EXPECT_THROW(make_controller(spec_of(paper_spec("itsmc")), nominal, -1e-4), std::invalid_argument);
}

TEST(ControllerParameters, TunableNamesAreTheSpecs) {
  // method.md §6.5: θ = [kp, ki, μ, η_1..η_6, γ_1..γ_6] are parameters of rbf-iitsmc.
  const std::vector<std::string> rb = parameter_names(Law::rbf_iitsmc);
  for (const char* name : {"kp", "ki", "mu", "eta", "gamma", "alpha", "delta", "K", "Phi", "sigma"})
    EXPECT_NE(std::find(rb.begin(), rb.end(), name), rb.end()) << name;
  EXPECT_TRUE(parameter_of(Law::rbf_iitsmc, "eta").per_joint);
  EXPECT_TRUE(parameter_of(Law::rbf_iitsmc, "gamma").per_joint);
  EXPECT_FALSE(parameter_of(Law::rbf_iitsmc, "mu").per_joint);
  const std::vector<std::string> st = parameter_names(Law::st_itsmc);
  EXPECT_NE(std::find(st.begin(), st.end(), "k1"), st.end());
  EXPECT_EQ(std::find(st.begin(), st.end(), "eta"), st.end());
  EXPECT_EQ(find_parameter(Law::itsmc, "ki"), nullptr);
  EXPECT_THROW(parameter_of(Law::itsmc, "ki"), std::invalid_argument);
  // Ranges (method.md §2–3): α, μ in (0, 1); δ, Φ > 0; gains >= 0.
  EXPECT_FALSE(parameter_of(Law::rbf_iitsmc, "mu").range.contains(1.0));
  EXPECT_FALSE(parameter_of(Law::itsmc, "Phi").range.contains(0.0));
  EXPECT_TRUE(parameter_of(Law::st_itsmc, "k2").range.contains(0.0));
}

TEST(ControllerParameters, SetAndGetRoundTrip) {
  for (Law law : all_laws()) {
    for (const std::string& name : parameter_names(law)) {
      SCOPED_TRACE(std::string(law_to_string(law)) + "." + name);
      ControllerSpec s = spec_of(paper_spec(law_to_string(law)));
      const double v = 0.37;  // valid for every parameter (mu, alpha in (0,1))
      set_parameter(s, name, -1, v);
      if (parameter_of(law, name).per_joint) {
        for (int i = 0; i < kN; ++i) EXPECT_EQ(get_parameter(s, name, i), v);
        set_parameter(s, name, 3, 0.61);
        EXPECT_EQ(get_parameter(s, name, 3), 0.61);
        EXPECT_EQ(get_parameter(s, name, 2), v);
        EXPECT_EQ(get_parameter(s, name, 4), v);
        EXPECT_THROW(set_parameter(s, name, kN, 1.0), std::invalid_argument);
        EXPECT_THROW(get_parameter(s, name, kN), std::invalid_argument);
      } else {
        EXPECT_EQ(get_parameter(s, name, -1), v);
      }
      EXPECT_NO_THROW(validate(s, kN));
    }
  }
  // The written value reaches the law's own field: kp of computed-torque, kp of rbf-iitsmc.
  ControllerSpec ct = spec_of(paper_spec("computed-torque"));
  set_parameter(ct, "kp", 1, 123.0);
  EXPECT_EQ(std::get<ComputedTorqueParams>(ct.params).kp[1], 123.0);
  ControllerSpec rb = spec_of(paper_spec("rbf-iitsmc"));
  set_parameter(rb, "kp", 1, 23.0);
  set_parameter(rb, "gamma", 5, 77.0);
  set_parameter(rb, "mu", -1, 0.42);
  const RbfIitsmcParams& p = std::get<RbfIitsmcParams>(rb.params);
  EXPECT_EQ(p.kp[1], 23.0);
  EXPECT_EQ(p.gamma[5], 77.0);
  EXPECT_EQ(p.mu, 0.42);
  EXPECT_EQ(p.fractional_settings().mu, 0.42);  // the filter is built with the law's mu
  EXPECT_EQ(p.rbf_settings().gamma[5], 77.0);
}

TEST(ControllerParameters, UnknownNamesThrow) {
  ControllerSpec it = spec_of(paper_spec("itsmc"));
  EXPECT_THROW(set_parameter(it, "bogus", -1, 1.0), std::invalid_argument);
  EXPECT_THROW(get_parameter(it, "bogus", -1), std::invalid_argument);
  // A name of another law is unknown to this one.
  EXPECT_THROW(set_parameter(it, "ki", -1, 1.0), std::invalid_argument);
  EXPECT_THROW(get_parameter(it, "ki", 0), std::invalid_argument);
  EXPECT_THROW(get_parameter(it, "gamma", 0), std::invalid_argument);
  ControllerSpec rb = spec_of(paper_spec("rbf-iitsmc"));
  EXPECT_THROW(set_parameter(rb, "k1", -1, 1.0), std::invalid_argument);
  EXPECT_THROW(get_parameter(rb, "kd", 0), std::invalid_argument);
  try {
    set_parameter(rb, "etaa", 0, 1.0);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("etaa"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armtune
