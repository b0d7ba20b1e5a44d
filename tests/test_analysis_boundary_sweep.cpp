// Boundary-layer sweep (method.md §8.2): the multipliers are log-spaced as documented, the swept value
// reaches the controller, results do not depend on the thread count, bad settings throw, and the
// per-curve fits recover known curves and report (not throw) curves they cannot fit.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "armtune/analysis/boundary_sweep.hpp"
#include "armtune/toolkit/controller.hpp"
#include "armtune/toolkit/experiment.hpp"
#include "armtune/toolkit/readers/experiment_reader.hpp"

namespace armtune {
namespace {

Experiment tiny(const std::string& controller = "") {
  LoadOptions lo;
  lo.plant = "analytic";
  lo.controller = controller;
  lo.check_unknown = false;  // the file holds sections of other modules ([tuning] …)
  lo.overrides = {"scenario.horizon=0.5", "metrics.t_ss=0.2", "metrics.chatter_window=0.01"};
  return load_experiment(std::string(ARMTUNE_SOURCE_DIR) + "/configs/paper.toml", lo);
}

TEST(AnalysisBoundarySweep, MultipliersAreLogSpacedAboutOne) {
  const auto m = sweep_multipliers(10.0, 9);
  ASSERT_EQ(m.size(), 9u);
  EXPECT_DOUBLE_EQ(m.front(), 0.1);
  EXPECT_DOUBLE_EQ(m.back(), 10.0);
  EXPECT_EQ(m[4], 1.0);                       // odd count: the chosen value itself
  const double ratio = std::pow(10.0, 0.25);  // 100^(1/8)
  for (std::size_t k = 1; k < m.size(); ++k) EXPECT_NEAR(m[k] / m[k - 1], ratio, 1e-13);
  for (std::size_t k = 0; k < m.size(); ++k) EXPECT_NEAR(m[k] * m[m.size() - 1 - k], 1.0, 1e-14);
  const auto e = sweep_multipliers(4.0, 4);  // even: 1/4, 4^(-1/3), 4^(1/3), 4
  EXPECT_NEAR(e[1], std::pow(4.0, -1.0 / 3.0), 1e-15);
  EXPECT_NEAR(e[3], 4.0, 1e-15);
}

TEST(AnalysisBoundarySweep, BadSettingsThrow) {
  EXPECT_THROW(sweep_multipliers(1.0, 5), std::invalid_argument);
  EXPECT_THROW(sweep_multipliers(0.5, 5), std::invalid_argument);
  EXPECT_THROW(sweep_multipliers(10.0, 2), std::invalid_argument);
  EXPECT_THROW(sweep_multipliers(std::nan(""), 5), std::invalid_argument);
  BoundarySweepSettings s;
  s.param = "K";
  EXPECT_THROW(validate(s), std::invalid_argument);
  s.param = "Phi";
  s.threads = -1;
  EXPECT_THROW(validate(s), std::invalid_argument);
  // δ belongs to the IITSMC surface: ITSMC has none (and computed-torque no Φ either).
  BoundarySweepSettings d;
  d.points = 3;
  EXPECT_THROW(run_boundary_sweep(tiny("itsmc"), d), std::invalid_argument);
  d.param = "Phi";
  EXPECT_THROW(run_boundary_sweep(tiny("computed-torque"), d), std::invalid_argument);
}

TEST(AnalysisBoundarySweep, SweepIsIdenticalAtAnyThreadCountAndReachesTheLaw) {
  const Experiment x = tiny();
  for (const char* param : {"delta", "Phi"}) {
    BoundarySweepSettings s;
    s.param = param;
    s.points = 3;
    s.span = 10.0;
    s.threads = 1;
    std::size_t calls = 0;
    const BoundarySweep one = run_boundary_sweep(x, s, [&](std::size_t done, std::size_t total) {
      ++calls;
      EXPECT_EQ(total, 3u);
      EXPECT_EQ(done, calls);
    });
    EXPECT_EQ(calls, 3u);
    s.threads = 2;
    const BoundarySweep two = run_boundary_sweep(x, s);
    EXPECT_EQ(two.threads_used, 2);
    const int n = x.nominal.dof();
    ASSERT_EQ(one.points.size(), 3u);
    for (int j = 0; j < n; ++j) {
      const double chosen = get_parameter(x.selected(), param, std::string(param) == "delta" ? -1 : j);
      EXPECT_EQ(one.chosen[j], chosen);
      for (std::size_t k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(one.points[k].value[j], one.points[k].multiplier * chosen);
    }
    EXPECT_DOUBLE_EQ(one.points[0].multiplier, 0.1);
    for (std::size_t k = 0; k < 3; ++k) {
      const auto& a = one.points[k];
      const auto& b = two.points[k];
      EXPECT_EQ(a.index, k);
      EXPECT_EQ(a.status, RunStatus::ok) << param << " " << a.reason;
      EXPECT_EQ(a.status, b.status);
      EXPECT_EQ(a.J, b.J);
      ASSERT_EQ(a.metrics.size(), static_cast<std::size_t>(n));
      ASSERT_EQ(b.metrics.size(), static_cast<std::size_t>(n));
      for (int j = 0; j < n; ++j) {
        EXPECT_EQ(a.metrics[j].mae_ss, b.metrics[j].mae_ss);
        EXPECT_EQ(a.metrics[j].chatter_pp, b.metrics[j].chatter_pp);
        EXPECT_EQ(a.metrics[j].torque_tv, b.metrics[j].torque_tv);
      }
    }
    // The swept width changes the closed loop (else the sweep would not reach the law).
    EXPECT_NE(one.points[0].metrics[0].mae_ss, one.points[2].metrics[0].mae_ss) << param;
  }
}

// A sweep with metrics from a known curve, to test the fitting stage alone.
BoundarySweep synthetic(const std::vector<double>& x, double a, double b, double c) {
  BoundarySweep s;
  s.param = "delta";
  s.law = Law::rbf_iitsmc;
  s.chosen = {1.0, 1.0};
  for (std::size_t k = 0; k < x.size(); ++k) {
    BoundarySweepPoint p;
    p.index = k;
    p.multiplier = x[k];
    p.value = {x[k], x[k]};
    p.metrics.resize(2);
    const double wiggle = (k % 2 ? 1.0 : -1.0) * 1e-3 * b;  // small alternating "noise"
    p.metrics[0].mae_ss = a + b * std::pow(x[k], c) + wiggle;
    p.metrics[0].chatter_pp = 2.0 - 0.5 * std::log(x[k]);
    p.metrics[1].mae_ss = 5e-4;  // flat
    p.metrics[1].chatter_pp = 1.0 + x[k];
    s.points.push_back(p);
  }
  return s;
}

TEST(AnalysisBoundarySweep, FitsEveryCurveAndReportsFailures) {
  std::vector<double> x;
  for (int k = 0; k < 9; ++k) x.push_back(0.1 * std::pow(100.0, k / 8.0));
  BoundarySweep s = synthetic(x, 1e-4, 2e-3, 0.45);
  s.points[3].status = RunStatus::diverged;  // left out of every fit
  s.points[3].metrics[0].mae_ss = 1e3;
  SweepFitSettings fs;
  const auto fits = fit_boundary_sweep(s, fs);
  ASSERT_EQ(fits.size(), 4u);
  EXPECT_EQ(fits[0].joint, 0);
  EXPECT_EQ(fits[0].metric, "mae_ss");
  EXPECT_EQ(fits[1].metric, "chatter_pp");
  EXPECT_EQ(fits[0].x.size(), 8u);
  ASSERT_TRUE(fits[0].ok) << fits[0].error;
  const FitResult& f = fits[0].fit;
  for (std::size_t i = 0; i < 3; ++i) {
    const double truth = std::vector<double>{1e-4, 2e-3, 0.45}[i];
    EXPECT_LT(std::fabs(f.parameters[i] - truth), 4.0 * f.standard_errors[i] + 1e-12) << f.names[i];
  }
  EXPECT_GT(f.r_squared, 0.999);
  // log-linear data through the log-linear model: exact.
  SweepFitSettings ll;
  ll.fit.model = "loglinear";
  const auto lf = fit_boundary_sweep(s, ll);
  ASSERT_TRUE(lf[1].ok);
  EXPECT_NEAR(lf[1].fit.parameters[0], 2.0, 1e-9);
  EXPECT_NEAR(lf[1].fit.parameters[1], -0.5, 1e-9);
  // Flat data: whatever fit_curve makes of it, the sweep fit does not throw and says so.
  EXPECT_TRUE(!fits[2].ok || !std::isfinite(fits[2].fit.r_squared));
  // Too few successful points: reported, not thrown.
  for (std::size_t k = 2; k < s.points.size(); ++k) s.points[k].status = RunStatus::diverged;
  const auto few = fit_boundary_sweep(s, fs);
  for (const auto& c : few) {
    EXPECT_FALSE(c.ok);
    EXPECT_FALSE(c.error.empty());
  }
  // Usage errors do throw.
  SweepFitSettings bad;
  bad.fit.model = "cubic";
  EXPECT_THROW(fit_boundary_sweep(s, bad), std::invalid_argument);
  bad = SweepFitSettings{};
  bad.fit.loss = "l1";
  EXPECT_THROW(fit_boundary_sweep(s, bad), std::invalid_argument);
  bad = SweepFitSettings{};
  bad.relative_loss_scale = -1;
  EXPECT_THROW(fit_boundary_sweep(s, bad), std::invalid_argument);
}

}  // namespace
}  // namespace armtune
