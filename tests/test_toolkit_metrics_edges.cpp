// Closed-loop metrics at the edges (method.md §5): recovery after impacts, settling with
// recovery windows, settings validation naming field and range, degenerate signals (no NaN).
#include <gtest/gtest.h>

#include "metrics_fixtures.hpp"

using namespace armtune;
using namespace armtune::metrics_test;  // NOLINT: the shared test fixtures

TEST(Metrics, RecoveryAfterImpactWithExponentialReturn) {
  // |e| = b before the impact at 2 s, P e^{−(t−2)/τ} after: recovery = τ ln(P/b), peak = P.
  const double dt = 1e-4;
  const double b = 2e-3, P = 0.05, tau_r = 0.05, ti = 2.0;
  const Record r = make_run(
      dt, 40000, 1,
      [&](double t, Eigen::Index) { return t < ti - 1e-9 ? b : P * std::exp(-(t - ti) / tau_r); },
      zero);
  MetricsSettings s;
  s.impact_times = {ti};
  JointMetrics m = metrics1(r, s);
  EXPECT_NEAR(m.impact_peak, P, 1e-12);
  EXPECT_GE(m.recovery_time, tau_r * std::log(P / b) - 1e-12);
  EXPECT_LE(m.recovery_time, tau_r * std::log(P / b) + dt + 1e-12);
  // Band factor 2: τ ln(P / 2b).
  s.recovery_band_factor = 2.0;
  m = metrics1(r, s);
  EXPECT_GE(m.recovery_time, tau_r * std::log(P / (2 * b)) - 1e-12);
  EXPECT_LE(m.recovery_time, tau_r * std::log(P / (2 * b)) + dt + 1e-12);
  // Two impacts: the worst recovery is reported.
  const double t2 = 3.0;
  const Record r2 = make_run(
      dt, 40000, 1,
      [&](double t, Eigen::Index) {
        if (t < ti - 1e-9) return b;
        if (t < t2 - 1e-9) return P * std::exp(-(t - ti) / tau_r);
        return 4 * P * std::exp(-(t - t2) / tau_r);
      },
      zero);
  s.recovery_band_factor = 1.0;
  s.impact_times = {ti, t2};
  m = metrics1(r2, s);
  // Second band: the floor (|e| before 3 s is ≪ 1e-4).
  EXPECT_NEAR(m.impact_peak, 4 * P, 1e-12);
  EXPECT_GE(m.recovery_time, tau_r * std::log(4 * P / 1e-4) - 1e-12);
  EXPECT_LE(m.recovery_time, tau_r * std::log(4 * P / 1e-4) + dt + 1e-12);
}

TEST(Metrics, RecoveryNeverLeftNeverReenteredAndNoImpacts) {
  const double dt = 1e-3;
  const double ti = 1.5;
  MetricsSettings s;
  s.impact_times = {ti};
  // Never leaves its band.
  const Record calm = make_run(dt, 3000, 1, [](double, Eigen::Index) { return 1e-3; }, zero);
  EXPECT_DOUBLE_EQ(metrics1(calm, s).recovery_time, 0.0);
  // Never re-enters: the rest of the run.
  const Record stuck = make_run(
      dt, 3000, 1, [&](double t, Eigen::Index) { return t < ti - 1e-9 ? 1e-3 : 0.2; }, zero);
  EXPECT_NEAR(metrics1(stuck, s).recovery_time, stuck.T() - ti, 1e-12);
  // Without impacts both impact metrics are 0.
  s.impact_times.clear();
  EXPECT_DOUBLE_EQ(metrics1(stuck, s).recovery_time, 0.0);
  EXPECT_DOUBLE_EQ(metrics1(stuck, s).impact_peak, 0.0);
  // An impact after the end is ignored.
  s.impact_times = {10.0};
  EXPECT_DOUBLE_EQ(metrics1(stuck, s).recovery_time, 0.0);
}

TEST(Metrics, SettlingTimeLeavesOutRecoveryInterval) {
  // e settles at τ1 ln 50 (≈ 0.39 s); an impact at 3 s kicks it to P and it returns below the
  // floor. Listed, the impact's recovery interval is left out; unlisted, it moves the settling
  // time to 3 + τ2 ln(P/band).
  const double dt = 1e-4;
  const double c = 1.0, tau1 = 0.1, P = 0.3, tau2 = 0.05, ti = 3.0;
  const Record r = make_run(
      dt, 50000, 1,
      [&](double t, Eigen::Index) {
        return c * std::exp(-t / tau1) + (t >= ti - 1e-9 ? P * std::exp(-(t - ti) / tau2) : 0.0);
      },
      zero);
  MetricsSettings s;
  s.impact_times = {ti};
  const double band = 0.02 * c;
  JointMetrics m = metrics1(r, s);
  EXPECT_GE(m.settling_time, tau1 * std::log(c / band));
  EXPECT_LE(m.settling_time, tau1 * std::log(c / band) + dt + 1e-12);
  s.impact_times.clear();
  m = metrics1(r, s);
  EXPECT_GE(m.settling_time, ti + tau2 * std::log(P / band) - 1e-9);
  EXPECT_LE(m.settling_time, ti + tau2 * std::log(P / band) + dt + 1e-9);
  // Recovered only into the pre-impact band, which lies outside the settling band: what follows
  // the recovery interval counts. Here e returns to 0.05 > band and stays.
  const Record partial = make_run(
      dt, 50000, 1,
      [&](double t, Eigen::Index) { return t < ti - 1e-9 ? 0.05 + c * std::exp(-t / tau1) : 0.05; },
      zero);
  s.impact_times = {ti};
  EXPECT_NEAR(metrics1(partial, s).settling_time, partial.T(), 1e-9);
}

