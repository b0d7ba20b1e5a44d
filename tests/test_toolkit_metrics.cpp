// Closed-loop metrics (method.md §5): each metric on a synthetic signal with a known answer and
// the moving average against a brute-force one. Edge cases: test_toolkit_metrics_edges.cpp.
#include <gtest/gtest.h>

#include "metrics_fixtures.hpp"

using namespace armtune;
using namespace armtune::metrics_test;  // NOLINT: the shared test fixtures


// ---------------------------------------------------------------- error metrics

TEST(Metrics, SineErrorGivesKnownMaeRmsAndMaxima) {
  // e = A sin(2π t): over whole periods mean |e| = 2A/π and RMS = A/√2.
  const double dt = 1e-3;
  const Eigen::Index N = 6000;  // 6 s; [2, 6) holds 4 periods
  const Record r = make_run(
      dt, N, 2, [](double t, Eigen::Index j) { return (j + 1) * 0.3 * std::sin(2 * kPi * t); },
      zero);
  MetricsSettings s;
  const auto m = compute_metrics(SignalView(dt, r.e, r.tau), s);
  ASSERT_EQ(m.size(), 2u);
  for (int j = 0; j < 2; ++j) {
    const double A = (j + 1) * 0.3;
    EXPECT_NEAR(m[j].mae_ss, 2 * A / kPi, 1e-5 * A);
    EXPECT_NEAR(m[j].mae_ss_excl, m[j].mae_ss, 1e-15);  // no impacts
    EXPECT_NEAR(m[j].rms_e, A / std::sqrt(2.0), 1e-5 * A);
    EXPECT_NEAR(m[j].max_abs_e, A, 1e-9);
    EXPECT_NEAR(m[j].max_abs_e_ss, A, 1e-9);
  }
}

TEST(Metrics, SteadyStateIntegralUsesHeldSamplesOffGrid) {
  // e = 1 before t = 2, 3 after; t_ss halfway through the hold interval of sample 1999: the
  // window holds half a sample of 1, then 3 up to T (rectangle rule, metrics.hpp).
  const double dt = 1e-3;
  const Record r = make_run(
      dt, 5000, 1, [](double t, Eigen::Index) { return t < 2.0 - 1e-9 ? 1.0 : 3.0; }, zero);
  MetricsSettings s;
  s.t_ss = 1.9995;
  const double T = r.T();
  const double integral = 0.0005 * 1.0 + 3.0 * (T - 2.0);
  const JointMetrics m = metrics1(r, s);
  EXPECT_NEAR(m.mae_ss, integral / (T - s.t_ss), 1e-12);
  EXPECT_DOUBLE_EQ(m.max_abs_e_ss, 3.0);
  // The sample at 1.999 is before t_ss (pointwise rule): a max-only spike there is not counted.
  Record spike = r;
  spike.e(1999, 0) = 7.0;
  EXPECT_DOUBLE_EQ(metrics1(spike, s).max_abs_e_ss, 3.0);
  EXPECT_DOUBLE_EQ(metrics1(spike, s).max_abs_e, 7.0);
}

TEST(Metrics, MaeExcludingRecoveryWindowsLeavesThemOut) {
  // |e| = 1 except 10 inside [3, 3.5) after an impact at 3 s.
  const double dt = 1e-3;
  const Record r = make_run(
      dt, 6000, 1,
      [](double t, Eigen::Index) { return (t >= 3.0 - 1e-9 && t < 3.5 - 1e-9) ? -10.0 : 1.0; },
      zero);
  MetricsSettings s;
  s.impact_times = {3.0};
  const JointMetrics m = metrics1(r, s);
  EXPECT_NEAR(m.mae_ss_excl, 1.0, 1e-12);
  EXPECT_NEAR(m.mae_ss, (1.0 * 3.5 + 10.0 * 0.5) / 4.0, 1e-12);
  // Two overlapping windows count their union once.
  s.impact_times = {3.0, 3.25};
  const Record r2 = make_run(
      dt, 6000, 1,
      [](double t, Eigen::Index) { return (t >= 3.0 - 1e-9 && t < 3.75 - 1e-9) ? 10.0 : 1.0; },
      zero);
  EXPECT_NEAR(metrics1(r2, s).mae_ss_excl, 1.0, 1e-12);
}

// ---------------------------------------------------------------- torque metrics

