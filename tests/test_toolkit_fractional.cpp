// Fractional integral D^{-mu} (SPEC §3): Oustaloup, refined Oustaloup and Grünwald–Letnikov
// against the closed forms D^{-mu}1 = t^mu/Gamma(1+mu), D^{-mu}t = t^(1+mu)/Gamma(2+mu), against
// each other, against exact discrete identities of the Grünwald–Letnikov sum, and the filters'
// frequency responses against (j omega)^-mu.
//
// Horizons and periods: filters at T = 1e-4 s over 20 s (2e5 samples); Grünwald–Letnikov full
// memory is O(k) per sample, so it runs at T = 2e-3 s over 20 s (1e4 samples, 5e7 terms);
// short memory at T = 1e-4 s with L = 2000 (0.2 s) over 1 s.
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

// Max abs / relative error of one output over a window [t_lo, t_hi].
struct ErrorStat {
  double t_lo, t_hi;
  double max_abs = 0.0, max_rel = 0.0;
  void add(double t, double y, double exact) {
    if (t < t_lo - 1e-12 || t > t_hi + 1e-9) return;
    const double e = std::abs(y - exact);
    max_abs = std::max(max_abs, e);
    max_rel = std::max(max_rel, e / std::abs(exact));
  }
};

// Windows [t_lo, 20] s with t_lo = 0.01, 0.1, 1; outputs: [0] value for f = 1, [1] value for
// f = t, [2] derivative for f = 1, [3] derivative for f = t.
constexpr int kWindows = 3;
const double kWindowStart[kWindows] = {0.01, 0.1, 1.0};
struct RunErrors {
  ErrorStat e[kWindows][4];
  RunErrors() {
    for (int w = 0; w < kWindows; ++w)
      for (int i = 0; i < 4; ++i) e[w][i] = ErrorStat{kWindowStart[w], 20.0};
  }
};

// Runs channel 0 with f = 1 and channel 1 with f = t from t = 0 to `horizon`; the closed forms
// are scaled by `gain` (1 except for the refined filter's published gain offset).
RunErrors run_closed_form(FractionalIntegral& fi, double mu, double horizon, double gain = 1.0) {
  const double T = fi.period();
  const double g1 = std::tgamma(1.0 + mu), g2 = std::tgamma(2.0 + mu), g0 = std::tgamma(mu);
  RunErrors r;
  Eigen::VectorXd u(2), du(2);
  fi.reset();
  const long steps = std::lround(horizon / T);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * T;
    u << 1.0, t;
    du << 0.0, 1.0;
    fi.step(u, du);
    if (t < 0.01 - 1e-12) continue;
    const double exact[4] = {std::pow(t, mu) / g1, std::pow(t, 1.0 + mu) / g2, std::pow(t, mu - 1.0) / g0,
                             std::pow(t, mu) / g1};
    const double got[4] = {fi.value()[0], fi.value()[1], fi.derivative()[0], fi.derivative()[1]};
    for (int w = 0; w < kWindows; ++w)
      for (int i = 0; i < 4; ++i) r.e[w][i].add(t, got[i], gain * exact[i]);
  }
  return r;
}

void print_rows(const char* method, double mu, const RunErrors& r) {
  const char* names[4] = {"D^-mu 1", "D^-mu t", "(D^-mu 1)'", "(D^-mu t)'"};
  for (int i = 0; i < 4; ++i)
    std::printf(
        "  %-22s mu=%.1f %-10s rel [0.01,20] %.2e [0.1,20] %.2e [1,20] %.2e | abs %.2e "
        "%.2e %.2e\n",
        method, mu, names[i], r.e[0][i].max_rel, r.e[1][i].max_rel, r.e[2][i].max_rel, r.e[0][i].max_abs,
        r.e[1][i].max_abs, r.e[2][i].max_abs);
}

// The counter itself is checked by AllocationCounter.SeesMallocEigenAndOperatorNew
// (alloc_counter.hpp), so the no-allocation tests below can fail.

const double kMus[3] = {0.3, 0.5, 0.8};

// Bounds (relative, per window [0.01|0.1|1, 20] s) for value and derivative outputs; measured
// values are printed, the bounds leave ~1.5x margin. Oustaloup with [1e-3, 1e3] rad/s, N = 5:
// <= 1.4 % on [0.1, 20] s; near t = 0.01 s (a decade from 1/omega_h, where its phase is off by
// several degrees) up to 14 %.
struct Bounds {
  double value[kWindows];
  double derivative[kWindows];
};

void expect_within(const RunErrors& r, const Bounds& b, const char* method, double mu) {
  for (int w = 0; w < kWindows; ++w)
    for (int i = 0; i < 4; ++i)
      EXPECT_LT(r.e[w][i].max_rel, i < 2 ? b.value[w] : b.derivative[w])
          << method << " mu " << mu << " output " << i << " window from " << kWindowStart[w];
}

