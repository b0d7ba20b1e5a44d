// Shared by the controller tests (test_toolkit_controller*.cpp): the laws' parameter values
// of paper.toml as a flat test-side copy, deterministic tick inputs, the nominal M, C, G and the
// operators of method.md §2, all written here from the formulas (not the library's).
#pragma once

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

namespace armtune::ctrl_test {

using Eigen::MatrixXd;
using Eigen::VectorXd;

constexpr int kN = 6;
constexpr double kPi = 3.14159265358979323846;

// ---- method.md §2.1 operators, written here from the formulas (not the library's) -----------
inline double sgn(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); }
inline double sat1(double x) { return std::max(-1.0, std::min(1.0, x)); }
inline double psi_ref(double x, double a) { return std::pow(std::abs(x), a) * sgn(x); }
inline double phi_ref(double x, double a, double d) {
  return std::abs(x) <= d ? sgn(x) * std::pow(std::abs(x), 1.0 + a) / d : psi_ref(x, a);
}
inline double dphi_ref(double x, double a, double d) {
  return std::abs(x) <= d ? (1.0 + a) * std::pow(std::abs(x), a) / d : a * std::pow(std::abs(x), a - 1.0);
}

inline VectorXd vec(std::initializer_list<double> v) {
  VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}
inline VectorXd constant(double x) { return VectorXd::Constant(kN, x); }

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

inline TestSpec paper_spec(const std::string& law) {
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
inline ControllerSpec spec_of(const TestSpec& t) {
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
inline TickInput input_at(int k, double T) {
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
inline NominalTerms nominal_terms(const ArmModel& m, const VectorXd& q, const VectorXd& dq) {
  ArmData d(m);
  NominalTerms t;
  t.M = mass_matrix(m, d, q);
  t.C = coriolis_matrix(m, d, q, dq);
  t.G = gravity(m, d, q);
  return t;
}

// τ_eq + τ_sw of method.md (3.3) for a given virtual reference: M0 ddq_r + C0 dq_r + G0 − M0 reach.
inline VectorXd spec_torque(const NominalTerms& nt, const VectorXd& dq_r, const VectorXd& ddq_r, const VectorXd& reach) {
  return nt.M * ddq_r + nt.C * dq_r + nt.G - nt.M * reach;
}

inline double tol_for(const VectorXd& expected) { return 1e-9 * (1.0 + expected.cwiseAbs().maxCoeff()); }

// |a_i − b_i| <= tol for every component (NaN fails).
inline ::testing::AssertionResult vec_near(const VectorXd& a, const VectorXd& b, double tol) {
  if (a.size() != b.size()) return ::testing::AssertionFailure() << "sizes " << a.size() << " vs " << b.size();
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (!(std::abs(a[i] - b[i]) <= tol))
      return ::testing::AssertionFailure() << "component " << i << ": " << a[i] << " vs " << b[i] << " (|diff| "
                                           << std::abs(a[i] - b[i]) << " > " << tol << ")";
  return ::testing::AssertionSuccess();
}
#define EXPECT_VEC_NEAR(a, b, tol) EXPECT_TRUE(vec_near((a), (b), (tol)))

}  // namespace armtune::ctrl_test
