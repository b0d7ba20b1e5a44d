// Fractional integral D^{-mu} (method.md §2.2): Oustaloup, refined Oustaloup and Grünwald–Letnikov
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

}  // namespace
}  // namespace armtune