TEST(FractionalClosedForm, Oustaloup) {
  for (double mu : kMus) {
    OustaloupSettings s;
    s.mu = mu;
    OustaloupIntegral fi(s, 2, 1e-4);
    const RunErrors r = run_closed_form(fi, mu, 20.0);
    print_rows("oustaloup", mu, r);
    expect_within(r, Bounds{{0.21, 0.021, 0.013}, {0.095, 0.03, 0.03}}, "oustaloup", mu);
  }
}

TEST(FractionalClosedForm, RefinedOustaloupUpToItsPublishedGain) {
  for (double mu : kMus) {
    RefinedOustaloupSettings s;
    s.mu = mu;
    RefinedOustaloupIntegral fi(s, 2, 1e-4);
    // The published gain makes the filter (d/b)^(1-mu) s^-mu in mid band (see the header).
    const double offset = std::pow(s.d / s.b, 1.0 - mu);
    const RunErrors raw = run_closed_form(fi, mu, 20.0);
    print_rows("refined (raw)", mu, raw);
    // Against the closed form itself the error is about 1 - offset ...
    EXPECT_GT(raw.e[2][0].max_rel, 0.8 * (1.0 - offset));
    EXPECT_LT(raw.e[2][0].max_rel, 1.2 * (1.0 - offset));
    // ... and against offset × closed form it is the approximation error.
    const RunErrors r = run_closed_form(fi, mu, 20.0, offset);
    print_rows("refined (/0.9^(1-mu))", mu, r);
    expect_within(r, Bounds{{0.01, 0.0014, 0.0014}, {0.007, 0.007, 0.007}}, "refined", mu);
  }
}

TEST(FractionalClosedForm, GrunwaldLetnikovFullMemory) {
  for (double mu : kMus) {
    FractionalSettings fs;
    fs.method = "grunwald_letnikov";
    fs.mu = mu;
    fs.memory = 0;
    fs.horizon = 20.0;
    auto fi = make_fractional_integral(fs, 2, 2e-3);
    const RunErrors r = run_closed_form(*fi, mu, 20.0);
    print_rows("gl_full T=2e-3", mu, r);
    // First order: for f = 1 the relative error is ≈ mu(1+mu)/(2k), k = t/T (here 5, 50, 500).
    for (int w = 0; w < kWindows; ++w) {
      const double k = kWindowStart[w] / 2e-3;
      EXPECT_LT(r.e[w][0].max_rel, 1.2 * mu * (1 + mu) / (2 * k)) << mu << " window " << w;
    }
    expect_within(r, Bounds{{0.2, 0.022, 0.0022}, {0.04, 0.004, 0.0004}}, "gl_full", mu);
  }
}

TEST(FractionalClosedForm, GrunwaldLetnikovShortMemoryInsideItsMemory) {
  // t <= L T: short memory is the full sum, so it matches the closed form like full memory.
  for (double mu : kMus) {
    GrunwaldLetnikovSettings s;
    s.mu = mu;
    s.memory = 2000;
    GrunwaldLetnikovIntegral fi(s, 2, 1e-4);
    const double g1 = std::tgamma(1.0 + mu), g2 = std::tgamma(2.0 + mu);
    ErrorStat e1{0.01, 0.2}, et{0.01, 0.2};
    Eigen::VectorXd u(2), du = Eigen::VectorXd::Zero(2);
    for (long k = 0; k <= 2000; ++k) {
      const double t = k * 1e-4;
      u << 1.0, t;
      fi.step(u, du);
      if (k >= 100) {
        e1.add(t, fi.value()[0], std::pow(t, mu) / g1);
        et.add(t, fi.value()[1], std::pow(t, 1 + mu) / g2);
      }
    }
    std::printf("  gl_short L=2000    mu=%.1f D^-mu 1 [0.01,0.2]: rel %.3e   D^-mu t: rel %.3e\n", mu, e1.max_rel,
                et.max_rel);
    EXPECT_LT(e1.max_rel, 0.5 * mu * (1 + mu) / 100.0 * 1.2);
    EXPECT_LT(et.max_rel, 0.02);
  }
}

// Σ_{j=0}^{k} w_j = Gamma(k+1+mu) / (Gamma(1+mu) Gamma(k+1)) (binomial identity), and
// w_j = Gamma(j+mu) / (Gamma(mu) Gamma(j+1)): an independent check of the recursion.
double gl_weight_sum(double mu, long k) {
  return std::exp(std::lgamma(k + 1.0 + mu) - std::lgamma(1.0 + mu) - std::lgamma(k + 1.0));
}

