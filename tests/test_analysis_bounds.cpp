// Theorem 1 / Corollary 1 numeric checks (method.md §2.1, §8.1). The closed forms are checked against
// hand-derived values, the numeric suprema against the closed forms, and the inequalities
// against a literal re-implementation of φ_δ(x) = |x|^α sat(x/δ) written here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "armtune/analysis/bounds.hpp"

namespace armtune {
namespace {

// method.md (2.4) literally: |x|^α · sat(x/δ).
double phi_literal(double x, double a, double d) {
  const double r = x / d;
  const double sat = r > 1.0 ? 1.0 : (r < -1.0 ? -1.0 : r);
  return std::pow(std::fabs(x), a) * sat;
}
double psi_literal(double x, double a) {
  return x == 0.0 ? 0.0 : std::pow(std::fabs(x), a) * (x > 0 ? 1.0 : -1.0);
}

TEST(AnalysisBounds, ClosedFormsAtHandValues) {
  // α = 1/2, δ = 1e-2: L = 1.5·δ^{−1/2} = 15; E = √½/1.5^{1.5}·δ^{½} = 0.1/(1.5√3).
  EXPECT_NEAR(lipschitz_bound(0.5, 0.01), 15.0, 1e-13);
  EXPECT_NEAR(error_bound(0.5, 0.01), 0.1 / (1.5 * std::sqrt(3.0)), 1e-16);
  // α = 0.6, δ = 1: L = 1.6, E = 0.6^0.6/1.6^1.6.
  EXPECT_NEAR(lipschitz_bound(0.6, 1.0), 1.6, 1e-15);
  EXPECT_NEAR(error_bound(0.6, 1.0), std::pow(0.6, 0.6) / std::pow(1.6, 1.6), 1e-16);
}

TEST(AnalysisBounds, PhiMatchesLiteralDefinition) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 1000; ++k) {
    const double x = u(rng) * 0.02;
    EXPECT_NEAR(bl_phi(x, 0.6, 0.01), phi_literal(x, 0.6, 0.01), 1e-15);
    EXPECT_NEAR(bl_psi(x, 0.6), psi_literal(x, 0.6), 1e-15);
    // The controller's own implementation (toolkit) agrees with this module's.
    EXPECT_NEAR(phi_delta(x, 0.6, 0.01), bl_phi(x, 0.6, 0.01), 1e-15);
    EXPECT_NEAR(psi(x, 0.6), bl_psi(x, 0.6), 1e-15);
    // And the toolkit's derivative with a central difference quotient away from the kinks.
    if (std::fabs(std::fabs(x) - 0.01) > 1e-4) {
      const double h = 1e-7 * std::max(std::fabs(x), 1e-4);
      const double fd = bl_phi_increment(x - h, x + h, 0.6, 0.01) / (2 * h);
      EXPECT_NEAR(phi_delta_derivative(x, 0.6, 0.01), fd, 1e-6 * (1 + std::fabs(fd)));
    }
  }
}

TEST(AnalysisBounds, IncrementIsAccurate) {
  const double a = 0.6, d = 0.01;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  for (int k = 0; k < 2000; ++k) {
    const double x = u(rng), y = u(rng);
    // Far pairs: the naive difference is accurate enough to compare with.
    const double naive = phi_literal(y, a, d) - phi_literal(x, a, d);
    EXPECT_NEAR(bl_phi_increment(x, y, a, d), naive, 1e-14);
    // Near pairs: compare with long double evaluation.
    const double z = x + std::fabs(x) * 1e-9;
    auto phil = [&](long double t) {
      const long double at = std::fabs(t);
      return at <= d ? t * std::pow(at, (long double)a) / d
                     : std::copysign(std::pow(at, (long double)a), t);
    };
    const long double ref = phil(z) - phil(x);
    if (ref != 0.0L) {
      EXPECT_NEAR(bl_phi_increment(x, z, a, d) / static_cast<double>(ref), 1.0, 1e-6);
    }
  }
}