TEST(Metrics, ChatteringOfSquareWaveOnSmoothTorque) {
  // τ = 2 sin(π t) + a·(−1)^k: the centred mean (201 samples) removes the smooth part and keeps
  // ±a·200/201 of the alternation, up to the end of the run (where the slope is 2π N·m/s).
  const double dt = 1e-4;
  const double a = 0.05;
  const Eigen::Index N = 40000;
  Record r = make_run(dt, N, 1, zero, [&](double t, Eigen::Index) { return 2.0 * std::sin(kPi * t); });
  for (Eigen::Index k = 0; k < N; ++k) r.tau(k, 0) += (k % 2 == 0) ? a : -a;
  MetricsSettings s;
  const double pp = metrics1(r, s).chatter_pp;
  EXPECT_NEAR(pp, 2 * a * 200.0 / 201.0, 1e-3);

  // A 5 N·m step at an impact: left out when the impact is listed, dominant when not.
  for (Eigen::Index k = 30000; k < N; ++k) r.tau(k, 0) += 5.0;
  EXPECT_GT(metrics1(r, s).chatter_pp, 2.4);
  s.impact_times = {3.0};
  EXPECT_NEAR(metrics1(r, s).chatter_pp, pp, 2e-3);
}

namespace {
// chatter_pp by definition (metrics.hpp), one full window sum per sample.
double brute_force_chatter(const Record& r, const MetricsSettings& s, Eigen::Index h) {
  const Eigen::Index N = r.tau.rows();
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (Eigen::Index k = h; k + h < N; ++k) {
    const double t = static_cast<double>(k) * r.dt;
    if (t < s.t_ss - 1e-9) continue;
    bool excluded = false;
    for (double ti : s.impact_times) {
      excluded = excluded ||
                 (t >= ti - s.chatter_window / 2 - 1e-9 && t < ti + s.recovery_window - 1e-9);
    }
    if (excluded) continue;
    double sum = 0.0;
    for (Eigen::Index j = k - h; j <= k + h; ++j) sum += r.tau(j, 0);
    const double res = r.tau(k, 0) - sum / static_cast<double>(2 * h + 1);
    lo = std::min(lo, res);
    hi = std::max(hi, res);
  }
  return hi > lo ? hi - lo : 0.0;
}
}  // namespace

TEST(Metrics, ChatteringMatchesBruteForceMovingAverage) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  // Short run, impacts, steady state from the start (the first and last h samples drop out).
  Record r = make_run(1e-3, 3000, 1, zero, [&](double, Eigen::Index) { return 50.0 + noise(rng); });
  MetricsSettings s;
  s.chatter_window = 0.02;  // h = 10 samples
  s.recovery_window = 0.3;
  s.impact_times = {1.2, 2.5};
  for (double t_ss : {0.0, 0.5}) {
    s.t_ss = t_ss;
    EXPECT_NEAR(metrics1(r, s).chatter_pp, brute_force_chatter(r, s, 10), 1e-11) << t_ss;
  }
  // Full-length run, a small chatter on a large torque: the sliding sum must not drift.
  r = make_run(1e-4, 200000, 1, zero,
               [&](double t, Eigen::Index) { return 1e3 + 10 * t + 1e-3 * noise(rng); });
  s = MetricsSettings{};
  s.impact_times = {5.0};
  const double pp = metrics1(r, s).chatter_pp;
  EXPECT_GT(pp, 5e-3);
  EXPECT_NEAR(pp, brute_force_chatter(r, s, 100), 1e-10);
  // A run shorter than one window has no chattering sample.
  const Record tiny = make_run(1e-3, 15, 1, zero, [&](double, Eigen::Index) { return noise(rng); });
  EXPECT_EQ(metrics1(tiny, MetricsSettings{}).chatter_pp, 0.0);
}

TEST(Metrics, TorqueVariationAndMaximum) {
  // τ = A sin(2π t) over 3 whole periods, peaks on samples: Σ|Δτ| = 4A per period.
  const double dt = 1e-3;
  const double A = 1.5;
  const Record r = make_run(dt, 3001, 1, zero,
                         [&](double t, Eigen::Index) { return A * std::sin(2 * kPi * t); });
  const JointMetrics m = metrics1(r, MetricsSettings{});
  EXPECT_NEAR(m.torque_tv, 12 * A, 1e-9);
  EXPECT_NEAR(m.max_abs_tau, A, 1e-12);
}