// ---------------------------------------------------------------- validation and degenerate input

TEST(Metrics, SettingsValidationNamesFieldAndRange) {
  EXPECT_EQ(settings_error([](MetricsSettings&) {}), "");
  const std::vector<std::pair<std::string, std::function<void(MetricsSettings&)>>> cases = {
      {"t_ss", [](MetricsSettings& s) { s.t_ss = -1; }},
      {"t_ss", [](MetricsSettings& s) { s.t_ss = std::numeric_limits<double>::quiet_NaN(); }},
      {"recovery_window", [](MetricsSettings& s) { s.recovery_window = 0; }},
      {"chatter_window", [](MetricsSettings& s) { s.chatter_window = -0.01; }},
      {"settling_fraction", [](MetricsSettings& s) { s.settling_fraction = 1.0; }},
      {"settling_fraction", [](MetricsSettings& s) { s.settling_fraction = 0.0; }},
      {"settling_floor", [](MetricsSettings& s) { s.settling_floor = 0.0; }},
      {"pre_impact_window", [](MetricsSettings& s) { s.pre_impact_window = 0.0; }},
      {"recovery_band_factor", [](MetricsSettings& s) { s.recovery_band_factor = 0.5; }},
      {"impact_times", [](MetricsSettings& s) { s.impact_times = {-1.0}; }},
      {"impact_times", [](MetricsSettings& s) { s.impact_times = {2.0, 2.0}; }},
      {"impact_times",
       [](MetricsSettings& s) { s.impact_times = {std::numeric_limits<double>::infinity()}; }},
  };
  for (const auto& [field, change] : cases) {
    const std::string msg = settings_error(change);
    EXPECT_NE(msg.find("MetricsSettings." + field), std::string::npos) << msg;
    EXPECT_NE(msg.find("must be"), std::string::npos) << msg;
  }
  // compute_metrics validates too.
  MetricsSettings bad;
  bad.t_ss = -1;
  const Record r = make_run(1e-3, 10, 1, zero, zero);
  EXPECT_THROW(compute_metrics(SignalView(r.dt, r.e, r.tau), bad), std::invalid_argument);
}

TEST(Metrics, BadSignalsThrow) {
  const Record r = make_run(1e-3, 10, 2, zero, zero);
  const MetricsSettings s;
  EXPECT_THROW(compute_metrics(SignalView(0.0, r.e, r.tau), s), std::invalid_argument);
  const SampleMatrix short_tau = SampleMatrix::Zero(9, 2);
  EXPECT_THROW(compute_metrics(SignalView(r.dt, r.e, short_tau), s), std::invalid_argument);
  Record nan = r;
  nan.e(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(compute_metrics(SignalView(nan.dt, nan.e, nan.tau), s), std::invalid_argument);
}

TEST(Metrics, DegenerateSignalsGiveFiniteValues) {
  MetricsSettings s;
  s.impact_times = {0.0, 0.5};  // one at the very start: no pre-impact samples
  // All zero.
  const Record zeros = make_run(1e-3, 1000, 3, zero, zero);
  auto m = compute_metrics(SignalView(zeros.dt, zeros.e, zeros.tau), s);
  expect_all_finite(m);
  for (const JointMetrics& jm : m) {
    for (double v : fields(jm)) EXPECT_EQ(v, 0.0);
  }
  // e(0) = 0, then a departure: no overshoot (no initial error), settling still defined.
  const Record from_zero = make_run(
      1e-3, 1000, 1, [](double t, Eigen::Index) { return 0.01 * std::sin(10 * t); }, zero);
  m = compute_metrics(SignalView(from_zero.dt, from_zero.e, from_zero.tau), {});
  expect_all_finite(m);
  EXPECT_EQ(m[0].overshoot, 0.0);
  EXPECT_GT(m[0].settling_time, 0.0);
  // Shorter than t_ss: no steady-state samples.
  const Record brief = make_run(
      1e-3, 500, 2, [](double t, Eigen::Index) { return 1.0 + t; },
      [](double t, Eigen::Index) { return std::sin(100 * t); });
  m = compute_metrics(SignalView(brief.dt, brief.e, brief.tau), s);
  expect_all_finite(m);
  EXPECT_EQ(m[0].mae_ss, 0.0);
  EXPECT_EQ(m[0].mae_ss_excl, 0.0);
  EXPECT_EQ(m[0].max_abs_e_ss, 0.0);
  EXPECT_EQ(m[0].chatter_pp, 0.0);
  EXPECT_GT(m[0].torque_tv, 0.0);
  // Steady-state window entirely inside a recovery window.
  MetricsSettings covered;
  covered.t_ss = 0.2;
  covered.impact_times = {0.1};
  covered.recovery_window = 1.0;
  m = compute_metrics(SignalView(brief.dt, brief.e, brief.tau), covered);
  expect_all_finite(m);
  EXPECT_EQ(m[0].mae_ss_excl, 0.0);
  EXPECT_EQ(m[0].chatter_pp, 0.0);
  EXPECT_GT(m[0].mae_ss, 0.0);
  // No samples, one sample.
  const Record none = make_run(1e-3, 0, 2, zero, zero);
  m = compute_metrics(SignalView(none.dt, none.e, none.tau), s);
  ASSERT_EQ(m.size(), 2u);
  expect_all_finite(m);
  const Record one = make_run(1e-3, 1, 2, [](double, Eigen::Index) { return 0.3; }, zero);
  m = compute_metrics(SignalView(one.dt, one.e, one.tau), s);
  expect_all_finite(m);
  EXPECT_DOUBLE_EQ(m[0].rms_e, 0.3);
}

// ---------------------------------------------------------------- the cost