TEST(AnalysisBounds, PropertyLipschitzAndErrorOverRandomAlphaDelta) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> ua(0.05, 0.95), ul(-4.0, 1.0), u(0.0, 1.0);
  for (int trial = 0; trial < 40; ++trial) {
    const double a = ua(rng), d = std::pow(10.0, ul(rng));
    const double L = lipschitz_bound(a, d), E = error_bound(a, d);
    for (int k = 0; k < 500; ++k) {
      const double x = d * (6.0 * u(rng) - 3.0), y = d * (6.0 * u(rng) - 3.0);
      const double fx = phi_literal(x, a, d), fy = phi_literal(y, a, d);
      // Lipschitz inequality, allowing the rounding of the literal evaluation.
      EXPECT_LE(std::fabs(fx - fy),
                L * std::fabs(x - y) * (1 + 1e-12) + 4 * std::numeric_limits<double>::epsilon() *
                                                         std::max(std::fabs(fx), std::fabs(fy)))
          << "a=" << a << " d=" << d << " x=" << x << " y=" << y;
      EXPECT_LE(std::fabs(fx - psi_literal(x, a)), E * (1 + 1e-12));
    }
  }
}

TEST(AnalysisBounds, NumericSupremaAreTightOverRandomAlphaDelta) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> ua(0.05, 0.95), ul(-5.0, 2.0);
  for (int trial = 0; trial < 15; ++trial) {
    const double a = ua(rng), d = std::pow(10.0, ul(rng));
    BoundCheckSettings s;
    s.seed = 100 + trial;
    const BoundCheck c = check_bounds(a, d, s);
    SCOPED_TRACE("alpha=" + std::to_string(a) + " delta=" + std::to_string(d));
    EXPECT_TRUE(c.theorem_holds());
    for (const char* name :
         {"continuous", "odd", "sign_preserving", "lipschitz_not_exceeded", "lipschitz_attained",
          "error_not_exceeded", "error_attained", "c1_at_zero"}) {
      EXPECT_TRUE(c.checks.at(name)) << name;
    }
    EXPECT_LE(c.lipschitz_numeric, c.lipschitz_bound * (1 + 1e-12));
    EXPECT_GE(c.lipschitz_numeric, c.lipschitz_bound * (1 - 1e-9));
    EXPECT_LE(c.error_numeric, c.error_bound * (1 + 1e-12));
    EXPECT_GE(c.error_numeric, c.error_bound * (1 - 1e-9));
    EXPECT_LE(c.largest_random_quotient, c.lipschitz_bound * (1 + 1e-12));
    // Where the suprema sit (method.md §2.1): |x| = δ from inside, |x| = α/(1+α)·δ.
    EXPECT_NEAR(std::fabs(c.lipschitz_x), d, 1e-6 * d);
    EXPECT_LE(std::fabs(c.lipschitz_x), d);
    EXPECT_NEAR(std::fabs(c.error_x), a / (1 + a) * d, 1e-4 * d);
  }
}

TEST(AnalysisBounds, DerivativeJumpsAtDeltaSoC1FailsThere) {
  // φ' = (1+α)δ^{α−1} just inside δ, αδ^{α−1} just outside: a jump of δ^{α−1}; at 0 both
  // one-sided derivatives are 0. So "C¹" holds at 0 only (method.md §9.3).
  for (double a : {0.2, 0.6, 0.9}) {
    for (double d : {1e-3, 0.01, 1.0}) {
      const BoundCheck c = check_bounds(a, d);
      EXPECT_FALSE(c.checks.at("c1"));
      EXPECT_TRUE(c.checks.at("c1_at_zero"));
      EXPECT_NEAR(c.derivative_jump / std::pow(d, a - 1.0), 1.0, 1e-5);
      EXPECT_TRUE(c.theorem_holds());
    }
  }
}

TEST(AnalysisBounds, CorollaryIntervalHandValues) {
  // α = 1/2: lo = (1.5/L̄)², hi = (ε̄·1.5^{1.5}/√½)² = (ε̄·1.5√3)².
  const DeltaInterval c = corollary_interval(0.5, 0.1, 15.0);
  EXPECT_NEAR(c.lo, 0.01, 1e-15);
  EXPECT_NEAR(c.hi, std::pow(0.1 * 1.5 * std::sqrt(3.0), 2), 1e-14);
  EXPECT_TRUE(c.feasible);
  EXPECT_TRUE(delta_in_interval(c, 0.02));
  EXPECT_FALSE(delta_in_interval(c, 0.005));
  // L̄ = 1.5 → lo = 1 > hi = 0.0675: infeasible, contains nothing.
  const DeltaInterval bad = corollary_interval(0.5, 0.1, 1.5);
  EXPECT_FALSE(bad.feasible);
  EXPECT_FALSE(delta_in_interval(bad, 0.5));
}

