// Boundary-layer mapping and its bounds (method.md §2.1), and the RBF network with its weight law
// (method.md §2.3): hand-computed values, invariants (continuity, oddness, sign), derivative against
// central differences, the closed-form bounds against dense numeric sampling, and no heap
// allocation in the per-tick calls.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "alloc_counter.hpp"
#include "armtune/toolkit/boundary_layer.hpp"
#include "armtune/toolkit/rbf_network.hpp"

namespace armtune {
namespace {

// The counter itself is checked by AllocationCounter.SeesMallocEigenAndOperatorNew
// (alloc_counter.hpp), so the no-allocation tests below can fail.

TEST(BoundaryLayer, SatPsiSigValues) {
  EXPECT_EQ(sat(0.3), 0.3);
  EXPECT_EQ(sat(-1.0), -1.0);
  EXPECT_EQ(sat(2.5), 1.0);
  EXPECT_EQ(sat(-7.0), -1.0);
  EXPECT_NEAR(psi(8.0, 1.0 / 3.0), 2.0, 1e-14);
  EXPECT_NEAR(psi(-8.0, 1.0 / 3.0), -2.0, 1e-14);
  EXPECT_EQ(psi(0.0, 0.6), 0.0);
  EXPECT_NEAR(sig(4.0, 0.5), 2.0, 1e-15);
  EXPECT_NEAR(sig(-0.25, 0.5), -0.5, 1e-15);
  EXPECT_EQ(sig(0.0, 0.5), 0.0);
  // phi_delta = sign(x)|x|^(1+alpha)/delta inside, psi outside (method.md (2.4)).
  EXPECT_NEAR(phi_delta(0.04, 0.5, 0.16), 0.008 / 0.16, 1e-15);
  EXPECT_NEAR(phi_delta(-0.04, 0.5, 0.16), -0.05, 1e-15);
  EXPECT_NEAR(phi_delta(0.25, 0.5, 0.16), 0.5, 1e-15);
  EXPECT_EQ(phi_delta(0.0, 0.5, 0.16), 0.0);
}

TEST(BoundaryLayer, PhiContinuousOddSignPreserving) {
  for (double alpha : {0.2, 0.6, 0.9}) {
    for (double delta : {1e-3, 0.01, 0.5}) {
      // Continuity at ±delta: both branches give delta^alpha, and a step of 1e-12 moves little.
      const double at = std::pow(delta, alpha);
      EXPECT_NEAR(phi_delta(delta, alpha, delta), at, 1e-14 * at);
      for (double eps : {1e-9, 1e-12}) {
        const double x = delta * (1 + eps), y = delta * (1 - eps);
        const double lip = lipschitz_bound(alpha, delta);
        EXPECT_LE(std::abs(phi_delta(x, alpha, delta) - at), 1.01 * lip * delta * eps + 1e-15);
        EXPECT_LE(std::abs(phi_delta(y, alpha, delta) - at), 1.01 * lip * delta * eps + 1e-15);
        EXPECT_NEAR(phi_delta(-x, alpha, delta), -phi_delta(x, alpha, delta), 0.0);
      }
      for (int k = -400; k <= 400; ++k) {
        const double x = delta * 3.0 * k / 400.0;
        const double p = phi_delta(x, alpha, delta);
        EXPECT_EQ(phi_delta(-x, alpha, delta), -p);
        if (x > 0) {
          EXPECT_GT(p, 0.0);
        } else if (x < 0) {
          EXPECT_LT(p, 0.0);
        }
      }
    }
  }
}

TEST(BoundaryLayer, DerivativeMatchesCentralDifferences) {
  for (double alpha : {0.3, 0.6, 0.9}) {
    const double delta = 0.02;
    for (double u : {0.05, 0.3, 0.77, 0.999, 1.001, 1.5, 4.0, 40.0}) {
      for (double sgn : {-1.0, 1.0}) {
        const double x = sgn * u * delta;
        const double h = 1e-6 * std::abs(x);
        const double fd =
            (phi_delta(x + h, alpha, delta) - phi_delta(x - h, alpha, delta)) / (2 * h);
        const double an = phi_delta_derivative(x, alpha, delta);
        EXPECT_NEAR(an, fd, 1e-6 * std::abs(an)) << alpha << " x " << x;
      }
    }
    // At 0 the derivative is 0 (phi ~ |x|^(1+alpha)/delta); the difference quotient -> 0.
    EXPECT_EQ(phi_delta_derivative(0.0, alpha, delta), 0.0);
    const double h = 1e-9;
    EXPECT_LT(std::abs(phi_delta(h, alpha, delta) - phi_delta(-h, alpha, delta)) / (2 * h),
              2 * std::pow(h, alpha) / delta);
    // The kink at |x| = delta: one-sided slopes are (1+alpha) delta^(alpha-1) inside and
    // alpha delta^(alpha-1) outside; phi_delta_derivative(delta) returns the inner one.
    const double hd = 1e-7 * delta;
    const double left = (phi_delta(delta, alpha, delta) - phi_delta(delta - hd, alpha, delta)) / hd;
    const double right =
        (phi_delta(delta + hd, alpha, delta) - phi_delta(delta, alpha, delta)) / hd;
    EXPECT_NEAR(left, (1 + alpha) * std::pow(delta, alpha - 1), 1e-5 * left);
    EXPECT_NEAR(right, alpha * std::pow(delta, alpha - 1), 1e-5 * right);
    EXPECT_DOUBLE_EQ(phi_delta_derivative(delta, alpha, delta), lipschitz_bound(alpha, delta));
    EXPECT_DOUBLE_EQ(phi_delta_derivative(-delta, alpha, delta), lipschitz_bound(alpha, delta));
  }
}

TEST(BoundaryLayer, ClosedFormsOnHandComputedCases) {
  // alpha = 1/2, delta = 1/4: L = 1.5 · 4^(1/2) = 3; E = (1/2)^(1/2)/(3/2)^(3/2) · (1/4)^(1/2)
  // = 1/(3 sqrt 3).
  EXPECT_NEAR(lipschitz_bound(0.5, 0.25), 3.0, 1e-15);
  EXPECT_NEAR(error_bound(0.5, 0.25), 1.0 / (3.0 * std::sqrt(3.0)), 1e-15);
  // Corollary 1 with alpha = 1/2: lo = (1.5/L)^2, hi = (eps 1.5^1.5/0.5^0.5)^2 = 6.75 eps^2.
  const DeltaInterval a = corollary_interval(0.5, 0.2, 6.0);
  EXPECT_NEAR(a.lo, 0.0625, 1e-15);
  EXPECT_NEAR(a.hi, 0.27, 1e-14);
  EXPECT_TRUE(a.feasible);
  // The hand-set (method.md §3.6) alpha = 0.6, delta = 0.01 is the boundary of its own interval.
  const double alpha = 0.6, delta = 0.01;
  const DeltaInterval own =
      corollary_interval(alpha, error_bound(alpha, delta), lipschitz_bound(alpha, delta));
  EXPECT_NEAR(own.lo, delta, 1e-12);
  EXPECT_NEAR(own.hi, delta, 1e-12);
  const DeltaInterval bad = corollary_interval(0.5, 0.2, 1.0);  // lo = 2.25 > hi = 0.27
  EXPECT_NEAR(bad.lo, 2.25, 1e-14);
  EXPECT_FALSE(bad.feasible);
}

TEST(BoundaryLayer, CorollaryMembersMeetBothBounds) {
  for (double alpha : {0.2, 0.5, 0.8}) {
    // Requirements met with slack by delta0 = 0.01, so the interval is non-empty around it.
    const double eps_max = 2 * error_bound(alpha, 0.01), lip_max = 2 * lipschitz_bound(alpha, 0.01);
    const DeltaInterval iv = corollary_interval(alpha, eps_max, lip_max);
    ASSERT_TRUE(iv.feasible) << alpha;
    for (int k = 0; k <= 50; ++k) {
      const double d = iv.lo * std::pow(iv.hi / iv.lo, k / 50.0);
      EXPECT_LE(lipschitz_bound(alpha, d), lip_max * (1 + 1e-12)) << alpha << " " << d;
      EXPECT_LE(error_bound(alpha, d), eps_max * (1 + 1e-12)) << alpha << " " << d;
    }
    // Just outside the interval one bound fails.
    EXPECT_GT(lipschitz_bound(alpha, iv.lo * 0.99), lip_max);
    EXPECT_GT(error_bound(alpha, iv.hi * 1.01), eps_max);
  }
}

TEST(BoundaryLayer, BoundsAreTightNumerically) {
  // Dense sampling: sup |phi - psi| and the largest difference quotient reach E and L.
  for (double alpha : {0.3, 0.6}) {
    const double delta = 0.05;
    double worst_err = 0.0, worst_lip = 0.0;
    const int n = 200000;
    double prev_x = -2 * delta, prev_phi = phi_delta(prev_x, alpha, delta);
    for (int k = 1; k <= n; ++k) {
      const double x = -2 * delta + 4 * delta * k / n;
      const double p = phi_delta(x, alpha, delta);
      worst_err = std::max(worst_err, std::abs(p - psi(x, alpha)));
      worst_lip = std::max(worst_lip, std::abs(p - prev_phi) / (x - prev_x));
      prev_x = x;
      prev_phi = p;
    }
    const double E = error_bound(alpha, delta), L = lipschitz_bound(alpha, delta);
    EXPECT_LE(worst_err, E * (1 + 1e-12));
    EXPECT_GT(worst_err, E * (1 - 1e-6));
    EXPECT_LE(worst_lip, L * (1 + 1e-9));
    EXPECT_GT(worst_lip, L * (1 - 1e-3));
    // The error peaks at |x| = delta alpha / (1 + alpha) (method.md (2.7)).
    const double xs = delta * alpha / (1 + alpha);
    EXPECT_NEAR(std::abs(phi_delta(xs, alpha, delta) - psi(xs, alpha)), E, 1e-14);
  }
}

TEST(BoundaryLayer, ClosedFormsValidate) {
  auto expect_msg = [](auto f, const char* needle) {
    try {
      f();
      ADD_FAILURE() << "no throw for " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expect_msg([] { lipschitz_bound(0.0, 0.1); }, "alpha");
  expect_msg([] { lipschitz_bound(1.0, 0.1); }, "alpha");
  expect_msg([] { error_bound(0.5, 0.0); }, "delta");
  expect_msg([] { error_bound(0.5, -1.0); }, "delta");
  expect_msg([] { corollary_interval(1.5, 0.1, 1.0); }, "alpha");
  expect_msg([] { corollary_interval(0.5, 0.0, 1.0); }, "eps_max");
  expect_msg([] { corollary_interval(0.5, 0.1, -2.0); }, "lip_max");
}

TEST(BoundaryLayer, ElementWiseMatchesScalarAndDoesNotAllocate) {
  Eigen::VectorXd x(6), out(6), in_place(6);
  x << -0.3, -0.01, 0.0, 0.004, 0.02, 2.0;
  const double a = 0.6, d = 0.01;
  const long before = test::heap_allocations();
  phi_delta(x, a, d, out);
  for (int i = 0; i < 6; ++i) in_place[i] = x[i];
  phi_delta(in_place, a, d, in_place);  // aliasing is allowed
  const long after = test::heap_allocations();
  EXPECT_EQ(after - before, 0);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(out[i], phi_delta(x[i], a, d));
    EXPECT_EQ(in_place[i], out[i]);
  }
  phi_delta_derivative(x, a, d, out);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(out[i], phi_delta_derivative(x[i], a, d));
  psi(x, a, out);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(out[i], psi(x[i], a));
  sig(x, 0.5, out);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(out[i], sig(x[i], 0.5));
  sat(x, 0.05, out);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(out[i], sat(x[i] / 0.05));
}

// ------------------------------------------------------------------------------- RBF network

RbfSettings two_node_settings() {
  RbfSettings s;
  s.centres.resize(2, 2);
  s.centres << 0.0, 0.0, 1.0, -1.0;  // c_1 = (0, 0), c_2 = (1, -1)
  s.widths.resize(2);
  s.widths << 1.0, 0.5;
  s.gamma = Eigen::Vector2d(2.0, 3.0);
  s.sigma = 0.5;
  return s;
}

TEST(RbfNetwork, HandBuiltTwoNodeOutput) {
  RbfNetwork net(two_node_settings(), 2, 1e-3);
  Eigen::MatrixXd w(2, 2);
  w << 1.0, 2.0, 3.0, 4.0;
  net.set_weights(w);
  const Eigen::Vector2d s(0.5, 0.5);
  const Eigen::VectorXd& y = net.evaluate(s);
  // ‖s - c_1‖² = 0.5, 2 b_1² = 2 -> h_1 = e^-0.25; ‖s - c_2‖² = 2.5, 2 b_2² = 0.5 -> h_2 = e^-5.
  const double h1 = std::exp(-0.25), h2 = std::exp(-5.0);
  EXPECT_NEAR(net.hidden()[0], h1, 1e-15);
  EXPECT_NEAR(net.hidden()[1], h2, 1e-15);
  EXPECT_NEAR(y[0], 1.0 * h1 + 3.0 * h2, 1e-15);
  EXPECT_NEAR(y[1], 2.0 * h1 + 4.0 * h2, 1e-15);
  net.reset();
  EXPECT_TRUE(net.weights().isZero());
  EXPECT_TRUE(net.evaluate(s).isZero());
}

TEST(RbfNetwork, CentresSpreadEvenlyPerDimension) {
  RbfSettings s;  // m = 7 on [-1.5, 1.5], b = 1 (method.md §2.3 defaults)
  s.gamma = Eigen::VectorXd::Constant(6, 50.0);
  RbfNetwork net(s, 6, 1e-4);
  ASSERT_EQ(net.nodes(), 7);
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 6; ++j) EXPECT_NEAR(net.centres()(j, i), -1.5 + 0.5 * i, 1e-15);
  s.nodes = 1;
  RbfNetwork one(s, 6, 1e-4);
  EXPECT_TRUE(one.centres().isZero());  // midpoint of [-1.5, 1.5]
}

TEST(RbfNetwork, WeightLawConvergesToItsFixedPoint) {
  RbfNetwork net(two_node_settings(), 2, 0.01);
  const Eigen::Vector2d s(0.3, -0.7);
  net.evaluate(s);
  const Eigen::VectorXd h = net.hidden();
  // Exact solution from W(0) = 0 with s held: w_j(t) = (1 - e^{-γ_j σ t}) h s_j / σ.
  for (int k = 0; k < 10; ++k) net.adapt(s);
  for (int j = 0; j < 2; ++j) {
    const double g = j == 0 ? 2.0 : 3.0;
    const Eigen::VectorXd expect = (1 - std::exp(-g * 0.5 * 0.1)) * h * s[j] / 0.5;
    EXPECT_LT((net.weights().col(j) - expect).norm(), 1e-14) << j;
  }
  for (int k = 0; k < 5000; ++k) net.adapt(s);                  // γσt = 25 .. 37.5
  const Eigen::MatrixXd fixed_point = h * s.transpose() / 0.5;  // W* = h sᵀ/σ
  EXPECT_LT((net.weights() - fixed_point).norm(), 1e-10);
  // From any start, too.
  net.set_weights(Eigen::MatrixXd::Constant(2, 2, 5.0));
  for (int k = 0; k < 5000; ++k) net.evaluate_and_adapt(s);
  EXPECT_LT((net.weights() - fixed_point).norm(), 1e-9);
}

TEST(RbfNetwork, NoLeakageIsAPureIntegratorAndEvaluateUsesWeightsBeforeTheUpdate) {
  RbfSettings st = two_node_settings();
  st.sigma = 0.0;
  RbfNetwork net(st, 2, 0.01);
  const Eigen::Vector2d s(0.2, 0.4);
  const Eigen::VectorXd first = net.evaluate_and_adapt(s);
  EXPECT_TRUE(first.isZero());  // W was 0 at the start of the period
  for (int k = 1; k < 100; ++k) net.evaluate_and_adapt(s);
  const Eigen::VectorXd h = net.hidden();
  for (int j = 0; j < 2; ++j) {
    const double g = j == 0 ? 2.0 : 3.0;
    EXPECT_LT((net.weights().col(j) - g * 100 * 0.01 * h * s[j]).norm(), 1e-13);
  }
}

TEST(RbfNetwork, PerTickCallsDoNotAllocate) {
  RbfSettings st;
  st.gamma = Eigen::VectorXd::Constant(6, 50.0);
  RbfNetwork net(st, 6, 1e-4);
  Eigen::VectorXd s = Eigen::VectorXd::Constant(6, 0.1);
  double sink = 0.0;
  const long before = test::heap_allocations();
  for (int k = 0; k < 1000; ++k) {
    s[0] = 0.001 * k;
    sink += net.evaluate(s)[0];
    net.adapt(s);
    sink += net.evaluate_and_adapt(s)[5];
  }
  const long after = test::heap_allocations();
  EXPECT_EQ(after - before, 0);
  EXPECT_TRUE(std::isfinite(sink));
}

TEST(RbfNetwork, BadSettingsThrowNamingTheField) {
  auto expect_msg = [](const RbfSettings& s, int n, double T, const char* needle) {
    try {
      RbfNetwork net(s, n, T);
      ADD_FAILURE() << "no throw for " << needle;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  RbfSettings ok;
  ok.gamma = Eigen::VectorXd::Constant(2, 1.0);
  RbfSettings s = ok;
  s.nodes = 0;
  expect_msg(s, 2, 1e-3, "nodes");
  s = ok;
  s.width = 0.0;
  expect_msg(s, 2, 1e-3, "width");
  s = ok;
  s.gamma[1] = -1.0;
  expect_msg(s, 2, 1e-3, "gamma[1]");
  s = ok;
  s.gamma = Eigen::VectorXd::Ones(3);
  expect_msg(s, 2, 1e-3, "gamma");
  s = ok;
  s.sigma = -0.1;
  expect_msg(s, 2, 1e-3, "sigma");
  s = ok;
  s.centre_hi = -2.0;
  expect_msg(s, 2, 1e-3, "centre_lo");
  s = ok;
  s.centres = Eigen::MatrixXd::Zero(3, 4);
  expect_msg(s, 2, 1e-3, "centres");
  s = ok;
  s.widths = Eigen::VectorXd::Ones(5);
  expect_msg(s, 2, 1e-3, "widths");
  expect_msg(ok, 2, 0.0, "period");
  RbfNetwork net(ok, 2, 1e-3);
  EXPECT_THROW(net.set_weights(Eigen::MatrixXd::Zero(2, 2)), std::invalid_argument);
}

}  // namespace
}  // namespace armtune
