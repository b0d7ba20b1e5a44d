// Fractional integral D^{-mu} filters (method.md §2.2): Oustaloup against Grünwald–Letnikov on a
// smooth input, derivative outputs, hold orders, frequency responses against (j omega)^-mu, the
// realisation formula, the interface (first sample, reset, clone, no allocation, bad settings).
// Closed forms and the Grünwald–Letnikov identities: test_toolkit_fractional.cpp.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "armtune/toolkit/fractional.hpp"

namespace armtune {
namespace {

constexpr double kPi = 3.14159265358979323846;
const double kMus[3] = {0.3, 0.5, 0.8};  // the orders every test runs (as in test_toolkit_fractional.cpp)

TEST(FractionalCrossCheck, OustaloupAgreesWithGrunwaldLetnikovOnASmoothInput) {
  // f(t) = sin(2t) + 0.5 t: both methods at T = 1e-3 over 10 s, compared on [1, 10] s.
  const double mu = 0.5, T = 1e-3;
  OustaloupSettings os;
  os.mu = mu;
  OustaloupIntegral o(os, 1, T);
  GrunwaldLetnikovIntegral g(GrunwaldLetnikovSettings{mu, 0, 10002}, 1, T);
  Eigen::VectorXd u(1), du(1);
  double max_diff = 0.0, max_ref = 0.0;
  for (long k = 0; k <= 10000; ++k) {
    const double t = k * T;
    u[0] = std::sin(2 * t) + 0.5 * t;
    du[0] = 2 * std::cos(2 * t) + 0.5;
    o.step(u, du);
    g.step(u, du);
    if (t >= 1.0) {
      max_diff = std::max(max_diff, std::abs(o.value()[0] - g.value()[0]));
      max_ref = std::max(max_ref, std::abs(g.value()[0]));
    }
  }
  std::printf("  oustaloup vs gl, sin(2t)+t/2, mu=0.5, [1,10] s: max |diff| %.3e (max |y| %.3f)\n", max_diff, max_ref);
  EXPECT_LT(max_diff, 0.01 * max_ref);
}

TEST(FractionalFilters, DerivativeOutputMatchesTheDifferenceOfValues) {
  // An independent check of the chained derivative: central difference of value() vs
  // derivative() on f = sin(3t) (du = 3 cos 3t).
  for (const char* method : {"oustaloup", "refined_oustaloup"}) {
    FractionalSettings fs;
    fs.method = method;
    fs.mu = 0.5;
    const double T = 1e-4;
    auto fi = make_fractional_integral(fs, 1, T);
    Eigen::VectorXd u(1), du(1);
    double prev2 = 0, prev1 = 0, dprev = 0, max_err = 0, max_d = 0;
    for (long k = 0; k <= 50000; ++k) {
      const double t = k * T;
      u[0] = std::sin(3 * t);
      du[0] = 3 * std::cos(3 * t);
      fi->step(u, du);
      const double y = fi->value()[0];
      if (k >= 2 && t > 0.5) {
        max_err = std::max(max_err, std::abs((y - prev2) / (2 * T) - dprev));
        max_d = std::max(max_d, std::abs(dprev));
      }
      prev2 = prev1;
      prev1 = y;
      dprev = fi->derivative()[0];
    }
    std::printf("  %s: max |central diff - derivative()| %.3e (max |derivative| %.3f)\n", method, max_err, max_d);
    EXPECT_LT(max_err, 1e-5 * max_d) << method;
  }
}

TEST(FractionalFilters, FirstOrderHoldConvergesFasterThanZeroOrderHold) {
  // Against the same filter at T = 1e-6 s (converged to ~1e-10), f = sin 3t, at t = 0.7 s.
  auto run = [](const char* method, const char* hold, double T, double& y, double& dy) {
    FractionalSettings fs;
    fs.method = method;
    fs.mu = 0.5;
    fs.hold = hold;
    auto fi = make_fractional_integral(fs, 1, T);
    Eigen::VectorXd u(1), du(1);
    const long K = std::lround(0.7 / T);
    for (long k = 0; k <= K; ++k) {
      u[0] = std::sin(3 * k * T);
      du[0] = 3 * std::cos(3 * k * T);
      fi->step(u, du);
    }
    y = fi->value()[0];
    dy = fi->derivative()[0];
  };
  for (const char* method : {"oustaloup", "refined_oustaloup"}) {
    double y_ref, dy_ref, y1, dy1, y0, dy0;
    run(method, "first_order", 1e-6, y_ref, dy_ref);
    run(method, "first_order", 1e-4, y1, dy1);
    run(method, "zero_order", 1e-4, y0, dy0);
    const double ev1 = std::abs(y1 / y_ref - 1), ed1 = std::abs(dy1 / dy_ref - 1);
    const double ev0 = std::abs(y0 / y_ref - 1), ed0 = std::abs(dy0 / dy_ref - 1);
    std::printf(
        "  %s T=1e-4 vs 1e-6: first_order value %.1e derivative %.1e | zero_order value "
        "%.1e derivative %.1e\n",
        method, ev1, ed1, ev0, ed0);
    EXPECT_LT(ev1, 1e-6) << method;
    EXPECT_LT(ed1, 2e-5) << method;
    EXPECT_LT(ed1, 0.01 * ed0) << method;
  }
}

TEST(FractionalFilters, FrequencyResponseInsideTheBand) {
  for (double mu : kMus) {
    OustaloupSettings os;
    os.mu = mu;
    RefinedOustaloupSettings rs;
    rs.mu = mu;
    const OustaloupIntegral o(os, 1, 1e-4);
    const RefinedOustaloupIntegral r(rs, 1, 1e-4);
    const double offset = std::pow(rs.d / rs.b, 1.0 - mu);  // published gain of the refined filter
    double worst_mag[2] = {0, 0}, worst_ph[2] = {0, 0};
    for (double lw = -2.0; lw <= 2.0 + 1e-9; lw += 0.05) {
      const double w = std::pow(10.0, lw);
      const double mag = std::pow(w, -mu), ph = -mu * kPi / 2;
      const std::complex<double> go = o.frequency_response(w), gr = r.frequency_response(w);
      worst_mag[0] = std::max(worst_mag[0], std::abs(std::abs(go) / mag - 1));
      worst_ph[0] = std::max(worst_ph[0], std::abs(std::arg(go) - ph));
      worst_mag[1] = std::max(worst_mag[1], std::abs(std::abs(gr) / (offset * mag) - 1));
      worst_ph[1] = std::max(worst_ph[1], std::abs(std::arg(gr) - ph));
      if (std::abs(lw) <= 1.0 + 1e-9) {  // [0.1, 10] rad/s: well inside
        EXPECT_LT(std::abs(std::abs(go) / mag - 1), 2e-3) << mu << " " << w;
        EXPECT_LT(std::abs(std::arg(go) - ph), 0.5 * kPi / 180) << mu << " " << w;
      }
    }
    std::printf(
        "  mu=%.1f [1e-2,1e2] rad/s: oustaloup |G|/w^-mu-1 %.2e, phase %.2f deg; refined "
        "|G|/(0.9^(1-mu) w^-mu)-1 %.2e, phase %.2f deg\n",
        mu, worst_mag[0], worst_ph[0] * 180 / kPi, worst_mag[1], worst_ph[1] * 180 / kPi);
    EXPECT_LT(worst_mag[0], 5e-3);
    EXPECT_LT(worst_ph[0], 5.0 * kPi / 180);
    EXPECT_LT(worst_mag[1], 5e-3);
    EXPECT_LT(worst_ph[1], 0.5 * kPi / 180);
  }
}

TEST(FractionalFilters, RealisationIsTheSpecFormula) {
  // The sections are the method.md §2.2.2–§2.2.3 zeros/poles, recomputed here; all poles are stable.
  const double mu = 0.3, wb = 1e-3, wh = 1e3;
  const int N = 5;
  OustaloupSettings os;
  os.mu = mu;
  const OustaloupIntegral o(os, 1, 1e-4);
  ASSERT_EQ(o.sections().size(), 2u * N + 1);
  EXPECT_NEAR(o.gain(), std::pow(wh, -mu), 1e-15);
  for (int k = -N; k <= N; ++k) {
    const double r = -mu;
    const double z = wb * std::pow(wh / wb, (k + N + (1 - r) / 2) / (2.0 * N + 1));
    const double p = wb * std::pow(wh / wb, (k + N + (1 + r) / 2) / (2.0 * N + 1));
    const FirstOrderSection& s = o.sections()[static_cast<std::size_t>(k + N)];
    EXPECT_NEAR(s.pole, p, 1e-12 * p);
    EXPECT_NEAR(s.c + s.pole, z, 1e-12 * p);
    EXPECT_EQ(s.d, 1.0);
  }
  RefinedOustaloupSettings rs;
  rs.mu = mu;
  const RefinedOustaloupIntegral r(rs, 1, 1e-4);
  for (const FirstOrderSection& s : r.sections()) EXPECT_GT(s.pole, 0.0);
  // G(s) at a few points equals the formula evaluated directly.
  for (double w : {1e-3, 0.7, 40.0, 2e3}) {
    const std::complex<double> s(0, w);
    const double q = 1 - mu, b = rs.b, d = rs.d;
    std::complex<double> g =
        std::pow(d * wh / b, q) * (d * s * s + b * wh * s) / (d * (1 - q) * s * s + b * wh * s + d * q) / s;
    for (int k = -N; k <= N; ++k) {
      const double z = wb * std::pow(wh / wb, (k + N + (1 - q) / 2) / (2.0 * N + 1));
      const double p = wb * std::pow(wh / wb, (k + N + (1 + q) / 2) / (2.0 * N + 1));
      g *= (s + z) / (s + p);
    }
    EXPECT_LT(std::abs(r.frequency_response(w) - g), 1e-10 * std::abs(g)) << w;
  }
}

TEST(FractionalInterface, FirstSampleAndResetAndClone) {
  for (const char* method : {"oustaloup", "refined_oustaloup", "grunwald_letnikov"}) {
    FractionalSettings fs;
    fs.method = method;
    fs.mu = 0.4;
    fs.horizon = 1.0;
    auto fi = make_fractional_integral(fs, 3, 1e-3);
    EXPECT_EQ(fi->channels(), 3);
    EXPECT_EQ(fi->name(), method);
    EXPECT_EQ(fi->samples(), 0);
    EXPECT_TRUE(fi->value().isZero());
    Eigen::VectorXd u(3), du(3);
    auto feed = [&](FractionalIntegral& f, int k) {
      u << std::sin(k * 0.01), 1.0, -2.0 * k * 1e-3;
      du << 10 * std::cos(k * 0.01), 0.0, -2.0;
      f.step(u, du);
    };
    for (int k = 0; k < 300; ++k) feed(*fi, k);
    EXPECT_NEAR(fi->time(), 299e-3, 1e-12);
    auto copy = fi->clone();
    for (int k = 300; k < 600; ++k) {
      feed(*fi, k);
      feed(*copy, k);
    }
    EXPECT_EQ(fi->value(), copy->value()) << method;
    EXPECT_EQ(fi->derivative(), copy->derivative()) << method;
    const Eigen::VectorXd after_600 = fi->value();
    fi->reset();
    EXPECT_TRUE(fi->value().isZero());
    for (int k = 0; k < 600; ++k) feed(*fi, k);
    EXPECT_EQ(fi->value(), after_600) << method;
    // Channels are independent: channel 1 (f = 1) does not depend on the others.
    EXPECT_GT(fi->value()[1], 0.0);
  }
}

TEST(FractionalInterface, StepDoesNotAllocate) {
  for (const char* method : {"oustaloup", "refined_oustaloup", "grunwald_letnikov"}) {
    FractionalSettings fs;
    fs.method = method;
    fs.mu = 0.5;
    fs.horizon = 0.5;
    auto fi = make_fractional_integral(fs, 6, 1e-3);
    Eigen::VectorXd u = Eigen::VectorXd::Constant(6, 0.3), du = Eigen::VectorXd::Constant(6, 1.0);
    double sink = 0.0;
    const long before = test::heap_allocations();
    for (int k = 0; k < 400; ++k) {
      u[0] = 0.001 * k;
      fi->step(u, du);
      sink += fi->value()[0] + fi->derivative()[0];
    }
    const long after = test::heap_allocations();
    EXPECT_EQ(after - before, 0) << method;
    EXPECT_TRUE(std::isfinite(sink));
  }
}

void expect_throw_naming(const FractionalSettings& fs, int n, double T, const std::string& needle) {
  try {
    make_fractional_integral(fs, n, T);
    ADD_FAILURE() << "no throw, expected one naming " << needle;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(FractionalInterface, BadSettingsThrowNamingTheField) {
  FractionalSettings ok;
  ok.mu = 0.5;
  FractionalSettings s = ok;
  s.mu = std::numeric_limits<double>::quiet_NaN();
  expect_throw_naming(s, 1, 1e-4, "mu");  // unset mu
  s.mu = 1.0;
  expect_throw_naming(s, 1, 1e-4, "mu");
  s = ok;
  s.omega_b = 0.0;
  expect_throw_naming(s, 1, 1e-4, "omega_b");
  s = ok;
  s.omega_h = 1e-4;
  expect_throw_naming(s, 1, 1e-4, "omega_h");
  s = ok;
  s.order = -1;
  expect_throw_naming(s, 1, 1e-4, "order");
  s = ok;
  s.method = "refined_oustaloup";
  s.refined_b = 0.0;
  expect_throw_naming(s, 1, 1e-4, "b must");
  s.refined_b = 10.0;
  s.refined_d = -1.0;
  expect_throw_naming(s, 1, 1e-4, "d must");
  s = ok;
  s.method = "grunwald_letnikov";
  s.memory = -3;
  expect_throw_naming(s, 1, 1e-4, "memory");
  s.memory = 0;
  s.horizon = 0.0;
  expect_throw_naming(s, 1, 1e-4, "horizon");
  s = ok;
  s.method = "crone";
  expect_throw_naming(s, 1, 1e-4, "method");
  expect_throw_naming(ok, 0, 1e-4, "n (channels)");
  expect_throw_naming(ok, 1, 0.0, "period");
}

}  // namespace
}  // namespace armtune