TEST(AnalysisBounds, CorollaryIntervalIsExactlyWhereBothBoundsHold) {
  for (double a : {0.3, 0.6, 0.8}) {
    const double eps_max = 0.05, lip_max = 1000.0;
    const DeltaInterval c = corollary_interval(a, eps_max, lip_max);
    ASSERT_TRUE(c.feasible) << a;
    for (int k = 0; k <= 4; ++k) {  // log-spaced through the interval, ends included
      const double d = c.lo * std::pow(c.hi / c.lo, k / 4.0);
      const BoundCheck b = check_bounds(a, d);
      EXPECT_LE(b.lipschitz_numeric, lip_max * (1 + 1e-12)) << a << " " << d;
      EXPECT_LE(b.error_numeric, eps_max * (1 + 1e-12)) << a << " " << d;
    }
    // Just outside (1e-6 relative): the numeric values, tight to 1e-9, exceed one bound.
    const BoundCheck below = check_bounds(a, c.lo * (1 - 1e-6));
    EXPECT_GT(below.lipschitz_numeric, lip_max);
    const BoundCheck above = check_bounds(a, c.hi * (1 + 1e-6));
    EXPECT_GT(above.error_numeric, eps_max);
  }
}

TEST(AnalysisBounds, TableAndWriters) {
  BoundCheckSettings s;
  s.samples = 2001;
  const auto rows = bound_table({0.3, 0.6}, {1e-3, 1e-2, 1e-1}, s);
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_DOUBLE_EQ(rows[4].alpha, 0.6);
  EXPECT_DOUBLE_EQ(rows[4].delta, 1e-2);
  for (const auto& r : rows) EXPECT_TRUE(r.theorem_holds);
  const std::string csv = bound_table_csv(rows);
  std::istringstream is(csv);
  std::string line;
  std::getline(is, line);
  EXPECT_EQ(line,
            "alpha,delta,lipschitz_bound,lipschitz_numeric,error_bound,error_numeric,"
            "theorem_holds");
  int n = 0;
  while (std::getline(is, line)) {
    double v[6];
    char flag[8];
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%7s", &v[0], &v[1], &v[2], &v[3],
                          &v[4], &v[5], flag),
              7);
    EXPECT_EQ(v[2], rows[n].lipschitz_bound);  // 17 significant digits round-trip
    EXPECT_EQ(v[5], rows[n].error_numeric);
    EXPECT_STREQ(flag, "true");
    ++n;
  }
  EXPECT_EQ(n, 6);
  const std::string md = bound_table_markdown(rows);
  EXPECT_EQ(std::count(md.begin(), md.end(), '\n'), 8);
  EXPECT_NE(md.find("| 0.6 | 0.01 | 10.09"), std::string::npos) << md;
}

TEST(AnalysisBounds, SignalCheckHandCases) {
  const double a = 0.6, d = 0.01;
  // A sample exactly at the error peak u* = α/(1+α): max error = E.
  const SignalBoundCheck peak = check_signal(a, d, {0.0, -a / (1 + a) * d, 0.5 * d});
  EXPECT_NEAR(peak.max_error / error_bound(a, d), 1.0, 1e-14);
  EXPECT_EQ(peak.max_error_index, 1u);
  // {0, δ}: one quotient, φ(δ)/δ = δ^{α−1}.
  const SignalBoundCheck two = check_signal(a, d, {0.0, d});
  EXPECT_NEAR(two.max_quotient_consecutive, std::pow(d, a - 1), 1e-12);
  EXPECT_EQ(two.pairs, 1u);
  // Equal samples are skipped, window pairs are counted: 4 distinct of 5 samples, window 8.
  const SignalBoundCheck rep = check_signal(a, d, {0.001, 0.001, 0.002, 0.003, 0.004});
  EXPECT_EQ(rep.pairs, 9u);  // 10 pairs minus the one equal pair
}