// method.md §2.2.6: with the input held at c over [−h, 0) and after, D^{−μ} is the integral of a
// constant from −h: c (t + h)^μ / Γ(1+μ), with the bounded derivative c (t + h)^{μ−1} / Γ(μ) at
// t = 0 (without the history it would grow like t^{μ−1}). Checked for the filters and for
// Grünwald–Letnikov from t = 0 on.
TEST(FractionalHistory, HeldInputBeforeTheStartIsTheIntegralFromMinusH) {
  const double T = 1e-4, h = 0.01, c = 0.7;
  for (const char* method : {"oustaloup", "grunwald_letnikov"}) {
    for (double mu : kMus) {
      SCOPED_TRACE(std::string(method) + " mu " + std::to_string(mu));
      FractionalSettings fs;
      fs.method = method;
      fs.mu = mu;
      fs.horizon = 1.0;
      fs.history = h;
      auto fi = make_fractional_integral(fs, 1, T);
      const Eigen::VectorXd u = Eigen::VectorXd::Constant(1, c), du = Eigen::VectorXd::Zero(1);
      fi->reset();
      fi->start_with_history(u, std::lround(h / T));
      double worst_value = 0.0, worst_rate = 0.0;
      for (long k = 0; k <= 10000; ++k) {
        fi->step(u, du);
        const double t = static_cast<double>(k) * T;
        const double value = c * std::pow(t + h, mu) / std::tgamma(1.0 + mu);
        const double rate = c * std::pow(t + h, mu - 1.0) / std::tgamma(mu);
        worst_value = std::max(worst_value, std::abs(fi->value()[0] / value - 1.0));
        worst_rate = std::max(worst_rate, std::abs(fi->derivative()[0] / rate - 1.0));
      }
      std::printf("  history %s mu=%.1f: max rel error on [0, 1] s: value %.2e, derivative %.2e\n", method, mu,
                  worst_value, worst_rate);
      // Measured (printed) with ~1.5x margin: the filters' band error near t + h = 0.01 s
      // (cf. FractionalClosedForm.Oustaloup), Grünwald–Letnikov's first-order error
      // mu (1 + mu) / (2 k) with k >= h / T = 100 samples.
      const bool gl = std::string(method) == "grunwald_letnikov";
      EXPECT_LT(worst_value, gl ? 0.011 : 0.09);
      EXPECT_LT(worst_rate, gl ? 0.002 : 0.04);
    }
  }
}

TEST(GrunwaldLetnikov, ConstantInputIsTheBinomialSumFullAndShortMemory) {
  const double mu = 0.5, T = 1e-3;
  const int L = 300;
  GrunwaldLetnikovSettings full{mu, 0, 1001}, shrt{mu, L, 0};
  GrunwaldLetnikovIntegral a(full, 1, T), b(shrt, 1, T);
  Eigen::VectorXd u = Eigen::VectorXd::Ones(1), du = Eigen::VectorXd::Zero(1);
  for (long k = 0; k <= 1000; ++k) {
    a.step(u, du);
    b.step(u, du);
    const double tm = std::pow(T, mu);
    EXPECT_NEAR(a.value()[0], tm * gl_weight_sum(mu, k), 1e-10 * tm * gl_weight_sum(mu, k)) << k;
    const long kk = k < L ? k : L;  // short memory keeps L+1 terms
    EXPECT_NEAR(b.value()[0], tm * gl_weight_sum(mu, kk), 1e-10 * tm * gl_weight_sum(mu, kk)) << k;
  }
  // Derivative = backward difference = GL of order 1 - mu; for f = 1 that sum is the partial sum
  // of the (1 - z)^(1-mu) coefficients, i.e. the k-th coefficient of (1 - z)^-mu:
  // T^(mu-1) Gamma(k+mu) / (Gamma(mu) Gamma(k+1)).
  const long k = 1000;
  const double w = std::exp(std::lgamma(k + mu) - std::lgamma(mu) - std::lgamma(k + 1.0));
  EXPECT_NEAR(a.derivative()[0], std::pow(T, mu - 1.0) * w, 1e-8 * w * std::pow(T, mu - 1.0));
}

TEST(GrunwaldLetnikov, FullMemoryPastItsBufferContinuesAsShortMemory) {
  const double mu = 0.3;
  GrunwaldLetnikovIntegral a(GrunwaldLetnikovSettings{mu, 0, 50}, 1, 0.01);
  GrunwaldLetnikovIntegral b(GrunwaldLetnikovSettings{mu, 49, 0}, 1, 0.01);
  Eigen::VectorXd u(1), du = Eigen::VectorXd::Zero(1);
  for (int k = 0; k < 200; ++k) {
    u[0] = std::sin(0.1 * k);
    a.step(u, du);
    b.step(u, du);
    EXPECT_DOUBLE_EQ(a.value()[0], b.value()[0]) << k;
  }
}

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
  // The sections are the SPEC §3 zeros/poles, recomputed here; all poles are stable.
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