TEST(Metrics, SaturatedTimeOfClippedRamp) {
  // τ = clip(L (4t/T − 2), ±L): at the limit for t <= T/4 and t >= 3T/4.
  const double dt = 1e-3;
  const Eigen::Index N = 4000;
  const double L = 30.0;
  const double T = static_cast<double>(N) * dt;
  const Record r = make_run(dt, N, 2, zero, [&](double t, Eigen::Index) {
    return std::max(-L, std::min(L, L * (4 * t / T - 2)));
  });
  const Eigen::VectorXd limits = Eigen::Vector2d(L, std::numeric_limits<double>::infinity());
  const auto m = compute_metrics(SignalView(dt, r.e, r.tau, limits), MetricsSettings{});
  EXPECT_NEAR(m[0].saturated_time, T / 2, 2.5 * dt);
  EXPECT_DOUBLE_EQ(m[1].saturated_time, 0.0);  // unlimited joint
  EXPECT_DOUBLE_EQ(compute_metrics(SignalView(dt, r.e, r.tau), {})[0].saturated_time, 0.0);

  // The relative tolerance 1e-9 of "at the limit".
  SampleMatrix tau(2, 1);
  tau << L * (1 - 1e-12), L * (1 - 1e-6);
  const SampleMatrix e = SampleMatrix::Zero(2, 1);
  const Eigen::VectorXd lim1 = Eigen::VectorXd::Constant(1, L);
  EXPECT_DOUBLE_EQ(compute_metrics(SignalView(dt, e, tau, lim1), {})[0].saturated_time, dt);

  const Eigen::VectorXd wrong = Eigen::VectorXd::Constant(3, L);
  EXPECT_THROW(compute_metrics(SignalView(dt, r.e, r.tau, wrong), {}), std::invalid_argument);
  const Eigen::VectorXd nonpositive = Eigen::Vector2d(L, 0.0);
  EXPECT_THROW(compute_metrics(SignalView(dt, r.e, r.tau, nonpositive), {}),
               std::invalid_argument);
}

// ---------------------------------------------------------------- settling, overshoot, impacts

TEST(Metrics, SettlingTimeOfExponentialDecay) {
  const double dt = 1e-4;
  const double tau_c = 0.2;
  for (double c : {0.5, -0.5}) {
    const Record r = make_run(
        dt, 30000, 1, [&](double t, Eigen::Index) { return c * std::exp(-t / tau_c); }, zero);
    // band = 2 % of |e(0)| → τ ln 50, to within one hold interval.
    const double ts = metrics1(r, MetricsSettings{}).settling_time;
    EXPECT_GE(ts, tau_c * std::log(50.0));
    EXPECT_LE(ts, tau_c * std::log(50.0) + dt + 1e-12);
  }
  // Small e(0): the floor (1e-4 rad) is the band → τ ln(c / floor).
  const double c = 1e-3;
  const Record r = make_run(
      dt, 30000, 1, [&](double t, Eigen::Index) { return c * std::exp(-t / tau_c); }, zero);
  const double ts = metrics1(r, MetricsSettings{}).settling_time;
  EXPECT_GE(ts, tau_c * std::log(10.0));
  EXPECT_LE(ts, tau_c * std::log(10.0) + dt + 1e-12);
  // Never settles: the whole run.
  const Record flat = make_run(
      dt, 1000, 1, [](double t, Eigen::Index) { return 0.1 + 0.01 * std::sin(t); }, zero);
  EXPECT_NEAR(metrics1(flat, MetricsSettings{}).settling_time, flat.T(), 1e-12);
}

TEST(Metrics, OvershootOfDampedOscillation) {
  // Second-order step-response error e = e0 e^{−σt}(cos ωt + σ/ω sin ωt): overshoot
  // e^{−ζπ/√(1−ζ²)}.
  const double dt = 1e-4;
  const double zeta = 0.3;
  const double wn = 10.0;
  const double sigma = zeta * wn;
  const double w = wn * std::sqrt(1 - zeta * zeta);
  const double expected = std::exp(-zeta * kPi / std::sqrt(1 - zeta * zeta));
  for (double e0 : {0.4, -0.4}) {
    const Record r = make_run(
        dt, 30000, 1,
        [&](double t, Eigen::Index) {
          return e0 * std::exp(-sigma * t) * (std::cos(w * t) + sigma / w * std::sin(w * t));
        },
        zero);
    MetricsSettings s;
    EXPECT_NEAR(metrics1(r, s).overshoot, expected, 1e-6);
    // A later impact pushing e far against its initial sign does not count as overshoot.
    Record hit = r;
    for (Eigen::Index k = 25000; k < 25100; ++k) hit.e(k, 0) = -e0 * 5.0;
    s.impact_times = {2.5};
    EXPECT_NEAR(metrics1(hit, s).overshoot, expected, 1e-6);
  }
  // A monotone decay has none.
  const Record mono =
      make_run(dt, 10000, 1, [](double t, Eigen::Index) { return 0.3 * std::exp(-t); }, zero);
  EXPECT_DOUBLE_EQ(metrics1(mono, MetricsSettings{}).overshoot, 0.0);
}