TEST(AnalysisBounds, SignalCheckAlongDecayingError) {
  // e(t) = 0.05·e^{−2t}·cos(15t), t ∈ [0, 3] at 1e-4 s: it crosses the layer many times.
  const double a = 0.6, d = 0.01;
  std::vector<double> e;
  for (int k = 0; k <= 30000; ++k) {
    const double t = 1e-4 * k;
    e.push_back(0.05 * std::exp(-2 * t) * std::cos(15 * t));
  }
  const SignalBoundCheck c = check_signal(a, d, e);
  EXPECT_TRUE(c.error_within);
  EXPECT_TRUE(c.lipschitz_within);
  EXPECT_LE(c.max_error, c.error_bound * (1 + 1e-12));
  EXPECT_GT(c.max_error, 0.999 * c.error_bound);  // dense samples pass near the peak
  EXPECT_LE(c.max_quotient_window, c.lipschitz_bound * (1 + 1e-12));
  EXPECT_GT(c.max_quotient_consecutive, 0.99 * c.lipschitz_bound);
  EXPECT_GE(c.max_quotient_window, c.max_quotient_consecutive);
}

TEST(AnalysisBounds, BadInputsThrowWithNames) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto msg = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_NE(msg([&] { check_bounds(1.0, 0.01); }).find("alpha must be in (0, 1)"),
            std::string::npos);
  EXPECT_NE(msg([&] { check_bounds(0.0, 0.01); }).find("alpha"), std::string::npos);
  EXPECT_NE(msg([&] { check_bounds(nan, 0.01); }).find("alpha"), std::string::npos);
  EXPECT_NE(msg([&] { check_bounds(0.5, 0.0); }).find("delta must be finite and > 0"),
            std::string::npos);
  EXPECT_NE(msg([&] { check_bounds(0.5, nan); }).find("delta"), std::string::npos);
  EXPECT_NE(msg([&] { check_bounds(0.5, -1.0); }).find("delta"), std::string::npos);
  BoundCheckSettings s;
  s.samples = 10;
  EXPECT_NE(msg([&] { check_bounds(0.5, 0.01, s); }).find("samples"), std::string::npos);
  EXPECT_THROW(corollary_interval(0.5, -1.0, 10.0), std::invalid_argument);
  EXPECT_THROW(corollary_interval(0.5, 0.1, nan), std::invalid_argument);
  EXPECT_THROW(corollary_interval(1.5, 0.1, 10.0), std::invalid_argument);
  EXPECT_THROW(bound_table({0.5}, {0.01, -1.0}), std::invalid_argument);
  EXPECT_THROW(check_signal(0.5, 0.01, {0.0, nan}), std::invalid_argument);
  EXPECT_THROW(check_signal(0.5, 0.0, {0.0}), std::invalid_argument);
  SignalBoundCheckSettings ss;
  ss.window = 0;
  EXPECT_THROW(check_signal(0.5, 0.01, {0.0}, ss), std::invalid_argument);
}

}  // namespace
}  // namespace armtune

// Issue 14: at δ = 1e300 and 1e-300 the sampled values overflow / underflow; the check must not
// report a false violation, and E(α,δ)/δ^α, L(α,δ)/δ^{α−1} and observed/bound must be those at
// δ = 1 (φ_δ is homogeneous: φ_δ(δu) = δ^α φ_1(u)).
TEST(AnalysisBounds, ExtremeDeltaGivesNoFalseVerdictAndScalesExactly) {
  for (double alpha : {0.2, 0.6, 0.95}) {
    const armtune::BoundCheck unit = armtune::check_bounds(alpha, 1.0);
    ASSERT_TRUE(unit.theorem_holds());
    for (double delta : {1e300, 1e-300, 1e150, 1e-150}) {
      const armtune::BoundCheck r = armtune::check_bounds(alpha, delta);
      EXPECT_TRUE(r.theorem_holds()) << alpha << " " << delta;
      for (const auto& [name, ok] : r.checks) {
        if (name != "c1" && name != "c1_at_zero") {
          EXPECT_TRUE(ok) << name << " at delta " << delta;
        }
      }
      EXPECT_TRUE(std::isfinite(r.error_numeric) && std::isfinite(r.lipschitz_numeric)) << delta;
      EXPECT_NEAR(r.error_bound / std::pow(delta, alpha), unit.error_bound, 1e-12 * unit.error_bound) << delta;
      EXPECT_NEAR(r.lipschitz_bound / std::pow(delta, alpha - 1.0), unit.lipschitz_bound,
                  1e-12 * unit.lipschitz_bound)
          << delta;
      EXPECT_NEAR(r.error_numeric / r.error_bound, unit.error_numeric / unit.error_bound, 1e-12) << delta;
    }
  }
}
