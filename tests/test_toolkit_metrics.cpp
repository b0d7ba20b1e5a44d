// Closed-loop metrics and the streaming cost (SPEC §5–6): each metric on a synthetic signal with
// a known answer, the moving average against a brute-force one, settings validation, degenerate
// signals (no NaN), streaming J against the post-hoc J from the metrics, the partial-run bound,
// and no allocation in CostAccumulator::add.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "armtune/toolkit/cost_terms.hpp"
#include "armtune/toolkit/metrics.hpp"

using namespace armtune;

namespace {

constexpr double kPi = 3.14159265358979323846;

struct Record {
  double dt;
  SampleMatrix e;
  SampleMatrix tau;
  double T() const { return static_cast<double>(e.rows()) * dt; }
};

// N samples of n joints; e(k, j) = fe(t_k, j), tau(k, j) = ft(t_k, j) with t_k = k·dt.
Record make_run(double dt, Eigen::Index N, Eigen::Index n,
             const std::function<double(double, Eigen::Index)>& fe,
             const std::function<double(double, Eigen::Index)>& ft) {
  Record r{dt, SampleMatrix(N, n), SampleMatrix(N, n)};
  for (Eigen::Index k = 0; k < N; ++k) {
    const double t = static_cast<double>(k) * dt;
    for (Eigen::Index j = 0; j < n; ++j) {
      r.e(k, j) = fe(t, j);
      r.tau(k, j) = ft(t, j);
    }
  }
  return r;
}

double zero(double, Eigen::Index) { return 0.0; }

JointMetrics metrics1(const Record& r, const MetricsSettings& s) {
  return compute_metrics(SignalView(r.dt, r.e, r.tau), s).at(0);
}

std::vector<double> fields(const JointMetrics& m) {
  return {m.mae_ss,      m.mae_ss_excl,    m.max_abs_e,   m.max_abs_e_ss, m.rms_e,
          m.chatter_pp,  m.torque_tv,      m.max_abs_tau, m.saturated_time,
          m.impact_peak, m.recovery_time,  m.settling_time, m.overshoot};
}

void expect_all_finite(const std::vector<JointMetrics>& ms) {
  for (const JointMetrics& m : ms) {
    for (double v : fields(m)) EXPECT_TRUE(std::isfinite(v)) << v;
  }
}

CostWeights unit_weights() {
  CostWeights w;
  w.w_ss = 1.0;
  w.w_tv = 1.0;
  w.w_os = 1.0;
  w.w_ts = 1.0;
  return w;
}

std::string settings_error(const std::function<void(MetricsSettings&)>& change) {
  MetricsSettings s;
  change(s);
  try {
    s.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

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

TEST(Cost, WeightsMustBeSetAndNonNegative) {
  CostWeights w;  // unset: NaN
  EXPECT_THROW(w.validate(), std::invalid_argument);
  w = unit_weights();
  EXPECT_NO_THROW(w.validate());
  w.w_tv = -1.0;
  try {
    w.validate();
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("CostWeights.w_tv"), std::string::npos) << e.what();
  }
  EXPECT_THROW(CostAccumulator(6, 1e-3, MetricsSettings{}, CostWeights{}), std::invalid_argument);
  EXPECT_THROW(CostAccumulator(0, 1e-3, MetricsSettings{}, unit_weights()), std::invalid_argument);
  EXPECT_THROW(CostAccumulator(6, 0.0, MetricsSettings{}, unit_weights()), std::invalid_argument);
  CostAccumulator acc(2, 1e-3, MetricsSettings{}, unit_weights());
  EXPECT_THROW(acc.add(0.0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()), std::logic_error);
  acc.reset(Eigen::Vector2d::Zero());
  EXPECT_THROW(acc.add(0.0, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero()),
               std::invalid_argument);
}

namespace {

// A random closed-loop-like run: decaying oscillation, impact bumps, noise around the bands;
// torque a random walk with jumps at the impacts.
Record random_run(std::mt19937& rng, double dt, Eigen::Index N, Eigen::Index n,
               const std::vector<double>& impacts) {
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> G(0.0, 1.0);
  Record r{dt, SampleMatrix(N, n), SampleMatrix(N, n)};
  for (Eigen::Index j = 0; j < n; ++j) {
    const double c = (U(rng) < 0.2 ? 1e-5 : 0.5) * (U(rng) < 0.5 ? -1 : 1);
    const double decay = 0.1 + 0.5 * U(rng);
    const double w = 2 + 20 * U(rng);
    const double floor_noise = std::pow(10.0, -5 + 2 * U(rng));
    std::vector<double> bumps(impacts.size());
    std::vector<double> bump_decay(impacts.size());
    for (double& p : bumps) p = std::pow(10.0, -3 + 2 * U(rng)) * (U(rng) < 0.5 ? -1 : 1);
    for (double& d : bump_decay) d = 0.02 + 0.1 * U(rng);
    double tau = 10 * G(rng);
    for (Eigen::Index k = 0; k < N; ++k) {
      const double t = static_cast<double>(k) * dt;
      double e = c * std::exp(-t / decay) * std::cos(w * t) + floor_noise * G(rng);
      for (std::size_t i = 0; i < impacts.size(); ++i) {
        if (t >= impacts[i]) e += bumps[i] * std::exp(-(t - impacts[i]) / bump_decay[i]);
      }
      r.e(k, j) = k == 0 ? c : e;
      tau += 0.05 * G(rng);
      r.tau(k, j) = tau + 0.01 * G(rng);
    }
  }
  return r;
}

void expect_close(double streamed, double post_hoc, const char* what) {
  EXPECT_NEAR(streamed, post_hoc, 1e-9 * std::max(1.0, std::abs(post_hoc))) << what;
}

struct StreamResult {
  CostBreakdown final_cost;
  CostBreakdown last_lower;
};

// Feeds r through acc (times t0 + k·dt) checking the lower bound is non-decreasing; returns the
// final cost and the last lower bound, and checks every lower bound against the final cost.
StreamResult stream(const Record& r, CostAccumulator& acc, double t0) {
  const Eigen::Index n = r.e.cols();
  acc.reset(r.e.row(0).transpose(), t0);
  std::vector<CostBreakdown> lows;
  lows.reserve(static_cast<std::size_t>(r.e.rows()));
  for (Eigen::Index k = 0; k < r.e.rows(); ++k) {
    const Eigen::Map<const Eigen::VectorXd> e(r.e.data() + k * n, n);
    const Eigen::Map<const Eigen::VectorXd> tau(r.tau.data() + k * n, n);
    acc.add(t0 + static_cast<double>(k) * r.dt, e, tau);
    lows.push_back(acc.lower_bound());
    if (k > 0) {
      const CostBreakdown& a = lows[lows.size() - 2];
      const CostBreakdown& b = lows.back();
      EXPECT_LE(a.J, b.J);
      EXPECT_LE(a.J_ss, b.J_ss);
      EXPECT_LE(a.J_tv, b.J_tv);
      EXPECT_LE(a.J_os, b.J_os);
      EXPECT_LE(a.J_ts, b.J_ts);
      if (a.J > b.J) break;  // one report is enough
    }
  }
  const CostBreakdown fin = acc.finish();
  for (const CostBreakdown& low : lows) {
    EXPECT_LE(low.J, fin.J);
    EXPECT_LE(low.J_ts, fin.J_ts);
    if (low.J > fin.J) break;
  }
  return {fin, lows.back()};
}

}  // namespace

TEST(Cost, StreamingEqualsPostHocAndLowerBoundIsMonotone) {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double dt = 1e-3;
  const Eigen::Index N = 6000, n = 6;
  bool lower_bound_held_back = false;
  for (int trial = 0; trial < 12; ++trial) {
    MetricsSettings s;
    s.t_ss = trial == 0 ? 2.0 : 0.5 + 2.5 * U(rng);  // on and off the grid
    s.settling_fraction = 0.01 + 0.05 * U(rng);
    s.recovery_band_factor = 1.0 + U(rng);
    const int n_impacts = trial % 4;
    double t = 0.0;
    for (int i = 0; i < n_impacts; ++i) {
      t += (i == 0 ? 1.0 : 0.05) + 2.0 * U(rng);
      if (trial == 3 && i == 1) t = s.impact_times.back() + 0.3 * dt;  // two in one tick
      s.impact_times.push_back(trial == 2 ? std::round(t / dt) * dt : t);
    }
    CostWeights w;
    w.w_ss = 100 * U(rng);
    w.w_tv = 0.1 * U(rng);
    w.w_os = U(rng);
    w.w_ts = U(rng);
    const Record r = random_run(rng, dt, N, n, s.impact_times);
    const CostBreakdown post =
        cost_from_metrics(compute_metrics(SignalView(dt, r.e, r.tau), s), w, s, r.T());
    for (double t0 : {0.0, 10.0}) {
      CostAccumulator acc(n, dt, s, w);
      const StreamResult got = stream(r, acc, t0);
      SCOPED_TRACE("trial " + std::to_string(trial) + " t0 " + std::to_string(t0));
      EXPECT_NEAR(acc.elapsed(), r.T(), 1e-9);
      expect_close(got.final_cost.J, post.J, "J");
      expect_close(got.final_cost.J_ss, post.J_ss, "J_ss");
      expect_close(got.final_cost.J_tv, post.J_tv, "J_tv");
      expect_close(got.final_cost.J_os, post.J_os, "J_os");
      expect_close(got.final_cost.J_ts, post.J_ts, "J_ts");
      if (n_impacts == 0) {
        // Without impacts nothing is held back: the final lower bound is the cost.
        EXPECT_EQ(got.last_lower.J_ts, got.final_cost.J_ts);
      }
      if (got.last_lower.J_ts < got.final_cost.J_ts) lower_bound_held_back = true;
    }
  }
  // The held-back branch of the settling bound was exercised by at least one run.
  EXPECT_TRUE(lower_bound_held_back);
}

TEST(Cost, StreamingEqualsPostHocAtFullSize) {
  // 20 s at 1e-4 s, six joints, the paper's impact at 5 s (SPEC §5).
  std::mt19937 rng(99);
  const double dt = 1e-4;
  const Eigen::Index N = 200000, n = 6;
  MetricsSettings s;
  s.impact_times = {5.0};
  const CostWeights w = unit_weights();
  const Record r = random_run(rng, dt, N, n, s.impact_times);
  const CostBreakdown post =
      cost_from_metrics(compute_metrics(SignalView(dt, r.e, r.tau), s), w, s, r.T());
  CostAccumulator acc(n, dt, s, w);
  acc.reset(r.e.row(0).transpose(), 0.0);
  for (Eigen::Index k = 0; k < N; ++k) {
    acc.add(static_cast<double>(k) * dt, Eigen::Map<const Eigen::VectorXd>(r.e.data() + k * n, n),
            Eigen::Map<const Eigen::VectorXd>(r.tau.data() + k * n, n));
  }
  const CostBreakdown fin = acc.finish();
  expect_close(fin.J, post.J, "J");
  expect_close(fin.J_ss, post.J_ss, "J_ss");
  expect_close(fin.J_ts, post.J_ts, "J_ts");
}

TEST(Cost, UnfinishedRecoveryHidesEarlierExcursions) {
  // e settles onto 0.05 (outside the 0.02 band) before the impact at 1 s, so the settling time
  // is 1 s and the recovery band 0.05. After it: 0.03 (inside the recovery band, outside the
  // settling band), then 0.2 until the next impact at 2 s: the first recovery lasts the whole
  // segment and swallows the 0.03 stretch. Settling time stays 1 s, recovery time 1 s.
  const double dt = 1e-3;
  const Record r = make_run(
      dt, 4000, 1,
      [](double t, Eigen::Index) {
        if (t < 1.0 - 1e-9) return std::max(std::exp(-t / 0.1), 0.05);
        if (t < 1.5 - 1e-9) return 0.03;
        if (t < 2.0 - 1e-9) return 0.2;
        return 0.0;
      },
      zero);
  MetricsSettings s;
  s.impact_times = {1.0, 2.0};
  const auto m = compute_metrics(SignalView(dt, r.e, r.tau), s);
  EXPECT_NEAR(m[0].settling_time, 1.0, 1e-12);
  EXPECT_NEAR(m[0].recovery_time, 1.0, 1e-12);
  const CostWeights w = unit_weights();
  CostAccumulator acc(1, dt, s, w);
  const StreamResult got = stream(r, acc, 0.0);
  EXPECT_NEAR(got.final_cost.J_ts, 1.0, 1e-12);
  expect_close(got.final_cost.J, cost_from_metrics(m, w, s, r.T()).J, "J");
}

TEST(Cost, DegenerateRunsStayFinite) {
  MetricsSettings s;
  s.impact_times = {0.0};
  const CostWeights w = unit_weights();
  for (const Record& r : {make_run(1e-3, 500, 2, zero, zero),  // all zero, shorter than t_ss
                       make_run(1e-3, 3000, 2, [](double t, Eigen::Index) { return std::sin(t); },
                                zero)}) {  // e(0) = 0
    const CostBreakdown post =
        cost_from_metrics(compute_metrics(SignalView(r.dt, r.e, r.tau), s), w, s, r.T());
    CostAccumulator acc(2, r.dt, s, w);
    const StreamResult got = stream(r, acc, 0.0);
    for (double v : {post.J, post.J_ss, post.J_tv, post.J_os, post.J_ts, got.final_cost.J,
                     got.last_lower.J}) {
      EXPECT_TRUE(std::isfinite(v));
    }
    expect_close(got.final_cost.J, post.J, "J");
    EXPECT_EQ(got.final_cost.J_os, 0.0);
  }
  // Before any tick: everything 0.
  CostAccumulator acc(2, 1e-3, s, w);
  acc.reset(Eigen::Vector2d(0.1, -0.2));
  EXPECT_EQ(acc.finish().J, 0.0);
  EXPECT_EQ(acc.lower_bound().J, 0.0);
  EXPECT_EQ(acc.elapsed(), 0.0);
}

TEST(Cost, ResetStartsAFreshRun) {
  std::mt19937 rng(5);
  MetricsSettings s;
  s.impact_times = {2.5};
  const Record r = random_run(rng, 1e-3, 4000, 3, s.impact_times);
  CostAccumulator acc(3, 1e-3, s, unit_weights());
  const CostBreakdown first = stream(r, acc, 0.0).final_cost;
  const CostBreakdown second = stream(r, acc, 0.0).final_cost;
  EXPECT_EQ(first.J, second.J);
  EXPECT_EQ(first.J_ts, second.J_ts);
}

TEST(Cost, AddDoesNotAllocate) {
  std::mt19937 rng(11);
  MetricsSettings s;
  s.t_ss = 0.5;
  s.impact_times = {1.0, 1.5, 1.52};
  const Eigen::Index n = 6;
  const Record r = random_run(rng, 1e-3, 3000, n, s.impact_times);
  CostAccumulator acc(n, 1e-3, s, unit_weights());
  acc.reset(r.e.row(0).transpose(), 0.0);

  // The counter itself sees an Eigen heap allocation (so this test can fail).
  armtune::test::AllocationCount probe_allocations;
  {
    Eigen::VectorXd probe(1000);
    probe.setZero();
    EXPECT_EQ(probe.sum(), 0.0);
  }
  EXPECT_GT(probe_allocations.stop(), 0);

  armtune::test::AllocationCount allocations;
  double sink = 0.0;
  for (Eigen::Index k = 0; k < r.e.rows(); ++k) {
    acc.add(static_cast<double>(k) * 1e-3, Eigen::Map<const Eigen::VectorXd>(r.e.data() + k * n, n),
            Eigen::Map<const Eigen::VectorXd>(r.tau.data() + k * n, n));
    sink += acc.lower_bound().J;
  }
  sink += acc.finish().J;
  EXPECT_EQ(allocations.stop(), 0);
  EXPECT_TRUE(std::isfinite(sink));
}
